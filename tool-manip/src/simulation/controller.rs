//! What drives the gripper in a trial: the open loop replays the plan, a
//! closed loop re-plans from what the robot senses.

use crate::estimator::Estimate;
use crate::plant::GripperCommand;
use crate::sensors::{EncoderSample, TactileSample};

/// What the robot knows at a control instant: the newest estimate and the
/// newest raw readings (never the plant's true state).
#[derive(Clone, Copy, Debug, Default)]
pub struct Sensed<'a> {
    pub estimate: Option<&'a Estimate>,
    pub encoder: Option<EncoderSample>,
    pub tactile: Option<TactileSample>,
}

/// One controller solve, for the trial's rows.
#[derive(Clone, Debug, PartialEq)]
pub struct SolveRecord {
    pub iterations: usize,
    pub solve_time_s: f64,
    pub status: String,
    /// The controller fell back (failed or late solve).
    pub fallback: bool,
}

pub trait Controller {
    /// The command for the plant step that starts at `time_s`.
    fn command(&mut self, time_s: f64, sensed: &Sensed<'_>) -> GripperCommand;
    /// The solve made by the last `command` call, if it made one.
    fn last_solve(&mut self) -> Option<SolveRecord> {
        None
    }
}

impl Controller for super::OpenLoopController {
    fn command(&mut self, time_s: f64, _sensed: &Sensed<'_>) -> GripperCommand {
        super::OpenLoopController::command(self, time_s)
    }
}
