//! Variable bounds of a knot (MODEL.md §2.7): written once, used by every horizon.

use crate::mechanics::NV;
use crate::scenario::Scenario;

/// Lower and upper bounds of one knot's variables, in `TH_O`..`U_Y` order: θ_O within the
/// task's range and margin, θ_T and θ_G free, forces within ±f_max (f_Ay ≥ 0, f_n ≥ f_n,min),
/// gripper forces within ±u_max.
pub fn knot_variable_bounds(s: &Scenario) -> ([f64; NV], [f64; NV]) {
    let (f_max, u_max) = (s.bounds.f_max_n, s.grasp.u_max_n);
    let (goal, margin) = (s.task.goal_theta_o_rad, s.bounds.theta_o_margin_rad);
    let inf = f64::INFINITY;
    #[rustfmt::skip]
    let lower = [-margin, -inf, -inf, -f_max, 0.0, -f_max, s.bounds.f_n_min_n, -u_max, -u_max];
    #[rustfmt::skip]
    let upper = [goal + margin, inf, inf, f_max, f_max, f_max, f_max, u_max, u_max];
    (lower, upper)
}
