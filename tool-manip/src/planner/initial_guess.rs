//! The deterministic initial guess of MODEL.md §2.8: θ_O ramps at its rate
//! bound, δ swings linearly from δ_0 to 165°, forces at rough static values.

use crate::mechanics::{F_AY, F_N, NV, TH_G, TH_O, TH_T, U_Y};
use crate::scenario::Scenario;

/// δ at the goal in the guess (between δ* ≈ 146° and the G1 upper bound).
const GUESS_FINAL_DELTA_RAD: f64 = 165.0 * std::f64::consts::PI / 180.0;

pub fn initial_guess(s: &Scenario) -> Vec<f64> {
    let goal = s.task.goal_theta_o_rad;
    let delta_0 = s.task.start_theta_t_rad; // θ_O,0 = 0
    let weight_o = s.object.mass_kg * crate::params::GRAVITY_MPS2;
    let mut x = vec![0.0; NV * (s.task.knots + 1)];
    for (k, z) in x.chunks_exact_mut(NV).enumerate() {
        let theta_o = goal.min(k as f64 * s.task.rate_theta_o_rad);
        let progress = theta_o / goal;
        let theta_t = theta_o + delta_0 + progress * (GUESS_FINAL_DELTA_RAD - delta_0);
        z[TH_O] = theta_o;
        z[TH_T] = theta_t;
        z[TH_G] = theta_t - s.grasp.theta_s_rad - s.tool.gamma_rad;
        z[F_AY] = weight_o;
        z[F_N] = 1.0;
        z[U_Y] = 1.0;
    }
    x
}
