//! The open-loop P0 run in the plant: no disturbance succeeds, a 10°
//! initial in-grasp rotation breaks the contact (the paper's Table II).

use tool_manip::planner::{plan, PlannerOptions};
use tool_manip::scenario::Scenario;
use tool_manip::simulation::{parse_disturbance, run_open_loop, TrialConfig};

fn run(disturbances: &[&str]) -> tool_manip::simulation::TrialResult {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let mut c = TrialConfig::new(&s);
    c.disturbances = disturbances
        .iter()
        .map(|d| parse_disturbance(d, &s).unwrap())
        .collect();
    let t0 = std::time::Instant::now();
    let r = run_open_loop(&s, &p, &c).unwrap();
    println!(
        "{disturbances:?}: {:?} in {:.1} s wall, {} steps",
        r.summary,
        t0.elapsed().as_secs_f64(),
        r.rows.len()
    );
    r
}

#[test]
fn p0_open_loop_without_disturbance_succeeds() {
    let r = run(&[]);
    assert!(r.summary.success, "{:?}", r.summary);
    assert!((r.summary.final_theta_o_rad - r.summary.goal_theta_o_rad).abs() < 5f64.to_radians());
    assert!(
        r.summary.estimator_rms_error_rad < 1f64.to_radians(),
        "{:?}",
        r.summary
    );
    assert!(r
        .rows
        .iter()
        .all(|row| row.theta_o_est_rad.is_finite() || row.t_s < 0.6));
}

#[test]
fn p0_open_loop_with_10_degree_initial_slip_loses_contact() {
    let r = run(&["slip:10deg"]);
    assert!(!r.summary.success, "{:?}", r.summary);
    // B slides along the tip face until the contact breaks; the box then falls
    // back within one step, so the first flag raised is "object fallen" (the
    // contact-lost flag needs 0.5 s). Either way the contact is gone.
    let last = r.rows.last().unwrap();
    assert!(last.f_b_normal_n < 0.02, "{last:?}");
    assert!(
        r.rows.iter().any(|row| row.mode_b == "slip"),
        "B slid before the loss"
    );
    let failure = r.summary.failure.as_deref();
    assert!(
        matches!(failure, Some("contact lost") | Some("object fallen")),
        "{:?}",
        r.summary
    );
}
