//! Finite-difference checks of an [`Nlp`]'s derivatives, for every model.
//!
//! Central differences with step h·max(1, |x_j|). The Jacobian and Hessian
//! checks compare the full dense finite-difference matrix against the
//! declared values, so they also report non-zeros *outside* the declared
//! pattern (a missing entry) and declared entries that are zero in both
//! (candidates for an extra entry; decide over several points).

use crate::error::EvalError;
use crate::nlp::Nlp;

#[derive(Clone, Copy, Debug)]
pub struct FdOptions {
    /// Relative step.
    pub step: f64,
    /// An entry fails when |analytic − fd| > abs_tol + rel_tol·|fd|.
    pub rel_tol: f64,
    pub abs_tol: f64,
}

impl Default for FdOptions {
    fn default() -> Self {
        Self {
            step: 1e-6,
            rel_tol: 1e-5,
            abs_tol: 1e-6,
        }
    }
}

/// One disagreeing entry: (row, col) of the matrix (row 0 for a gradient).
#[derive(Clone, Debug, PartialEq)]
pub struct FdMismatch {
    pub row: usize,
    pub col: usize,
    pub analytic: f64,
    pub finite_difference: f64,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct FdReport {
    pub entries_checked: usize,
    pub max_abs_error: f64,
    /// Declared entries whose value disagrees with finite differences.
    pub mismatches: Vec<FdMismatch>,
    /// Non-zero finite differences at positions the pattern does not declare.
    pub outside_pattern: Vec<FdMismatch>,
    /// Declared entries that are zero both analytically and numerically here.
    pub zero_declared: Vec<(usize, usize)>,
}

impl FdReport {
    /// No mismatch and nothing outside the pattern.
    pub fn passed(&self) -> bool {
        self.mismatches.is_empty() && self.outside_pattern.is_empty()
    }
}

struct Dense {
    cols: usize,
    data: Vec<f64>,
}

impl Dense {
    fn new(rows: usize, cols: usize) -> Self {
        Self {
            cols,
            data: vec![0.0; rows * cols],
        }
    }
    fn at(&mut self, r: usize, c: usize) -> &mut f64 {
        &mut self.data[r * self.cols + c]
    }
    fn get(&self, r: usize, c: usize) -> f64 {
        self.data[r * self.cols + c]
    }
}

fn step_for(x: f64, opts: &FdOptions) -> f64 {
    opts.step * x.abs().max(1.0)
}

/// Central difference of a vector function, column j of the result is
/// (f(x + h e_j) − f(x − h e_j)) / 2h.
fn central_columns(
    x: &[f64],
    rows: usize,
    opts: &FdOptions,
    mut f: impl FnMut(&[f64], &mut [f64]) -> Result<(), EvalError>,
) -> Result<Dense, EvalError> {
    let n = x.len();
    let mut out = Dense::new(rows, n);
    let (mut plus, mut minus) = (vec![0.0; rows], vec![0.0; rows]);
    let mut xp = x.to_vec();
    for j in 0..n {
        let h = step_for(x[j], opts);
        xp[j] = x[j] + h;
        f(&xp, &mut plus)?;
        xp[j] = x[j] - h;
        f(&xp, &mut minus)?;
        xp[j] = x[j];
        for i in 0..rows {
            *out.at(i, j) = (plus[i] - minus[i]) / (2.0 * h);
        }
    }
    Ok(out)
}

fn compare(
    fd: &Dense,
    declared: &[(usize, usize, f64)],
    rows: usize,
    cols: usize,
    symmetric_lower: bool,
    opts: &FdOptions,
) -> FdReport {
    let mut report = FdReport::default();
    let mut seen = vec![false; rows * cols];
    for &(r, c, analytic) in declared {
        seen[r * cols + c] = true;
        let num = fd.get(r, c);
        let err = (analytic - num).abs();
        report.entries_checked += 1;
        report.max_abs_error = report.max_abs_error.max(err);
        if err > opts.abs_tol + opts.rel_tol * num.abs() {
            report.mismatches.push(FdMismatch {
                row: r,
                col: c,
                analytic,
                finite_difference: num,
            });
        }
        if analytic == 0.0 && num.abs() <= opts.abs_tol {
            report.zero_declared.push((r, c));
        }
    }
    for r in 0..rows {
        let last_col = if symmetric_lower { r + 1 } else { cols };
        for c in 0..last_col {
            let num = fd.get(r, c);
            if !seen[r * cols + c] && num.abs() > opts.abs_tol {
                report.outside_pattern.push(FdMismatch {
                    row: r,
                    col: c,
                    analytic: 0.0,
                    finite_difference: num,
                });
            }
        }
    }
    report
}

/// ∇f against central differences of f.
pub fn check_gradient<P: Nlp + ?Sized>(
    nlp: &mut P,
    x: &[f64],
    opts: &FdOptions,
) -> Result<FdReport, EvalError> {
    let n = x.len();
    let mut grad = vec![0.0; n];
    nlp.gradient(x, true, &mut grad)?;
    let fd = central_columns(x, 1, opts, |xp, out| {
        out[0] = nlp.objective(xp, true)?;
        Ok(())
    })?;
    let declared: Vec<_> = (0..n).map(|j| (0, j, grad[j])).collect();
    Ok(compare(&fd, &declared, 1, n, false, opts))
}

/// Jacobian values against central differences of g, over the full matrix.
pub fn check_jacobian<P: Nlp + ?Sized>(
    nlp: &mut P,
    x: &[f64],
    opts: &FdOptions,
) -> Result<FdReport, EvalError> {
    let (n, m) = (x.len(), nlp.num_constraints());
    let pattern = nlp.jacobian_sparsity();
    let mut values = vec![0.0; pattern.nnz()];
    nlp.jacobian_values(x, true, &mut values)?;
    let fd = central_columns(x, m, opts, |xp, out| nlp.constraints(xp, true, out))?;
    let declared: Vec<_> = pattern
        .entries()
        .zip(&values)
        .map(|((r, c), &v)| (r, c, v))
        .collect();
    Ok(compare(&fd, &declared, m, n, false, opts))
}

/// Hessian of the Lagrangian σ f + λᵀg against central differences of its
/// gradient σ∇f + Jᵀλ (lower triangle). Errors if there is no exact Hessian.
pub fn check_hessian<P: Nlp + ?Sized>(
    nlp: &mut P,
    x: &[f64],
    obj_factor: f64,
    lambda: &[f64],
    opts: &FdOptions,
) -> Result<FdReport, EvalError> {
    let n = x.len();
    let pattern = nlp
        .hessian_sparsity()
        .ok_or_else(|| EvalError("the problem declares no exact Hessian".into()))?;
    let mut values = vec![0.0; pattern.nnz()];
    nlp.hessian_values(x, true, obj_factor, lambda, &mut values)?;
    let jac = nlp.jacobian_sparsity();
    let mut jac_values = vec![0.0; jac.nnz()];
    let mut grad = vec![0.0; n];
    let fd = central_columns(x, n, opts, |xp, out| {
        nlp.gradient(xp, true, &mut grad)?;
        nlp.jacobian_values(xp, true, &mut jac_values)?;
        for (o, g) in out.iter_mut().zip(&grad) {
            *o = obj_factor * g;
        }
        for ((r, c), v) in jac.entries().zip(&jac_values) {
            out[c] += lambda[r] * v;
        }
        Ok(())
    })?;
    // fd column j holds ∂(∇L)/∂x_j: entry (i, j) = H_ij; keep i ≥ j.
    let declared: Vec<_> = pattern
        .entries()
        .zip(&values)
        .map(|((r, c), &v)| (r, c, v))
        .collect();
    Ok(compare(&fd, &declared, n, n, true, opts))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_problems::Hs071;

    #[test]
    fn hs071_derivatives_pass() {
        let mut p = Hs071::default();
        let x = [1.3, 4.1, 3.2, 1.7];
        let opts = FdOptions::default();
        assert!(check_gradient(&mut p, &x, &opts).unwrap().passed());
        assert!(check_jacobian(&mut p, &x, &opts).unwrap().passed());
        let h = check_hessian(&mut p, &x, 0.7, &[0.3, -1.1], &opts).unwrap();
        assert!(h.passed(), "{h:?}");
        assert!(h.max_abs_error < 1e-6);
    }
}
