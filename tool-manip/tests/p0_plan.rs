//! P0 reproduces the reference optimum of MODEL.md §2.8.

use tool_manip::planner::{plan, PlannerOptions};
use tool_manip::scenario::Scenario;

const J_STAR: f64 = 5050.518902099212;
const TRACKING_STAR: f64 = 5049.207567882138;
const FORCE_STAR: f64 = 1.3113342170661537;

#[test]
fn p0_reaches_reference_objective() {
    let p = plan(&Scenario::p0(), &PlannerOptions::default()).unwrap();
    println!(
        "J = {:.12} iterations {} time {:.3}s",
        p.objective, p.iterations, p.solve_time_s
    );
    assert!(
        (p.objective - J_STAR).abs() / J_STAR < 1e-6,
        "{}",
        p.objective
    );
    assert!((p.tracking_cost - TRACKING_STAR).abs() / TRACKING_STAR < 1e-6);
    assert!(
        (p.force_cost - FORCE_STAR).abs() / FORCE_STAR < 1e-5,
        "{}",
        p.force_cost
    );
    assert!(
        p.max_equality_residual < 1e-8,
        "{}",
        p.max_equality_residual
    );
}
