//! A horizon of identical knots laid out back to back (variables NV per
//! knot, rows NR per knot): the knot blocks of g, its Jacobian and the
//! Hessian of the Lagrangian, and the rate rows between consecutive knots,
//! shared by the trajectory optimisation and the MPC so that both assemble
//! the same rows the same way.

use super::{KnotModel, NR, NV, TH_O, TH_T};

/// The knot variables whose change per interval is rate-bounded, in row order.
pub const RATE_VARS: [usize; 2] = [TH_O, TH_T];
/// Rate rows per interval.
pub const RATE_ROWS: usize = RATE_VARS.len();
/// Jacobian entries per interval: −1 at knot k, +1 at knot k+1, per row.
pub const RATE_NNZ: usize = 2 * RATE_ROWS;

/// Rate rows z_{k+1}[v] − z_k[v], v in [`RATE_VARS`], of every pair of consecutive
/// knots of `x` (knot-major) into `out` ([`RATE_ROWS`] per interval).
pub fn chain_rate_rows(x: &[f64], out: &mut [f64]) {
    let pairs = x.chunks_exact(NV).zip(x.chunks_exact(NV).skip(1));
    for ((a, b), rows) in pairs.zip(out.chunks_exact_mut(RATE_ROWS)) {
        for (row, &v) in rows.iter_mut().zip(&RATE_VARS) {
            *row = b[v] - a[v];
        }
    }
}

/// Jacobian values of those rows, entries ordered per row as (knot k, knot k + 1).
pub fn chain_rate_jacobian_values(out: &mut [f64]) {
    for pair in out.chunks_exact_mut(2) {
        pair[0] = -1.0;
        pair[1] = 1.0;
    }
}

impl KnotModel {
    /// Rows of every knot of `x` (knot-major) into `out` (NR per knot).
    pub fn chain_rows(&self, x: &[f64], out: &mut [f64]) {
        for (z, g) in x.chunks_exact(NV).zip(out.chunks_exact_mut(NR)) {
            self.rows(z, g);
        }
    }

    /// Jacobian values of every knot, `jacobian_structure().len()` per knot.
    pub fn chain_jacobian_values(&self, x: &[f64], out: &mut [f64]) {
        let nnz = self.jacobian_structure().len();
        for (z, v) in x.chunks_exact(NV).zip(out.chunks_exact_mut(nnz)) {
            self.jacobian_values(z, v);
        }
    }

    /// Hessian blocks of every knot (`hessian_structure().len()` per knot),
    /// then `add_cost(k, block)` adds knot k's cost terms in place.
    pub fn chain_hessian_values(
        &self,
        x: &[f64],
        lambda: &[f64],
        out: &mut [f64],
        mut add_cost: impl FnMut(usize, &mut [f64]),
    ) {
        let per_knot = self.hessian_structure().len();
        let knots = x.chunks_exact(NV).zip(lambda.chunks_exact(NR));
        for (k, ((z, l), block)) in knots.zip(out.chunks_exact_mut(per_knot)).enumerate() {
            self.hessian_values(z, l, block);
            add_cost(k, block);
        }
    }
}
