//! The oracle diagnostics' truth: the instant oracle sees the plant's state of the step it
//! acts in, the sensor-limited one that of the newest step at least a GelSlim latency old.
//! Bad delays are refused with the field named. (What each feeds the MPC: the unit tests of
//! `simulation::closed_loop`.)

use std::cell::RefCell;
use std::rc::Rc;

use tool_manip::experiments::{d2_knock_trial, run_controller, ControllerKind};
use tool_manip::planner::{plan, Plan, PlannerOptions};
use tool_manip::plant::GripperCommand;
use tool_manip::scenario::Scenario;
use tool_manip::simulation::{
    run_trial, Controller, OpenLoopController, Sensed, TrialConfig, TrialError, TrialResult,
    MAX_ORACLE_TRUTH_DELAY_S,
};

/// The open loop, recording the true θ_O it is handed at each step.
struct Recorder {
    inner: OpenLoopController,
    seen: Rc<RefCell<Vec<f64>>>,
}

impl Controller for Recorder {
    fn command(&mut self, time_s: f64, sensed: &Sensed<'_>) -> GripperCommand {
        let truth = sensed.truth.expect("an oracle trial hands the truth over");
        self.seen.borrow_mut().push(truth.theta_o_rad);
        self.inner.command(time_s)
    }
}

/// θ_O handed to the controller at each step, and the plant's θ_O at the start of each step.
fn truths_seen(s: &Scenario, p: &Plan, delay_s: f64) -> Result<(Vec<f64>, Vec<f64>), TrialError> {
    let mut c = TrialConfig::new(s);
    c.oracle_truth_delay_s = Some(delay_s);
    c.duration_s = Some(30.0);
    let seen = Rc::new(RefCell::new(Vec::new()));
    let record = Rc::clone(&seen);
    let result = run_trial(s, p, &c, move |s, reference, start| {
        Ok(Box::new(Recorder {
            inner: OpenLoopController::new(s, reference, start),
            seen: record,
        }))
    })?;
    // Row k holds the state at the end of step k, the start of step k + 1; the box starts
    // flat.
    let starts = std::iter::once(0.0)
        .chain(result.rows.iter().map(|r| r.theta_o_rad))
        .take(result.rows.len())
        .collect();
    let seen = seen.borrow().clone();
    Ok((seen, starts))
}

#[test]
fn the_sensor_limited_truth_is_one_plant_step_late_at_the_gelslim_latency() {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let (instant, starts) = truths_seen(&s, &p, 0.0).unwrap();
    assert_eq!(
        instant, starts,
        "the instant oracle sees the step it acts in"
    );
    // 33 ms is less than one 50 ms plant step: the newest step that old is the previous one.
    let (late, _) = truths_seen(&s, &p, 0.033).unwrap();
    assert_eq!(late.len(), instant.len());
    assert_eq!(
        late[0], instant[0],
        "before any step is that old, the first"
    );
    assert_eq!(late[1..], instant[..instant.len() - 1]);
    assert!(
        instant.windows(2).filter(|w| w[0] != w[1]).count() > 100,
        "θ_O moves, so a lag would show"
    );
    let (two_steps, _) = truths_seen(&s, &p, 0.1).unwrap();
    assert_eq!(two_steps[..2], [instant[0]; 2]);
    assert_eq!(two_steps[2..], instant[..instant.len() - 2]);
    assert!(truths_seen(&s, &p, MAX_ORACLE_TRUTH_DELAY_S).is_ok());
}

#[test]
fn a_bad_oracle_delay_is_refused_naming_the_field() {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    for delay in [-0.01, f64::NAN, MAX_ORACLE_TRUTH_DELAY_S + 0.5] {
        let e = truths_seen(&s, &p, delay).unwrap_err().to_string();
        assert!(e.contains("oracle_truth_delay_s"), "{delay}: {e}");
    }
}

/// Table II's D2 knock at 40 s, seed 3 (the grasp slips about 6°, which the paper's loop
/// loses): the oracle fed the sensors' readings and a late truth recovers it, re-planning on
/// its delayed θ_O during the knock more often than `closed-loop`'s period and slip trigger.
#[test]
fn the_sensor_limited_oracle_recovers_a_d2_knock_and_replans_during_it() {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let c = d2_knock_trial(&s, 3, 40.0, -1.20).unwrap();
    let sensed = run_controller(&s, &p, &c, ControllerKind::OracleSensed).unwrap();
    assert!(sensed.summary.success, "{:?}", sensed.summary);
    let closed = run_controller(&s, &p, &c, ControllerKind::ClosedLoop).unwrap();
    let solves = |r: &TrialResult| {
        r.rows
            .iter()
            .filter(|r| r.t_s > 40.0 && r.t_s <= 41.0 && r.ctrl_iterations.is_some())
            .count()
    };
    assert!(
        solves(&sensed) > solves(&closed),
        "{} vs {} re-plans during the knock",
        solves(&sensed),
        solves(&closed)
    );
}
