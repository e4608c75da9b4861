//! Disturbance 2 on the object (Table II's d2obj cells): each push is the smallest, in
//! 0.05 N steps, whose nominal open-loop run fails (the rule that sizes the tool knock), and
//! at 150 s it changes the contact state irreversibly (the grasp slips by more than 2°).

use tool_manip::experiments::{object_push_spec, D2_OBJECT_PUSH_N};
use tool_manip::planner::{plan, PlannerOptions};
use tool_manip::scenario::Scenario;
use tool_manip::simulation::{parse_disturbance, run_open_loop, TrialConfig, TrialResult};

fn open_loop(time_s: f64, force_n: f64) -> TrialResult {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let mut c = TrialConfig::new(&s);
    c.disturbances = vec![parse_disturbance(&object_push_spec(time_s, force_n), &s).unwrap()];
    run_open_loop(&s, &p, &c).unwrap()
}

fn max_slip_deg(r: &TrialResult) -> f64 {
    r.rows
        .iter()
        .map(|row| row.theta_s_rad.abs())
        .fold(0.0, f64::max)
        .to_degrees()
}

#[test]
fn object_pushes_are_the_smallest_that_fail_the_open_loop() {
    for (t, f) in D2_OBJECT_PUSH_N {
        let fatal = open_loop(t, f);
        assert!(!fatal.summary.success, "{t} s, {f} N: {:?}", fatal.summary);
        let below = open_loop(t, f - 0.05);
        assert!(
            below.summary.success,
            "{t} s, {} N: {:?}",
            f - 0.05,
            below.summary
        );
    }
    let (t, f) = D2_OBJECT_PUSH_N[1];
    assert!(
        max_slip_deg(&open_loop(t, f)) > 2.0,
        "the 150 s push slips the grasp"
    );
}
