//! Range checks of a resolved scenario. Every error names the dotted key; comparisons are
//! written so that NaN fails them too, and nothing here can panic.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use super::error::ScenarioError;
use super::Scenario;

/// Largest accepted `task.knots`: far beyond any useful horizon, it stops absurd allocations.
pub const MAX_KNOTS: usize = 100_000;

/// Longest accepted plan, `task.knots × task.knot_period_s` (an hour; P0 lasts 200 s).
pub const MAX_PLAN_DURATION_S: f64 = 3600.0;

/// Physical limits of each scalar (every element of a vector key): a tabletop scene of a robot
/// pushing a box. Far outside them the model means nothing, and the solver and the plant lose
/// precision (a pivot 100 km from the origin) or allocate without bound (a huge knot period).
/// `(key, lowest, highest)`, inclusive; signs are checked separately.
const LIMITS: [(&str, f64, f64); 25] = [
    ("object.width_m", 0.0, 1.0),
    ("object.height_m", 0.0, 1.0),
    ("object.mass_kg", 0.0, 10.0),
    ("object.com_m", -1.0, 1.0),
    ("object.vertex_rho", 0.0, 100.0),
    ("object.pivot_m", -1.0, 1.0),
    ("tool.mass_kg", 0.0, 10.0),
    ("tool.grasp_m", -1.0, 1.0),
    ("tool.com_m", -1.0, 1.0),
    ("tool.gamma_rad", -FRAC_PI_4, FRAC_PI_4),
    ("tool.mu", 0.0, 2.0),
    ("tool.tip_width_m", 0.0, 0.2),
    ("tool.length_m", 0.0, 1.0),
    ("tool.pad_length_m", 0.0, 0.2),
    ("floor.mu", 0.0, 2.0),
    ("grasp.theta_s_rad", -FRAC_PI_4, FRAC_PI_4),
    ("grasp.u_max_n", 0.0, 1000.0),
    ("grasp.moment_max_nm", 0.0, 10.0),
    ("task.rate_theta_o_rad", 0.0, FRAC_PI_4),
    ("task.rate_theta_t_rad", 0.0, FRAC_PI_4),
    ("task.q_o", 0.0, 1e6),
    // A force weight far above the tracking weight leaves Ipopt a badly scaled problem that
    // it iterates on for minutes (r = 1e300); 1e-6 keeps R positive definite in practice.
    ("task.r", 1e-6, 1e4),
    ("task.knot_period_s", 0.05, 60.0),
    ("bounds.f_max_n", 0.0, 1000.0),
    ("bounds.theta_o_margin_rad", 0.0, FRAC_PI_4),
];

/// Slack for boundary comparisons of values that went through decimal text.
const ANGLE_TOL_RAD: f64 = 1e-9;

pub(crate) fn validate(s: &Scenario) -> Result<(), ScenarioError> {
    check_finite(s)?;
    check_signs(s)?;
    check_limits(s)?;
    check_ranges(s)?;
    check_start(s)?;
    check_reachable(s)
}

/// Sign rule of a scalar field.
#[derive(Clone, Copy)]
enum Sign {
    Positive,
    NonNegative,
}

impl Sign {
    fn check(self, field: &str, value: f64) -> Result<(), ScenarioError> {
        let (ok, rule) = match self {
            Self::Positive => (value > 0.0, "must be > 0"),
            Self::NonNegative => (value >= 0.0, "must be ≥ 0"),
        };
        if ok {
            Ok(())
        } else {
            Err(ScenarioError::invalid(
                field,
                format!("{rule}, got {value}"),
            ))
        }
    }
}

fn check_finite(s: &Scenario) -> Result<(), ScenarioError> {
    match s
        .numbers()
        .into_iter()
        .find(|(_, value)| !value.is_finite())
    {
        Some((field, value)) => Err(ScenarioError::invalid(
            field,
            format!("must be finite, got {value}"),
        )),
        None => Ok(()),
    }
}

fn check_signs(s: &Scenario) -> Result<(), ScenarioError> {
    use Sign::{NonNegative, Positive};
    let (o, t, g, k, b) = (&s.object, &s.tool, &s.grasp, &s.task, &s.bounds);
    let rules = [
        ("object.width_m", o.width_m, Positive),
        ("object.height_m", o.height_m, Positive),
        ("object.mass_kg", o.mass_kg, Positive),
        ("object.vertex_rho", o.vertex_rho, Positive),
        ("tool.mass_kg", t.mass_kg, Positive),
        ("tool.mu", t.mu, NonNegative),
        ("tool.tip_width_m", t.tip_width_m, Positive),
        ("tool.length_m", t.length_m, Positive),
        ("tool.pad_length_m", t.pad_length_m, Positive),
        ("floor.mu", s.floor.mu, NonNegative),
        ("grasp.u_max_n", g.u_max_n, Positive),
        ("grasp.moment_max_nm", g.moment_max_nm, NonNegative),
        ("task.rate_theta_o_rad", k.rate_theta_o_rad, Positive),
        ("task.rate_theta_t_rad", k.rate_theta_t_rad, Positive),
        ("task.q_o", k.q_o, NonNegative),
        // R = r·I₂ must be positive definite (the paper's assumption, and Hessian regularity).
        ("task.r", k.r, Positive),
        ("task.knot_period_s", k.knot_period_s, Positive),
        ("bounds.f_max_n", b.f_max_n, Positive),
        ("bounds.f_n_min_n", b.f_n_min_n, NonNegative),
        (
            "bounds.theta_o_margin_rad",
            b.theta_o_margin_rad,
            NonNegative,
        ),
    ];
    rules
        .into_iter()
        .try_for_each(|(field, value, sign)| sign.check(field, value))
}

fn check_limits(s: &Scenario) -> Result<(), ScenarioError> {
    for (field, value) in s.numbers() {
        let Some(&(_, low, high)) = LIMITS.iter().find(|(key, ..)| *key == field) else {
            continue;
        };
        if !(low..=high).contains(&value) {
            let reason = format!("must be in [{low:?}, {high:?}] (physical limit), got {value:?}");
            return Err(ScenarioError::invalid(field, reason));
        }
    }
    Ok(())
}

fn check_ranges(s: &Scenario) -> Result<(), ScenarioError> {
    let knots = s.task.knots;
    if !(2..=MAX_KNOTS).contains(&knots) {
        let reason = format!("must be in [2, {MAX_KNOTS}], got {knots}");
        return Err(ScenarioError::invalid("task.knots", reason));
    }
    let duration = knots as f64 * s.task.knot_period_s;
    if duration > MAX_PLAN_DURATION_S {
        let reason = format!(
            "the plan would last task.knots × task.knot_period_s = {knots} × {} = {duration} s, \
             above {MAX_PLAN_DURATION_S} s",
            s.task.knot_period_s
        );
        return Err(ScenarioError::invalid("task.knot_period_s", reason));
    }
    let kappa = s.bounds.kappa_rad;
    if !(kappa > 0.0 && kappa < FRAC_PI_4) {
        let reason =
            format!("must be in (0, π/4) so that G1 [π/2+κ, π−κ] is non-empty, got {kappa}");
        return Err(ScenarioError::invalid("bounds.kappa_rad", reason));
    }
    let f_max = s.bounds.f_max_n;
    let f_n_min = s.bounds.f_n_min_n;
    // Both are finite here (check_finite ran first), so `>=` is the exact negation of `<`.
    if f_n_min >= f_max {
        let reason = format!("must be < bounds.f_max_n = {f_max}, got {f_n_min}");
        return Err(ScenarioError::invalid("bounds.f_n_min_n", reason));
    }
    let o = &s.object;
    let [x, y] = o.com_m;
    // The box's mass lies in [0, w] × [0, h], so its COM does too.
    if !((0.0..=o.width_m).contains(&x) && (0.0..=o.height_m).contains(&y)) {
        let reason = format!(
            "must lie in the box [0, {}] × [0, {}] m (its mass is there), got [{x}, {y}]",
            o.width_m, o.height_m
        );
        return Err(ScenarioError::invalid("object.com_m", reason));
    }
    check_tool_points(s)?;
    let goal = s.task.goal_theta_o_rad;
    if !(goal > 0.0 && goal <= FRAC_PI_2 + ANGLE_TOL_RAD) {
        let reason = format!(
            "must be in (0, π/2]: the single-pivot model cannot tip past the upright, got {goal}"
        );
        return Err(ScenarioError::invalid("task.goal_theta_o_rad", reason));
    }
    Ok(())
}

/// The grasp centre and the tool's COM lie on the stick: it runs from the tip face (y_T = 0)
/// back along the grasp's direction for tool.length_m.
fn check_tool_points(s: &Scenario) -> Result<(), ScenarioError> {
    let t = &s.tool;
    let [gx, gy] = t.grasp_m;
    // Both finite here (check_finite ran first), so `>=` is the exact negation of `<`.
    if gy >= 0.0 {
        let reason = format!("must lie behind the tip face (y < 0 in Σ_T), got [{gx}, {gy}]");
        return Err(ScenarioError::invalid("tool.grasp_m", reason));
    }
    let reach = gx.hypot(gy);
    if reach > t.length_m {
        let reason = format!(
            "must reach the grasp, |tool.grasp_m| = {reach} m behind the tip, got {}",
            t.length_m
        );
        return Err(ScenarioError::invalid("tool.length_m", reason));
    }
    let along = (t.com_m[0] * gx + t.com_m[1] * gy) / reach;
    if !(0.0..=t.length_m).contains(&along) {
        let reason = format!(
            "must lie along the stick, 0 to tool.length_m = {} m behind the tip, got {along} m",
            t.length_m
        );
        return Err(ScenarioError::invalid("tool.com_m", reason));
    }
    Ok(())
}

/// θ_O,0 = 0, so the start's relative angle δ_0 is θ_T,s itself and must satisfy G1.
fn check_start(s: &Scenario) -> Result<(), ScenarioError> {
    let kappa = s.bounds.kappa_rad;
    let (low, high) = (FRAC_PI_2 + kappa, PI - kappa);
    let delta_0 = s.task.start_theta_t_rad - 0.0;
    if delta_0 >= low - ANGLE_TOL_RAD && delta_0 <= high + ANGLE_TOL_RAD {
        return Ok(());
    }
    let reason = format!(
        "δ_0 = θ_T,s − θ_O,0 = {delta_0} must lie in the G1 range [π/2+κ, π−κ] = [{low}, {high}] \
         (bounds.kappa_rad = {kappa})"
    );
    Err(ScenarioError::invalid("task.start_theta_t_rad", reason))
}

/// θ_O,N = θ_O,g is a hard bound, so N knots at Δ_O per knot must cover the goal.
fn check_reachable(s: &Scenario) -> Result<(), ScenarioError> {
    let task = &s.task;
    let reach = task.knots as f64 * task.rate_theta_o_rad;
    if reach >= task.goal_theta_o_rad * (1.0 - 1e-12) {
        return Ok(());
    }
    let reason = format!(
        "goal unreachable: task.knots × task.rate_theta_o_rad = {} × {} = {reach} rad < \
         task.goal_theta_o_rad = {}; raise task.knots or task.rate_theta_o_rad",
        task.knots, task.rate_theta_o_rad, task.goal_theta_o_rad
    );
    Err(ScenarioError::invalid("task.knots", reason))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::keys;

    /// Applies `edit` to P0 and returns the field the validation error names.
    fn failing_field(edit: impl FnOnce(&mut Scenario)) -> String {
        let mut s = Scenario::p0();
        edit(&mut s);
        match s.validate() {
            Err(ScenarioError::Invalid { field, reason }) => {
                assert!(!reason.is_empty());
                assert!(
                    keys::keys().any(|doc| doc.key() == field),
                    "{field} is not a key"
                );
                field
            }
            other => panic!("expected Invalid, got {other:?}"),
        }
    }

    #[test]
    fn p0_and_every_catalogue_combination_pass_range_checks() {
        assert!(Scenario::p0().validate().is_ok());
        for o in crate::scenario::catalog::objects() {
            for t in crate::scenario::catalog::tools() {
                let text = format!("object = \"{}\"\ntool = \"{}\"\nfloor = \"S5\"", o.id, t.id);
                let s = Scenario::from_toml_str(&text).unwrap();
                assert!(s.validate().is_ok(), "{} {}", o.id, t.id);
            }
        }
    }

    #[test]
    fn a_com_outside_the_box_is_refused() {
        for com in [[0.5, 0.05], [0.05, -0.01], [-1e-3, 0.07], [0.05, 0.151]] {
            assert_eq!(
                failing_field(|s| s.object.com_m = com),
                "object.com_m",
                "{com:?}"
            );
        }
        // On the boundary is still a box.
        let mut s = Scenario::p0();
        s.object.com_m = [s.object.width_m, 0.0];
        assert!(validate(&s).is_ok());
    }

    #[test]
    fn non_finite_values_name_their_field() {
        assert_eq!(
            failing_field(|s| s.object.com_m[1] = f64::NAN),
            "object.com_m"
        );
        assert_eq!(
            failing_field(|s| s.tool.gamma_rad = f64::INFINITY),
            "tool.gamma_rad"
        );
        assert_eq!(
            failing_field(|s| s.grasp.theta_s_rad = f64::NAN),
            "grasp.theta_s_rad"
        );
        assert_eq!(
            failing_field(|s| s.object.pivot_m[0] = f64::NEG_INFINITY),
            "object.pivot_m"
        );
        assert_eq!(
            failing_field(|s| s.bounds.f_max_n = f64::INFINITY),
            "bounds.f_max_n"
        );
    }

    #[test]
    fn values_outside_their_physical_limits_name_their_field() {
        assert_eq!(
            failing_field(|s| s.object.pivot_m = [1e5, 0.0]),
            "object.pivot_m"
        );
        assert_eq!(
            failing_field(|s| s.tool.tip_width_m = 1e9),
            "tool.tip_width_m"
        );
        assert_eq!(failing_field(|s| s.task.r = 1e300), "task.r");
        for period in [1e300, 1e-300, 0.04] {
            assert_eq!(
                failing_field(|s| s.task.knot_period_s = period),
                "task.knot_period_s"
            );
        }
        // Each period is allowed, but 160 knots of 30 s last longer than an hour.
        assert_eq!(
            failing_field(|s| s.task.knot_period_s = 30.0),
            "task.knot_period_s"
        );
        let mut s = Scenario::p0();
        s.object.pivot_m = [1.0, 0.0];
        s.task.knot_period_s = 0.05;
        assert!(s.validate().is_ok(), "the limits themselves are allowed");
    }

    #[test]
    fn sizes_and_masses_must_be_positive() {
        assert_eq!(failing_field(|s| s.object.width_m = 0.0), "object.width_m");
        assert_eq!(
            failing_field(|s| s.object.height_m = -0.1),
            "object.height_m"
        );
        assert_eq!(failing_field(|s| s.object.mass_kg = 0.0), "object.mass_kg");
        assert_eq!(failing_field(|s| s.tool.mass_kg = -1.0), "tool.mass_kg");
        assert_eq!(
            failing_field(|s| s.tool.tip_width_m = 0.0),
            "tool.tip_width_m"
        );
        assert_eq!(failing_field(|s| s.tool.length_m = 0.0), "tool.length_m");
        // The grasp (0.2 m behind the tip) beyond a 1 cm stick, a grasp in front of the tip
        // face, a COM past the stick's end.
        assert_eq!(failing_field(|s| s.tool.length_m = 0.01), "tool.length_m");
        assert_eq!(
            failing_field(|s| s.tool.grasp_m = [-1.0, 0.07]),
            "tool.grasp_m"
        );
        assert_eq!(failing_field(|s| s.tool.com_m = [0.0, -0.35]), "tool.com_m");
        assert_eq!(
            failing_field(|s| s.tool.pad_length_m = -0.02),
            "tool.pad_length_m"
        );
        assert_eq!(
            failing_field(|s| s.task.knot_period_s = 0.0),
            "task.knot_period_s"
        );
    }

    #[test]
    fn friction_must_be_non_negative_and_zero_is_allowed() {
        assert_eq!(failing_field(|s| s.floor.mu = -0.1), "floor.mu");
        assert_eq!(failing_field(|s| s.tool.mu = -0.1), "tool.mu");
        let mut s = Scenario::p0();
        s.floor.mu = 0.0;
        s.tool.mu = 0.0;
        assert!(s.validate().is_ok());
    }

    #[test]
    fn vertex_rho_must_be_positive() {
        assert_eq!(
            failing_field(|s| s.object.vertex_rho = 0.0),
            "object.vertex_rho"
        );
    }

    #[test]
    fn knots_must_be_in_range() {
        assert_eq!(failing_field(|s| s.task.knots = 1), "task.knots");
        assert_eq!(
            failing_field(|s| s.task.knots = MAX_KNOTS + 1),
            "task.knots"
        );
    }

    #[test]
    fn kappa_must_leave_g1_non_empty() {
        assert_eq!(
            failing_field(|s| s.bounds.kappa_rad = 0.0),
            "bounds.kappa_rad"
        );
        assert_eq!(
            failing_field(|s| s.bounds.kappa_rad = FRAC_PI_4),
            "bounds.kappa_rad"
        );
        assert_eq!(
            failing_field(|s| s.bounds.kappa_rad = -0.1),
            "bounds.kappa_rad"
        );
    }

    #[test]
    fn rates_weights_and_force_bounds() {
        assert_eq!(
            failing_field(|s| s.task.rate_theta_o_rad = 0.0),
            "task.rate_theta_o_rad"
        );
        assert_eq!(
            failing_field(|s| s.task.rate_theta_t_rad = -0.03),
            "task.rate_theta_t_rad"
        );
        assert_eq!(failing_field(|s| s.task.q_o = -1.0), "task.q_o");
        assert_eq!(failing_field(|s| s.task.r = 0.0), "task.r");
        assert_eq!(failing_field(|s| s.bounds.f_max_n = 0.0), "bounds.f_max_n");
        assert_eq!(
            failing_field(|s| s.bounds.f_n_min_n = -0.5),
            "bounds.f_n_min_n"
        );
        assert_eq!(
            failing_field(|s| s.bounds.f_n_min_n = 50.0),
            "bounds.f_n_min_n"
        );
        assert_eq!(
            failing_field(|s| s.bounds.theta_o_margin_rad = -0.01),
            "bounds.theta_o_margin_rad"
        );
        let mut s = Scenario::p0();
        s.task.q_o = 0.0;
        assert!(
            s.validate().is_ok(),
            "q_O = 0 is allowed (Q is only semidefinite)"
        );
    }

    #[test]
    fn grasp_limits() {
        assert_eq!(failing_field(|s| s.grasp.u_max_n = 0.0), "grasp.u_max_n");
        assert_eq!(
            failing_field(|s| s.grasp.moment_max_nm = -0.01),
            "grasp.moment_max_nm"
        );
    }

    #[test]
    fn goal_must_be_in_zero_to_half_pi() {
        assert_eq!(
            failing_field(|s| s.task.goal_theta_o_rad = 0.0),
            "task.goal_theta_o_rad"
        );
        assert_eq!(
            failing_field(|s| s.task.goal_theta_o_rad = 1.6),
            "task.goal_theta_o_rad"
        );
        let mut s = Scenario::p0();
        s.task.goal_theta_o_rad = FRAC_PI_2;
        s.task.knots = 300;
        assert!(
            s.validate().is_ok(),
            "π/2 is a valid (if infeasible at μ_A = 0.5) goal"
        );
    }

    #[test]
    fn start_must_satisfy_g1() {
        assert_eq!(
            failing_field(|s| s.task.start_theta_t_rad = FRAC_PI_2),
            "task.start_theta_t_rad"
        );
        assert_eq!(
            failing_field(|s| s.task.start_theta_t_rad = PI),
            "task.start_theta_t_rad"
        );
        // A larger κ makes P0's δ_0 = 100° fall outside G1.
        assert_eq!(
            failing_field(|s| s.bounds.kappa_rad = 0.2),
            "task.start_theta_t_rad"
        );
        let mut s = Scenario::p0();
        s.task.start_theta_t_rad = PI - s.bounds.kappa_rad;
        assert!(s.validate().is_ok(), "the upper G1 bound itself is allowed");
    }

    #[test]
    fn goal_must_be_reachable_within_the_horizon() {
        let mut s = Scenario::p0();
        s.task.knots = 100; // 100 × 0.0075 = 0.75 < π/3
        let err = s.validate().unwrap_err();
        assert_eq!(err.field(), Some("task.knots"));
        assert!(err.to_string().contains("task.rate_theta_o_rad"), "{err}");
        assert_eq!(
            failing_field(|s| s.task.rate_theta_o_rad = 0.006),
            "task.knots"
        );
        s.task.knots = 140; // 140 × 0.0075 = 1.05 ≥ π/3
        assert!(s.validate().is_ok());
    }
}
