//! A horizon of identical knots laid out back to back (variables NV per knot, rows NR per
//! knot): the knot blocks of g, its Jacobian and the Hessian of the Lagrangian, assembled
//! the same way for every horizon ([`crate::horizon`]). Each takes one [`KnotTrig`] per
//! knot, so the three callbacks at one iterate share the trigonometry.

use super::knot::KnotTrig;
use super::{KnotModel, NR, NV};

impl KnotModel {
    /// Rows of every knot of `x` (knot-major) into `out` (NR per knot).
    pub fn chain_rows(&self, x: &[f64], trig: &mut [KnotTrig], out: &mut [f64]) {
        assert_eq!(trig.len() * NV, x.len(), "one KnotTrig per knot");
        let knots = x.chunks_exact(NV).zip(trig.iter_mut());
        for ((z, t), g) in knots.zip(out.chunks_exact_mut(NR)) {
            self.rows_with(z, t, g);
        }
    }

    /// Jacobian values of every knot, `jacobian_structure().len()` per knot.
    pub fn chain_jacobian_values(&self, x: &[f64], trig: &mut [KnotTrig], out: &mut [f64]) {
        assert_eq!(trig.len() * NV, x.len(), "one KnotTrig per knot");
        let nnz = self.jacobian_structure().len();
        let knots = x.chunks_exact(NV).zip(trig.iter_mut());
        for ((z, t), v) in knots.zip(out.chunks_exact_mut(nnz)) {
            self.jacobian_values_with(z, t, v);
        }
    }

    /// Hessian blocks of every knot (`hessian_structure().len()` per knot),
    /// then `add_cost(k, block)` adds knot k's cost terms in place.
    pub fn chain_hessian_values(
        &self,
        x: &[f64],
        trig: &mut [KnotTrig],
        lambda: &[f64],
        out: &mut [f64],
        mut add_cost: impl FnMut(usize, &mut [f64]),
    ) {
        assert_eq!(trig.len() * NV, x.len(), "one KnotTrig per knot");
        let per_knot = self.hessian_structure().len();
        let knots = x
            .chunks_exact(NV)
            .zip(trig.iter_mut())
            .zip(lambda.chunks_exact(NR));
        for (k, (((z, t), l), block)) in knots.zip(out.chunks_exact_mut(per_knot)).enumerate() {
            self.hessian_values_with(z, t, l, block);
            add_cost(k, block);
        }
    }
}
