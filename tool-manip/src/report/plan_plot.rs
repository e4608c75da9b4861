//! `plan.svg`: the angles and the forces of a plan over time, as two stacked panels.

use crate::mechanics::{F_AX, F_AY, F_N, F_T, NV, TH_G, TH_O, TH_T, U_X, U_Y};
use crate::planner::Plan;
use crate::scenario::Scenario;

use super::svg::{Figure, Panel, Series};

/// The figure of `plan`: θ_O, θ_T, θ_G and the goal in degrees; f_n, f_t, f_Ax, f_Ay, u_x, u_y
/// in newtons; both against t = k · knot period.
pub fn plan_figure(plan: &Plan, scenario: &Scenario) -> Figure {
    let duration_s = plan.knot_period_s * plan.knots.len().saturating_sub(1) as f64;
    let goal_deg = scenario.task.goal_theta_o_rad.to_degrees();
    let angle = |var: usize| move |z: &[f64; NV]| z[var].to_degrees();
    let force = |var: usize| move |z: &[f64; NV]| z[var];
    let angles = Panel::new("Angles")
        .x_label("t [s]")
        .y_label("angle [deg]")
        .x_range(0.0, duration_s)
        .series(knot_series(plan, "θ_O object", angle(TH_O)))
        .series(knot_series(plan, "θ_T tool", angle(TH_T)))
        // Dashed: θ_G = θ_T − θ_S − γ_T coincides with θ_T for P0 and would hide it.
        .series(knot_series(plan, "θ_G gripper", angle(TH_G)).dashed())
        .series(
            Series::new("θ_O,g goal", [(0.0, goal_deg), (duration_s, goal_deg)])
                .color("black")
                .dashed(),
        );
    let forces = Panel::new("Forces")
        .x_label("t [s]")
        .y_label("force [N]")
        .x_range(0.0, duration_s)
        .series(knot_series(plan, "f_n normal at B", force(F_N)))
        .series(knot_series(plan, "f_t tangential at B", force(F_T)))
        .series(knot_series(plan, "f_Ax floor x at A", force(F_AX)))
        .series(knot_series(plan, "f_Ay floor y at A", force(F_AY)))
        .series(knot_series(plan, "u_x gripper", force(U_X)))
        .series(knot_series(plan, "u_y gripper", force(U_Y)));
    Figure::new()
        .title(format!(
            "Plan: {} knots, J = {:.6} ({})",
            plan.knots.len(),
            plan.objective,
            plan.status
        ))
        .panel(angles)
        .panel(forces)
        .size(960.0, 360.0)
}

/// One value per knot against time.
fn knot_series(plan: &Plan, label: &str, value: impl Fn(&[f64; NV]) -> f64) -> Series {
    let points = plan
        .knots
        .iter()
        .enumerate()
        .map(|(k, z)| (k as f64 * plan.knot_period_s, value(z)));
    Series::new(label, points)
}
