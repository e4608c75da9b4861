//! The stage cost of a horizon: Σ_k w_k q (θ_O,k − θ̄_O,k)² + Σ_k r ‖u_k‖² + ρ_σ Σ σ, with
//! w_k = 0 for knots before `tracked_from` (the TO does not track its fixed start).

use crate::mechanics::{NV, TH_O, U_X, U_Y};

#[derive(Clone, Debug, PartialEq)]
pub struct StageCost {
    /// q: weight of (θ_O,k − θ̄_O,k)² [1/rad²] (the TO's q_O, the MPC's q_M).
    pub q_theta_o: f64,
    /// r: weight of ‖u_k‖² [1/N²].
    pub r: f64,
    /// ρ_σ: weight of each slack [1/rad].
    pub slack_weight: f64,
    /// The first knot whose θ_O is tracked.
    pub tracked_from: usize,
    /// θ̄_O,k per knot (rad).
    pub targets_rad: Vec<f64>,
}

/// The cost's parts at a point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CostParts {
    /// Σ w_k q (θ_O,k − θ̄_O,k)².
    pub tracking: f64,
    /// Σ r ‖u_k‖².
    pub force: f64,
    /// ρ_σ Σ σ.
    pub slack: f64,
}

impl CostParts {
    pub fn total(&self) -> f64 {
        self.tracking + self.force + self.slack
    }
}

impl StageCost {
    /// The tracking weight of knot `k`.
    fn weight(&self, k: usize) -> f64 {
        if k >= self.tracked_from {
            self.q_theta_o
        } else {
            0.0
        }
    }

    /// The parts at `x` = knots (NV each) then slacks.
    pub fn parts(&self, x: &[f64]) -> CostParts {
        let split = NV * self.targets_rad.len();
        let mut p = CostParts::default();
        let knots = x[..split].chunks_exact(NV).zip(&self.targets_rad);
        for (k, (z, target)) in knots.enumerate() {
            p.tracking += self.weight(k) * (z[TH_O] - target).powi(2);
            p.force += self.r * (z[U_X] * z[U_X] + z[U_Y] * z[U_Y]);
        }
        p.slack = self.slack_weight * x[split..].iter().sum::<f64>();
        p
    }

    pub fn gradient(&self, x: &[f64], grad: &mut [f64]) {
        let split = NV * self.targets_rad.len();
        let (knot_grad, slack_grad) = grad.split_at_mut(split);
        let knots = x[..split]
            .chunks_exact(NV)
            .zip(knot_grad.chunks_exact_mut(NV));
        for (k, ((z, g), target)) in knots.zip(&self.targets_rad).enumerate() {
            g.fill(0.0);
            g[TH_O] = 2.0 * self.weight(k) * (z[TH_O] - target);
            g[U_X] = 2.0 * self.r * z[U_X];
            g[U_Y] = 2.0 * self.r * z[U_Y];
        }
        slack_grad.fill(self.slack_weight);
    }

    /// The diagonal of knot `k`'s cost Hessian at (θ_O, u_x, u_y).
    pub fn hessian_diagonal(&self, k: usize) -> [f64; 3] {
        [2.0 * self.weight(k), 2.0 * self.r, 2.0 * self.r]
    }
}
