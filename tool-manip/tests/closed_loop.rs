//! The closed loop (estimator + MPC) on P0: no disturbance and a 10° initial
//! in-grasp rotation both succeed (the paper's Table II, closed loop).

use tool_manip::experiments::{run_controller, ControllerKind};
use tool_manip::planner::{plan, PlannerOptions};
use tool_manip::scenario::Scenario;
use tool_manip::simulation::{parse_disturbance, TrialConfig, TrialResult};

fn run(disturbances: &[&str], faults: Option<tool_manip::sensors::FaultConfig>) -> TrialResult {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let mut c = TrialConfig::new(&s);
    c.disturbances = disturbances
        .iter()
        .map(|d| parse_disturbance(d, &s).unwrap())
        .collect();
    if let Some(f) = faults {
        c.tactile_faults = f;
    }
    let t0 = std::time::Instant::now();
    let r = run_controller(&s, &p, &c, ControllerKind::ClosedLoop).unwrap();
    let solves: Vec<f64> = r
        .rows
        .iter()
        .filter_map(|row| row.ctrl_solve_time_s)
        .collect();
    let mut sorted = solves.clone();
    sorted.sort_by(f64::total_cmp);
    println!(
        "{disturbances:?}: {:?}\n  {:.1} s wall, {} MPC solves, median {:.1} ms, max {:.1} ms, fallbacks {}",
        r.summary,
        t0.elapsed().as_secs_f64(),
        solves.len(),
        sorted.get(sorted.len() / 2).copied().unwrap_or(f64::NAN) * 1e3,
        sorted.last().copied().unwrap_or(f64::NAN) * 1e3,
        r.rows.iter().filter(|row| row.ctrl_fallback).count()
    );
    r
}

fn assert_commands_sane(r: &TrialResult) {
    assert!(r.rows.iter().all(|row| row.theta_g_rad.is_finite()));
}

#[test]
fn closed_loop_p0_without_disturbance_succeeds() {
    let r = run(&[], None);
    assert!(r.summary.success, "{:?}", r.summary);
    assert!(
        r.rows.iter().any(|row| row.ctrl_iterations.is_some()),
        "the MPC ran"
    );
    assert_commands_sane(&r);
}

#[test]
fn closed_loop_recovers_from_10_degree_initial_slip() {
    let r = run(&["slip:10deg"], None);
    assert!(r.summary.success, "{:?}", r.summary);
}
