//! Collects a problem's data from its [`Nlp`] and checks every number and
//! index before Ipopt sees it (3.11 segfaults or reports a wrong "success"
//! on bad data).

use crate::error::ProblemError;
use crate::nlp::{Nlp, Scaling};
use crate::solution::WarmStart;
use crate::sparsity::Sparsity;

/// Ipopt treats |bound| ≥ 1e19 as infinite; ±∞ are mapped to this.
const IPOPT_INFINITY: f64 = 1e20;

pub(crate) struct ProblemData {
    pub n: usize,
    pub m: usize,
    pub x_l: Vec<f64>,
    pub x_u: Vec<f64>,
    pub g_l: Vec<f64>,
    pub g_u: Vec<f64>,
    pub x0: Vec<f64>,
    pub jac: Sparsity,
    pub hess: Option<Sparsity>,
    pub scaling: Option<Scaling>,
}

pub(crate) fn collect<P: Nlp + ?Sized>(nlp: &P) -> Result<ProblemData, ProblemError> {
    let n = nlp.num_variables();
    let m = nlp.num_constraints();
    if n == 0 {
        return Err(ProblemError::NoVariables);
    }
    if n > i32::MAX as usize || m > i32::MAX as usize {
        return Err(ProblemError::TooLarge { what: "problem" });
    }
    // The patterns carry their own dimensions: a wrong n or m shows here first.
    let jac = nlp.jacobian_sparsity();
    check_shape("jacobian sparsity", &jac, m, n)?;
    let hess = nlp.hessian_sparsity();
    if let Some(h) = &hess {
        check_shape("hessian sparsity", h, n, n)?;
    }
    let unwritten_nan = f64::from_bits(UNWRITTEN_BITS);
    // Unwritten entries keep a marked NaN and are reported, never passed on.
    let (mut x_l, mut x_u) = (vec![unwritten_nan; n], vec![unwritten_nan; n]);
    nlp.variable_bounds(&mut x_l, &mut x_u);
    let (mut g_l, mut g_u) = (vec![unwritten_nan; m], vec![unwritten_nan; m]);
    nlp.constraint_bounds(&mut g_l, &mut g_u);
    let mut x0 = vec![unwritten_nan; n];
    nlp.initial_point(&mut x0);
    check_written("variable bounds", &[&x_l, &x_u])?;
    check_written("constraint bounds", &[&g_l, &g_u])?;
    check_written("initial point", &[&x0])?;
    check_bounds("variable bounds", &mut x_l, &mut x_u)?;
    check_bounds("constraint bounds", &mut g_l, &mut g_u)?;
    check_finite("initial point", &x0)?;
    let scaling = nlp.scaling();
    if let Some(s) = &scaling {
        check_scaling(s, n, m)?;
    }
    Ok(ProblemData {
        n,
        m,
        x_l,
        x_u,
        g_l,
        g_u,
        x0,
        jac,
        hess,
        scaling,
    })
}

/// A NaN with a payload no arithmetic produces: marks entries a callback
/// did not write (a NaN the callback wrote is reported as not finite).
const UNWRITTEN_BITS: u64 = 0x7ff8_0000_dead_beef;

fn unwritten(v: f64) -> bool {
    v.to_bits() == UNWRITTEN_BITS
}

/// A callback that wrote a prefix of its arrays and left the rest untouched
/// was written for a smaller dimension than declared: a length error. (One
/// that wrote nothing is reported as a non-finite entry 0.)
fn check_written(what: &str, arrays: &[&[f64]]) -> Result<(), ProblemError> {
    let len = arrays.first().map_or(0, |a| a.len());
    let written = (0..len)
        .rev()
        .find(|&i| arrays.iter().any(|a| !unwritten(a[i])))
        .map_or(0, |i| i + 1);
    if written == len || written == 0 {
        return Ok(());
    }
    Err(ProblemError::Length {
        what: format!("{what} written by the problem (declared dimension)"),
        expected: len,
        actual: written,
    })
}

fn check_bounds(
    what: &'static str,
    lower: &mut [f64],
    upper: &mut [f64],
) -> Result<(), ProblemError> {
    for (index, (lo, up)) in lower.iter_mut().zip(upper.iter_mut()).enumerate() {
        for value in [*lo, *up] {
            if value.is_nan() {
                return Err(ProblemError::NotFinite { what, index, value });
            }
        }
        if *lo == f64::INFINITY {
            return Err(ProblemError::InfiniteBound {
                what,
                index,
                value: *lo,
            });
        }
        if *up == f64::NEG_INFINITY {
            return Err(ProblemError::InfiniteBound {
                what,
                index,
                value: *up,
            });
        }
        if lo > up {
            return Err(ProblemError::InvertedBounds {
                what,
                index,
                lower: *lo,
                upper: *up,
            });
        }
        *lo = lo.max(-IPOPT_INFINITY);
        *up = up.min(IPOPT_INFINITY);
    }
    Ok(())
}

pub(crate) fn check_finite(what: &'static str, values: &[f64]) -> Result<(), ProblemError> {
    // The or-reduction vectorises; the search runs only to report a bad entry.
    if !values.iter().fold(false, |bad, v| bad | !v.is_finite()) {
        return Ok(());
    }
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(ProblemError::NotFinite {
            what,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

fn check_len(what: &str, expected: usize, actual: usize) -> Result<(), ProblemError> {
    if expected == actual {
        Ok(())
    } else {
        Err(ProblemError::Length {
            what: what.to_owned(),
            expected,
            actual,
        })
    }
}

fn check_shape(what: &str, s: &Sparsity, rows: usize, cols: usize) -> Result<(), ProblemError> {
    check_len(&format!("{what} rows"), rows, s.rows())?;
    check_len(&format!("{what} columns"), cols, s.cols())
}

fn check_scaling(s: &Scaling, n: usize, m: usize) -> Result<(), ProblemError> {
    check_finite("objective scaling", &[s.objective])?;
    if let Some(v) = &s.variables {
        check_len("variable scaling", n, v.len())?;
        check_finite("variable scaling", v)?;
    }
    if let Some(c) = &s.constraints {
        check_len("constraint scaling", m, c.len())?;
        check_finite("constraint scaling", c)?;
    }
    Ok(())
}

pub(crate) fn check_warm_start(w: &WarmStart, n: usize, m: usize) -> Result<(), ProblemError> {
    check_len("warm start x", n, w.x.len())?;
    check_len("warm start lambda", m, w.lambda.len())?;
    check_len("warm start z_l", n, w.z_l.len())?;
    check_len("warm start z_u", n, w.z_u.len())?;
    check_finite("warm start x", &w.x)?;
    check_finite("warm start lambda", &w.lambda)?;
    check_finite("warm start z_l", &w.z_l)?;
    check_finite("warm start z_u", &w.z_u)?;
    for (what, z) in [("warm start z_l", &w.z_l), ("warm start z_u", &w.z_u)] {
        if let Some(index) = z.iter().position(|&v| v < 0.0) {
            return Err(ProblemError::Negative {
                what,
                index,
                value: z[index],
            });
        }
    }
    Ok(())
}
