//! The paper's closed loop (MODEL.md §2.12): every MPC period the tactile
//! estimate, the encoders and the GelSlim reading form the measured state,
//! the MPC re-plans from it, and its first knot is commanded until the next
//! period. Before the first estimate exists the plan's own command is used.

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
    /// The last finite GelSlim reading: a missing sample keeps the previous one.
    theta_s_rad: f64,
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
            theta_s_rad: 0.0,
            held: None,
            last: None,
        })
    }

    fn measurement(&mut self, sensed: &Sensed<'_>) -> Option<MpcMeasurement> {
        let estimate = sensed.estimate?;
        let encoder = sensed.encoder?;
        if let Some(t) = sensed.tactile.filter(|t| t.theta_s_rad.is_finite()) {
            self.theta_s_rad = t.theta_s_rad;
        }
        Some(MpcMeasurement::from_sensors(
            estimate.theta_o_rad,
            encoder.pose[2],
            self.theta_s_rad,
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
