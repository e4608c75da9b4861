//! The paper's closed loop (MODEL.md §2.12): every MPC period the tactile
//! estimate, the encoders and the GelSlim reading form the measured state,
//! the MPC re-plans from it, and its first knot is commanded until the next
//! period. Before the first estimate exists the plan's own command is used.

use std::collections::VecDeque;

use crate::mpc::{MpcController, MpcMeasurement, MpcOptions, MpcStatus};
use crate::plant::GripperCommand;
use crate::scenario::Scenario;

use super::controller::{Controller, Sensed, SolveRecord};
use super::open_loop::OpenLoopController;
use super::reference::Reference;

pub struct ClosedLoopController {
    mpc: MpcController,
    start: OpenLoopController,
    period_s: f64,
    next_solve_s: f64,
    tool_gamma_rad: f64,
    /// Recent finite GelSlim readings (capture times and values): the MPC gets
    /// their median, so a spike or a NaN sample never reaches it.
    tactile: VecDeque<(f64, f64)>,
    held: Option<GripperCommand>,
    last: Option<SolveRecord>,
}

impl ClosedLoopController {
    pub fn new(
        scenario: &Scenario,
        reference: Reference,
        start_gripper_pose: [f64; 3],
        options: MpcOptions,
    ) -> Result<Self, String> {
        let period_s = options.period_s;
        let mpc =
            MpcController::new(scenario, reference.clone(), options).map_err(|e| e.to_string())?;
        Ok(Self {
            mpc,
            start: OpenLoopController::new(scenario, reference, start_gripper_pose),
            period_s,
            next_solve_s: period_s,
            tool_gamma_rad: scenario.tool.gamma_rad,
            tactile: VecDeque::new(),
            held: None,
            last: None,
        })
    }

    /// Keeps the finite tactile readings of the last MPC period.
    fn record_tactile(&mut self, sensed: &Sensed<'_>) {
        let Some(t) = sensed.tactile.filter(|t| t.theta_s_rad.is_finite()) else {
            return;
        };
        if self
            .tactile
            .back()
            .is_some_and(|&(time, _)| time == t.time_s)
        {
            return;
        }
        self.tactile.push_back((t.time_s, t.theta_s_rad));
        while self
            .tactile
            .front()
            .is_some_and(|&(time, _)| time < t.time_s - self.period_s)
        {
            self.tactile.pop_front();
        }
    }

    fn theta_s_median_rad(&self) -> f64 {
        let mut v: Vec<f64> = self.tactile.iter().map(|&(_, x)| x).collect();
        if v.is_empty() {
            return 0.0;
        }
        v.sort_by(f64::total_cmp);
        let mid = v.len() / 2;
        if v.len() % 2 == 1 {
            v[mid]
        } else {
            0.5 * (v[mid - 1] + v[mid])
        }
    }

    fn measurement(&mut self, sensed: &Sensed<'_>) -> Option<MpcMeasurement> {
        let estimate = sensed.estimate?;
        let encoder = sensed.encoder?;
        Some(MpcMeasurement::from_sensors(
            estimate.theta_o_rad,
            encoder.pose[2],
            self.theta_s_median_rad(),
            self.tool_gamma_rad,
            estimate.size_m,
            estimate.pivot_m,
        ))
    }
}

fn status_text(status: &MpcStatus) -> String {
    match status {
        MpcStatus::Solved(s) => s.to_string(),
        MpcStatus::SolverFailed(s) => format!("failed: {s}"),
        MpcStatus::DeadlineExceeded => "deadline".to_owned(),
        MpcStatus::InvalidMeasurement(field) => format!("invalid measurement: {field}"),
        MpcStatus::InvalidProblem(e) => format!("invalid problem: {e}"),
    }
}

impl Controller for ClosedLoopController {
    fn command(&mut self, time_s: f64, sensed: &Sensed<'_>) -> GripperCommand {
        self.record_tactile(sensed);
        if time_s + 1e-9 >= self.next_solve_s {
            self.next_solve_s += self.period_s;
            if let Some(m) = self.measurement(sensed) {
                let step = self.mpc.step(time_s, m);
                self.last = Some(SolveRecord {
                    iterations: step.iterations,
                    solve_time_s: step.solve_time_s,
                    status: status_text(&step.status),
                    fallback: step.fallback,
                });
                self.held = Some(step.command);
            }
        }
        self.held.unwrap_or_else(|| self.start.command(time_s))
    }

    fn last_solve(&mut self) -> Option<SolveRecord> {
        self.last.take()
    }
}
