//! P0 reproduces the reference optimum of MODEL.md §2.8, and the solution is
//! checked independently of the solver's own rows.

use std::sync::OnceLock;

use tool_manip::mechanics::{balance_residuals, knot_violations, F_N, F_T, NV, TH_O, TH_T};
use tool_manip::planner::{knot_limits, plan, Plan, PlannerOptions};
use tool_manip::scenario::Scenario;

const J_STAR: f64 = 5050.518902099212;
const TRACKING_STAR: f64 = 5049.207567882138;
const FORCE_STAR: f64 = 1.3113342170661537;

fn p0_plan() -> &'static Plan {
    static PLAN: OnceLock<Plan> = OnceLock::new();
    PLAN.get_or_init(|| plan(&Scenario::p0(), &PlannerOptions::default()).unwrap())
}

fn reference() -> Vec<[f64; NV]> {
    let text = include_str!("data/p0_solution.csv");
    text.lines()
        .skip(1)
        .map(|line| {
            let v: Vec<f64> = line
                .split(',')
                .skip(1)
                .map(|x| x.parse().unwrap())
                .collect();
            v.try_into().unwrap()
        })
        .collect()
}

#[test]
fn objective_matches_reference_to_1e6() {
    let p = p0_plan();
    assert!(
        (p.objective - J_STAR).abs() / J_STAR < 1e-6,
        "{}",
        p.objective
    );
    assert!((p.tracking_cost - TRACKING_STAR).abs() / TRACKING_STAR < 1e-6);
    assert!(
        (p.force_cost - FORCE_STAR).abs() / FORCE_STAR < 1e-6,
        "{}",
        p.force_cost
    );
    assert!(
        p.max_equality_residual < 1e-8,
        "{}",
        p.max_equality_residual
    );
    // Ipopt relaxes bounds by 1e-8 relative; nothing beyond that.
    assert!(
        p.max_inequality_violation < 1e-7,
        "{}",
        p.max_inequality_violation
    );
    assert_eq!(p.knots.len(), 161);
}

#[test]
fn knots_match_reference_solution() {
    let p = p0_plan();
    let mut worst = 0.0f64;
    for (z, r) in p.knots.iter().zip(reference()) {
        for i in 0..NV {
            worst = worst.max((z[i] - r[i]).abs());
        }
    }
    assert!(worst < 1e-4, "max |z - z_ref| = {worst}");
}

#[test]
fn every_knot_balances_forces_and_moments_from_geometry() {
    let p = p0_plan();
    let params = Scenario::p0().model_params();
    let limits = knot_limits(&Scenario::p0());
    for (k, z) in p.knots.iter().enumerate() {
        let r = balance_residuals(&params, z);
        assert!(r.max_abs() < 1e-8, "knot {k}: {r:?}");
        let v = knot_violations(&params, z, &limits);
        assert!(v.is_empty(), "knot {k}: {v:?}");
    }
}

#[test]
fn solution_has_the_documented_structure() {
    let p = p0_plan();
    let kappa = 10f64.to_radians();
    let delta = |k: usize| p.knots[k][TH_T] - p.knots[k][TH_O];
    // θ_O ramps at the rate bound and is within 1e-3 of the goal by k = 140.
    assert!((p.knots[40][TH_O] - 0.3).abs() < 1e-6);
    assert!((p.knots[140][TH_O] - 1.04661).abs() < 1e-4);
    // δ on the lower G1 bound early, on the upper one late.
    for k in [0, 20, 42] {
        assert!(
            (delta(k) - (std::f64::consts::FRAC_PI_2 + kappa)).abs() < 1e-6,
            "k {k}"
        );
    }
    for k in [97, 130, 160] {
        assert!(
            (delta(k) - (std::f64::consts::PI - kappa)).abs() < 1e-6,
            "k {k}"
        );
    }
    // Friction at B never close to active; f_n stays above f_n,min.
    let max_ratio = p
        .knots
        .iter()
        .map(|z| z[F_T].abs() / z[F_N])
        .fold(0.0, f64::max);
    assert!(max_ratio < 0.2, "{max_ratio}");
}

#[test]
fn in_grasp_rotation_only_shifts_the_gripper() {
    let mut s = Scenario::p0();
    s.apply_override("grasp.theta_s_rad=0.17453292519943295")
        .unwrap();
    let shifted = plan(&s, &PlannerOptions::default()).unwrap();
    assert!((shifted.objective - J_STAR).abs() / J_STAR < 1e-6);
}

#[test]
fn resolve_of_same_structure_reuses_mumps_analysis_and_matches() {
    use tool_manip::planner::{solve, TrajectoryNlp};
    let s = Scenario::p0();
    let mut solver = ipopt::Solver::new().unwrap();
    PlannerOptions::default().apply(&mut solver).unwrap();
    solver.set_option("kkt_solver", "mumps").unwrap();
    let mut nlp = TrajectoryNlp::new(&s).expect("valid scenario");
    let cold = solve(&mut solver, &mut nlp, s.task.knot_period_s).unwrap();
    let again = solve(&mut solver, &mut nlp, s.task.knot_period_s).unwrap();
    assert!(again.stats.reoptimized);
    assert_eq!(again.stats.mumps_analyses, 0);
    assert!(again.stats.mumps_analyses_reused >= 1);
    assert_eq!(again.objective, cold.objective);
    assert_eq!(again.knots, cold.knots);
}
