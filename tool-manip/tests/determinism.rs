//! Same inputs, same bits: a solve does not depend on what ran before it in the process
//! (SCOTCH's ordering is re-seeded before every MUMPS analysis, see the ipopt-sys shim),
//! and a closed-loop trial does not depend on the machine (its compute budget is counted
//! in iterations, not wall time).

use tool_manip::experiments::d2_knock_trial;
use tool_manip::experiments::{run_controller, ControllerKind};
use tool_manip::planner::{plan, PlannerOptions};
use tool_manip::scenario::Scenario;

fn bits(knots: &[[f64; 9]]) -> Vec<u64> {
    knots.iter().flatten().map(|v| v.to_bits()).collect()
}

#[test]
fn a_plan_is_bit_identical_whatever_was_solved_before_it() {
    let s = Scenario::p0();
    let first = plan(&s, &PlannerOptions::default()).unwrap();
    // Other analyses in between advance SCOTCH's generator unless it is re-seeded.
    let mut other = s.clone();
    other.object.mass_kg = 0.25;
    plan(&other, &PlannerOptions::default()).unwrap();
    plan(&other, &PlannerOptions::default()).unwrap();
    let again = plan(&s, &PlannerOptions::default()).unwrap();
    assert_eq!(first.iterations, again.iterations);
    assert_eq!(first.objective.to_bits(), again.objective.to_bits());
    assert!(
        bits(&first.knots) == bits(&again.knots),
        "knots differ in their bits"
    );
}

#[test]
fn a_disturbed_closed_loop_trial_repeats_bit_for_bit() {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let mut c = d2_knock_trial(&s, 3, 40.0, -1.20).unwrap();
    c.duration_s = Some(45.0);
    let run = || run_controller(&s, &p, &c, ControllerKind::Paper).unwrap();
    let (a, b) = (run(), run());
    assert_eq!(a.rows.len(), b.rows.len());
    let solves = a
        .rows
        .iter()
        .filter(|r| r.ctrl_iterations.is_some())
        .count();
    assert!(solves > 50, "{solves} MPC solves");
    for (ra, rb) in a.rows.iter().zip(&b.rows) {
        let key = |r: &tool_manip::simulation::TrialRow| {
            [
                r.theta_o_rad,
                r.theta_s_rad,
                r.theta_g_rad,
                r.theta_o_est_rad,
                r.f_b_normal_n,
            ]
            .map(f64::to_bits)
        };
        assert_eq!(key(ra), key(rb), "t = {} s", ra.t_s);
        assert_eq!(ra.ctrl_iterations, rb.ctrl_iterations, "t = {} s", ra.t_s);
    }
}
