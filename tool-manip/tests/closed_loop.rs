//! The closed loop (estimator + MPC) on P0: no disturbance and a 10° initial
//! in-grasp rotation both succeed (the paper's Table II, closed loop), also
//! with faulty tactile samples, and every command is finite and in limits.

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
    let r = run_controller(&s, &p, &c, ControllerKind::Paper).unwrap();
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

/// Delegates to the closed loop and checks every command it sends.
struct Checked {
    inner: tool_manip::simulation::ClosedLoopController,
    u_max_n: f64,
    commands: std::rc::Rc<std::cell::Cell<usize>>,
}

impl tool_manip::simulation::Controller for Checked {
    fn command(
        &mut self,
        t: f64,
        sensed: &tool_manip::simulation::Sensed<'_>,
    ) -> tool_manip::plant::GripperCommand {
        let c = self.inner.command(t, sensed);
        assert!(
            c.pose.iter().chain(&c.wrench).all(|v| v.is_finite()),
            "t = {t}: {c:?}"
        );
        // F_ff = R(θ_G) u with |u_x|, |u_y| ≤ u_max, so |F_ff| ≤ √2 u_max.
        let f = c.wrench[0].hypot(c.wrench[1]);
        assert!(
            f <= std::f64::consts::SQRT_2 * self.u_max_n + 1e-9,
            "t = {t}: |F_ff| = {f}"
        );
        self.commands.set(self.commands.get() + 1);
        c
    }
    fn last_solve(&mut self) -> Option<tool_manip::simulation::SolveRecord> {
        self.inner.last_solve()
    }
}

#[test]
fn commands_stay_finite_and_in_limits_under_sensor_faults() {
    use tool_manip::sensors::FaultConfig;
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let mut c = TrialConfig::new(&s);
    c.disturbances = vec![parse_disturbance("slip:10deg", &s).unwrap()];
    c.tactile_faults = FaultConfig {
        dropout_probability: 0.2,
        burst_probability: 0.01,
        burst_duration_s: 1.0,
        spike_probability: 0.02,
        spike_magnitude: 5f64.to_radians(),
        nan_probability: 0.05,
        ..FaultConfig::default()
    };
    let commands = std::rc::Rc::new(std::cell::Cell::new(0));
    let counter = commands.clone();
    let u_max_n = s.grasp.u_max_n;
    let r = tool_manip::simulation::run_trial(&s, &p, &c, move |sc, reference, start| {
        let inner = tool_manip::simulation::ClosedLoopController::new(
            sc,
            reference,
            start,
            Default::default(),
        )
        .map_err(tool_manip::simulation::TrialError::ClosedLoop)?;
        Ok(Box::new(Checked {
            inner,
            u_max_n,
            commands: counter,
        }))
    })
    .unwrap();
    assert_eq!(
        commands.get(),
        r.rows.len(),
        "every step's command was checked"
    );
    println!("faults: {:?}", r.summary);
    assert!(r.rows.iter().any(|row| row.ctrl_iterations.is_some()));
    // The MPC gets the median θ_S of the last period, so spikes and NaNs do
    // not steer it: the 10° slip is still recovered.
    assert!(r.summary.success, "{:?}", r.summary);
}
