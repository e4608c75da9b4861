//! Which rows of a horizon a point violates, by how much, and their names: for the
//! planner's residuals and for naming what an infeasible TO or MPC solve could not meet.

use ipopt::Nlp;
use serde::Serialize;

use super::nlp::HorizonNlp;

/// A violated row: its name ("E3 object moment about A at knot 7") and by how much.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RowViolation {
    pub row: String,
    pub violation: f64,
}

/// Per-row violation max(g_l − g, g − g_u, 0) of `x` (∞ for a row that is NaN).
pub fn row_violations(nlp: &mut HorizonNlp, x: &[f64]) -> Vec<f64> {
    let mut g = vec![0.0; nlp.num_constraints()];
    if nlp.constraints(x, true, &mut g).is_err() {
        return vec![f64::INFINITY; g.len()];
    }
    let (lo, up) = nlp.row_bounds();
    g.iter()
        .zip(lo.iter().zip(up))
        .map(|(&v, (&l, &u))| {
            if v.is_nan() {
                f64::INFINITY
            } else {
                (l - v).max(v - u).max(0.0)
            }
        })
        .collect()
}

/// (max equality residual, max inequality or bound violation) of `x`.
pub fn residuals(nlp: &mut HorizonNlp, x: &[f64]) -> (f64, f64) {
    let viol = row_violations(nlp, x);
    let (lo, up) = nlp.row_bounds();
    let (mut eq, mut ineq) = (0.0f64, 0.0f64);
    for (i, v) in viol.iter().enumerate() {
        if lo[i] == up[i] {
            eq = eq.max(*v);
        } else {
            ineq = ineq.max(*v);
        }
    }
    let (xl, xu) = nlp.variable_bounds_ref();
    for (i, &v) in x.iter().enumerate() {
        ineq = ineq.max((xl[i] - v).max(v - xu[i]).max(0.0));
    }
    (eq, ineq)
}

/// The `count` most violated rows of `x` (above 1e-6), named, worst first.
pub fn worst_rows(nlp: &mut HorizonNlp, x: &[f64], count: usize) -> Vec<RowViolation> {
    let viol = row_violations(nlp, x);
    let mut order: Vec<usize> = (0..viol.len()).filter(|&i| viol[i] > 1e-6).collect();
    order.sort_by(|&a, &b| viol[b].total_cmp(&viol[a]));
    order
        .into_iter()
        .take(count)
        .map(|i| RowViolation {
            row: nlp.row_name(i),
            violation: viol[i],
        })
        .collect()
}
