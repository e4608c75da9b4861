//! Named physical violations of a knot and the planner's feasibility screens (MODEL.md §2.6-2.8, §4).
//!
//! The screens use [`static_knot`], so they are exact only for the paper's zero-moment grasp
//! (`grasp.moment_max_nm == 0`). With a bounded grasp moment the NLP has more freedom and a
//! failed screen is not a proof of infeasibility.

use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, PI};
use std::fmt;

use super::statics::static_knot;
use super::{F_AX, F_AY, F_N, F_T, NV, TH_O, TH_T, U_X, U_Y, VAR_NAMES};
use crate::params::ModelParams;

/// Relative slack on every check. Ipopt's default bound_relax_factor (1e-8) lets solutions
/// overshoot bounds by 1e-8·max(1, |bound|); such knots must not be reported as violations.
const TOL: f64 = 1e-7;

/// Allowed overshoot of a bound `limit`.
fn slack(limit: f64) -> f64 {
    TOL * limit.abs().max(1.0)
}

/// Grid size of the δ scan in [`goal_screen`].
const GOAL_GRID_POINTS: usize = 4001;

/// Bounds that are not part of [`ModelParams`] (MODEL.md §2.7).
#[derive(Clone, Debug, PartialEq)]
pub struct KnotLimits {
    /// κ: margin of G1, δ ∈ [π/2 + κ, π − κ].
    pub kappa_rad: f64,
    /// F_max on |f_Ax|, f_Ay, |f_t|, f_n.
    pub f_max_n: f64,
    /// f_n,min.
    pub f_n_min_n: f64,
    /// u_max on |u_x|, |u_y|.
    pub u_max_n: f64,
}

impl KnotLimits {
    /// The P0 limits: κ = 10°, F_max = 50 N, f_n,min = 0.5 N, u_max = 15/√2 N.
    pub fn p0() -> Self {
        Self {
            kappa_rad: 10f64.to_radians(),
            f_max_n: 50.0,
            f_n_min_n: 0.5,
            u_max_n: 15.0 * FRAC_1_SQRT_2,
        }
    }
}

impl Default for KnotLimits {
    fn default() -> Self {
        Self::p0()
    }
}

/// The physical condition a knot violates. For the three friction-like conditions `actual`
/// is the coefficient the knot needs (|tangential|/normal; ∞ if the normal force is ≤ 0).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Condition {
    /// I1/I2: |f_Ax| ≤ μ_A f_Ay. actual = required μ_A, limit = μ_A.
    FloorFriction,
    /// f_Ay ≥ 0: the object would lift off the floor at A. actual = f_Ay, limit = 0.
    FloorContact,
    /// I3/I4: |f_t| ≤ μ_B f_n. actual = required μ_B, limit = μ_B.
    ToolFriction,
    /// I5/I6: |f_x^V| ≤ ρ f_y^V. actual = required ρ, limit = ρ.
    VertexCone,
    /// f_n ≥ f_n,min: the tool would lose contact. actual = f_n, limit = f_n,min.
    MinNormalForce,
    /// |force| ≤ F_max for the variable `var`. actual = |force|, limit = F_max.
    ForceLimit { var: usize },
    /// |u| ≤ u_max for the variable `var`. actual = |u|, limit = u_max.
    GripperLimit { var: usize },
    /// G1: δ = θ_T − θ_O in [π/2 + κ, π − κ]. actual = δ, limit = the violated bound.
    ContactAngle,
    /// E3/E6 singular: no static solution at this δ. actual = limit = δ.
    NoStaticSolution,
}

/// One violated condition with the knot's value and the limit it breaks.
#[derive(Clone, Debug, PartialEq)]
pub struct Violation {
    pub condition: Condition,
    pub actual: f64,
    pub limit: f64,
    /// Dimensionless excess (≥ 0), used to rank knots: relative for coefficients and
    /// forces, absolute for force signs (in units of the object's weight) and angles (rad).
    pub severity: f64,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (a, l) = (self.actual, self.limit);
        match self.condition {
            Condition::FloorFriction => {
                write!(f, "friction at A: needs mu_A >= {a:.3} (floor has {l:.3})")
            }
            Condition::FloorContact => write!(
                f,
                "floor contact at A: f_Ay = {a:.3} N < 0 (object lifts off)"
            ),
            Condition::ToolFriction => {
                write!(f, "friction at B: needs mu_B >= {a:.3} (tool has {l:.3})")
            }
            Condition::VertexCone => write!(
                f,
                "vertex cone at B: needs rho >= {a:.3} (vertex has {l:.3})"
            ),
            Condition::MinNormalForce => {
                write!(f, "normal force at B: f_n = {a:.3} N < f_n,min = {l:.3} N")
            }
            Condition::ForceLimit { var } => {
                write!(
                    f,
                    "force limit: |{}| = {a:.3} N > F_max = {l:.3} N",
                    VAR_NAMES[var]
                )
            }
            Condition::GripperLimit { var } => {
                write!(
                    f,
                    "gripper limit: |{}| = {a:.3} N > u_max = {l:.3} N",
                    VAR_NAMES[var]
                )
            }
            Condition::ContactAngle => write!(
                f,
                "supporting-line angle G1: delta = {:.2} deg outside bound {:.2} deg",
                a.to_degrees(),
                l.to_degrees()
            ),
            Condition::NoStaticSolution => {
                write!(
                    f,
                    "no static solution at delta = {:.2} deg (E3/E6 singular)",
                    a.to_degrees()
                )
            }
        }
    }
}

/// |tangential| / normal, ∞ when the normal force is not positive.
fn friction_ratio(tangential: f64, normal: f64) -> f64 {
    if normal > 0.0 {
        tangential.abs() / normal
    } else {
        f64::INFINITY
    }
}

/// Pushes a friction-like violation if |tangential| > μ·normal + TOL.
fn check_cone(
    out: &mut Vec<Violation>,
    condition: Condition,
    tangential: f64,
    normal: f64,
    mu: f64,
) {
    if tangential.abs() > mu * normal + TOL {
        let actual = friction_ratio(tangential, normal);
        let severity = (actual - mu) / mu.max(f64::EPSILON);
        out.push(Violation {
            condition,
            actual,
            limit: mu,
            severity,
        });
    }
}

/// Pushes an upper-bound violation if |value| > limit + slack.
fn check_magnitude(out: &mut Vec<Violation>, condition: Condition, value: f64, limit: f64) {
    if value.abs() > limit + slack(limit) {
        let severity = (value.abs() - limit) / limit.max(f64::EPSILON);
        out.push(Violation {
            condition,
            actual: value.abs(),
            limit,
            severity,
        });
    }
}

/// Tool force at B in the vertex frame Σ_V, (f_x^V, f_y^V) = R(δ − 3π/4)(f_t, f_n).
fn vertex_frame_force(z: &[f64; NV]) -> (f64, f64) {
    let (s_e, c_e) = (z[TH_T] - z[TH_O] - 0.75 * PI).sin_cos();
    (c_e * z[F_T] - s_e * z[F_N], s_e * z[F_T] + c_e * z[F_N])
}

fn check_contact_angle(out: &mut Vec<Violation>, delta: f64, kappa: f64) {
    let (lo, hi) = (FRAC_PI_2 + kappa, PI - kappa);
    let bound = if delta < lo - slack(lo) {
        lo
    } else if delta > hi + slack(hi) {
        hi
    } else {
        return;
    };
    out.push(Violation {
        condition: Condition::ContactAngle,
        actual: delta,
        limit: bound,
        severity: (delta - bound).abs(),
    });
}

/// Every physical condition that knot `z` violates (empty if none). Assumes z is an
/// equilibrium (check that with `balance_residuals` or `KnotModel::rows`).
pub fn knot_violations(p: &ModelParams, z: &[f64; NV], limits: &KnotLimits) -> Vec<Violation> {
    let mut out = Vec::new();
    let weight = p.object_mass_kg * p.gravity_mps2;
    if z[F_AY] < -TOL {
        let severity = -z[F_AY] / weight.max(f64::EPSILON);
        out.push(Violation {
            condition: Condition::FloorContact,
            actual: z[F_AY],
            limit: 0.0,
            severity,
        });
    }
    check_cone(
        &mut out,
        Condition::FloorFriction,
        z[F_AX],
        z[F_AY],
        p.floor_mu,
    );
    check_cone(&mut out, Condition::ToolFriction, z[F_T], z[F_N], p.tool_mu);
    let (fv_x, fv_y) = vertex_frame_force(z);
    check_cone(&mut out, Condition::VertexCone, fv_x, fv_y, p.vertex_rho);
    if z[F_N] < limits.f_n_min_n - slack(limits.f_n_min_n) {
        let severity = (limits.f_n_min_n - z[F_N]) / limits.f_n_min_n.max(f64::EPSILON);
        out.push(Violation {
            condition: Condition::MinNormalForce,
            actual: z[F_N],
            limit: limits.f_n_min_n,
            severity,
        });
    }
    for var in [F_AX, F_AY, F_T, F_N] {
        check_magnitude(
            &mut out,
            Condition::ForceLimit { var },
            z[var],
            limits.f_max_n,
        );
    }
    for var in [U_X, U_Y] {
        check_magnitude(
            &mut out,
            Condition::GripperLimit { var },
            z[var],
            limits.u_max_n,
        );
    }
    check_contact_angle(&mut out, z[TH_T] - z[TH_O], limits.kappa_rad);
    out
}

/// Violations of the static knot at (θ_O, θ_T), or the singularity as a violation.
fn static_violations(
    p: &ModelParams,
    theta_o_rad: f64,
    theta_t_rad: f64,
    limits: &KnotLimits,
) -> Vec<Violation> {
    match static_knot(p, theta_o_rad, theta_t_rad) {
        Ok(z) => knot_violations(p, &z, limits),
        Err(_) => {
            let delta = theta_t_rad - theta_o_rad;
            vec![Violation {
                condition: Condition::NoStaticSolution,
                actual: delta,
                limit: delta,
                severity: f64::INFINITY,
            }]
        }
    }
}

/// Screens the fully determined start knot θ_O = 0, θ_T = θ_T,s. Valid for
/// `moment_max_nm == 0` only (see the module docs).
pub fn start_screen(
    p: &ModelParams,
    theta_t_start_rad: f64,
    limits: &KnotLimits,
) -> Result<(), Vec<Violation>> {
    let violations = static_violations(p, 0.0, theta_t_start_rad, limits);
    if violations.is_empty() {
        Ok(())
    } else {
        Err(violations)
    }
}

/// Feasible tool angles found by [`goal_screen`], as δ = θ_T − θ_O on the scan grid.
#[derive(Clone, Debug, PartialEq)]
pub struct DeltaWindow {
    pub lowest_rad: f64,
    pub highest_rad: f64,
    /// Feasible grid points (the feasible set need not be one interval).
    pub feasible_points: usize,
}

/// Screens the goal θ_O = θ_O,g: scans δ over the G1 range on a 4001-point grid and succeeds
/// if some δ gives a violation-free static knot; otherwise returns the violations of the
/// least-bad δ (smallest total severity). Valid for `moment_max_nm == 0` only.
pub fn goal_screen(
    p: &ModelParams,
    theta_o_goal_rad: f64,
    limits: &KnotLimits,
) -> Result<DeltaWindow, Vec<Violation>> {
    let (lo, hi) = (FRAC_PI_2 + limits.kappa_rad, PI - limits.kappa_rad);
    let mut window: Option<DeltaWindow> = None;
    let mut least_bad: Option<(f64, Vec<Violation>)> = None;
    for i in 0..GOAL_GRID_POINTS {
        let delta = lo + (hi - lo) * i as f64 / (GOAL_GRID_POINTS - 1) as f64;
        let violations = static_violations(p, theta_o_goal_rad, theta_o_goal_rad + delta, limits);
        if violations.is_empty() {
            let w = window.get_or_insert(DeltaWindow {
                lowest_rad: delta,
                highest_rad: delta,
                feasible_points: 0,
            });
            w.highest_rad = delta;
            w.feasible_points += 1;
            continue;
        }
        let badness: f64 = violations.iter().map(|v| v.severity).sum();
        if least_bad.as_ref().map_or(true, |(b, _)| badness < *b) {
            least_bad = Some((badness, violations));
        }
    }
    match (window, least_bad) {
        (Some(w), _) => Ok(w),
        (None, Some((_, violations))) => Err(violations),
        // Only reachable with an empty G1 range (κ ≥ π/4) producing no grid point at all.
        (None, None) => Err(Vec::new()),
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::FRAC_PI_3;

    use super::super::testing::p0_reference;
    use super::*;

    fn p0_start() -> f64 {
        FRAC_PI_2 + 10f64.to_radians()
    }

    fn required_floor_mu(violations: &[Violation]) -> Option<f64> {
        violations
            .iter()
            .find(|v| v.condition == Condition::FloorFriction)
            .map(|v| v.actual)
    }

    #[test]
    fn p0_start_passes_and_needs_mu_a_0_367() {
        let p = ModelParams::p0();
        let limits = KnotLimits::p0();
        assert_eq!(start_screen(&p, p0_start(), &limits), Ok(()));
        let mut slippery = p.clone();
        slippery.floor_mu = 0.34;
        let violations = start_screen(&slippery, p0_start(), &limits).unwrap_err();
        for v in &violations {
            eprintln!("start, mu_A = 0.34: {v}");
        }
        assert_eq!(violations.len(), 1);
        let mu = required_floor_mu(&violations).expect("floor friction named");
        eprintln!("required mu_A at start: {mu:.6}");
        assert!((mu - 0.367).abs() < 5e-4, "mu_A required {mu}");
        assert!(violations[0]
            .to_string()
            .contains("friction at A: needs mu_A >= 0.367"));
    }

    #[test]
    fn p0_goal_60_deg_passes() {
        let w = goal_screen(&ModelParams::p0(), FRAC_PI_3, &KnotLimits::p0()).expect("feasible");
        eprintln!(
            "goal 60 deg: feasible delta {:.2}..{:.2} deg ({} points)",
            w.lowest_rad.to_degrees(),
            w.highest_rad.to_degrees(),
            w.feasible_points
        );
        assert!(w.feasible_points > 0);
    }

    /// MODEL.md §4-2 says holding at 90° needs μ_A ≥ c_y/w = 0.75. That assumes a horizontal
    /// push (δ = π) and no tangential force. With G1's margin (δ ≤ π − κ = 170°) the push is
    /// ≥ 10° below horizontal, and T1's weight adds f_t = +0.1208 N: at δ = 170°,
    /// f_n = 3.3224 N, F_B = (3.2509, −0.6959) N, so μ_A ≥ 3.2509 / (2.943 + 0.6959) = 0.8934.
    #[test]
    fn goal_90_deg_needs_mu_a_0_893_with_margin() {
        let mut p = ModelParams::p0();
        let limits = KnotLimits::p0();
        let violations = goal_screen(&p, FRAC_PI_2, &limits).unwrap_err();
        for v in &violations {
            eprintln!("goal 90 deg, mu_A = 0.5: {v}");
        }
        let mu = required_floor_mu(&violations).expect("floor friction named");
        eprintln!("required mu_A at 90 deg (kappa = 10 deg): {mu:.6}");
        assert!((mu - 0.8934).abs() < 1e-3, "mu_A required {mu}");
        assert!(violations[0]
            .to_string()
            .starts_with("friction at A: needs mu_A >= 0.893"));
        p.floor_mu = 0.9;
        let w = goal_screen(&p, FRAC_PI_2, &limits).expect("mu_A = 0.9 holds 90 deg");
        eprintln!(
            "goal 90 deg, mu_A = 0.9: feasible delta {:.3}..{:.3} deg ({} points)",
            w.lowest_rad.to_degrees(),
            w.highest_rad.to_degrees(),
            w.feasible_points
        );
    }

    /// The idealised case of MODEL.md §4-2 (horizontal push allowed, no tool weight) gives
    /// exactly h/(2w) = 0.75.
    #[test]
    fn goal_90_deg_needs_mu_a_0_75_when_idealised() {
        let mut p = ModelParams::p0();
        p.tool_mass_kg = 0.0;
        let limits = KnotLimits {
            kappa_rad: 0.0,
            ..KnotLimits::p0()
        };
        let violations = goal_screen(&p, FRAC_PI_2, &limits).unwrap_err();
        let mu = required_floor_mu(&violations).expect("floor friction named");
        eprintln!("required mu_A at 90 deg (kappa = 0, m_T = 0): {mu:.6}");
        assert!((mu - 0.75).abs() < 1e-9, "mu_A required {mu}");
    }

    #[test]
    fn p0_reference_has_no_violation() {
        let p = ModelParams::p0();
        let limits = KnotLimits::p0();
        for (k, z) in p0_reference().iter().enumerate() {
            let v = knot_violations(&p, z, &limits);
            assert!(v.is_empty(), "knot {k}: {v:?}");
        }
    }

    #[test]
    fn each_condition_is_named() {
        let p = ModelParams::p0();
        let limits = KnotLimits::p0();
        // Hand-made knot breaking everything at once (not an equilibrium; the checker does not care).
        let z = [0.0, 0.2, 0.2, 60.0, -1.0, 3.0, 0.1, 20.0, -20.0];
        let v = knot_violations(&p, &z, &limits);
        let has = |c: Condition| v.iter().any(|x| x.condition == c);
        assert!(has(Condition::FloorContact));
        assert!(has(Condition::FloorFriction));
        assert!(has(Condition::ToolFriction));
        assert!(has(Condition::VertexCone));
        assert!(has(Condition::MinNormalForce));
        assert!(has(Condition::ForceLimit { var: F_AX }));
        assert!(has(Condition::GripperLimit { var: U_X }));
        assert!(has(Condition::GripperLimit { var: U_Y }));
        assert!(has(Condition::ContactAngle));
        assert!(v
            .iter()
            .all(|x| x.severity > 0.0 && !x.to_string().is_empty()));
    }
}
