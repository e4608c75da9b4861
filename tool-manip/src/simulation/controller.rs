//! What drives the gripper in a trial: the open loop replays the plan, a
//! closed loop re-plans from what the robot senses.

use crate::estimator::Estimate;
use crate::plant::GripperCommand;
use crate::sensors::{EncoderSample, TactileSample};

/// What the robot knows at a control instant: the newest estimate and the
/// newest raw readings; the plant's true state only in an oracle trial.
#[derive(Clone, Copy, Debug, Default)]
pub struct Sensed<'a> {
    pub estimate: Option<&'a Estimate>,
    pub encoder: Option<EncoderSample>,
    pub tactile: Option<TactileSample>,
    /// The plant's true state, given only when
    /// [`crate::simulation::TrialConfig::oracle_truth_delay_s`] is set (a diagnostic: what a
    /// controller could do with perfect sensing, instant or late).
    pub truth: Option<Truth>,
}

/// The plant's true state at a control instant (for the oracle).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Truth {
    pub theta_o_rad: f64,
    pub pivot_m: [f64; 2],
    /// The object's true size (w, h).
    pub size_m: [f64; 2],
    pub theta_g_rad: f64,
    pub theta_s_rad: f64,
    /// Where B touches the tip face, along x_T from the tip centre c (m).
    pub contact_offset_m: f64,
    /// The plant's object mass (kg).
    pub object_mass_kg: f64,
}

/// One controller solve, for the trial's rows.
#[derive(Clone, Debug, PartialEq)]
pub struct SolveRecord {
    pub iterations: usize,
    pub solve_time_s: f64,
    pub status: String,
    /// The controller fell back (failed or late solve).
    pub fallback: bool,
    /// KKT factorisations the native solver handed to MUMPS in the solve
    /// (`ipopt::KktStats::fallbacks`).
    pub kkt_fallbacks: usize,
}

pub trait Controller {
    /// The command for the plant step that starts at `time_s`.
    fn command(&mut self, time_s: f64, sensed: &Sensed<'_>) -> GripperCommand;
    /// Asked before `command` at `time_s` with the newest raw readings (no estimate yet):
    /// true if the controller wants the estimator run now (a slip-triggered re-plan), not
    /// only at its period.
    fn wants_estimate(&mut self, _time_s: f64, _sensed: &Sensed<'_>) -> bool {
        false
    }
    /// The solve made by the last `command` call, if it made one.
    fn last_solve(&mut self) -> Option<SolveRecord> {
        None
    }
    /// The object's mass relative to the model's that the controller plans with, if it
    /// estimates it (offset-free action).
    fn object_mass_ratio(&self) -> Option<f64> {
        None
    }
}

impl Controller for super::OpenLoopController {
    fn command(&mut self, time_s: f64, _sensed: &Sensed<'_>) -> GripperCommand {
        super::OpenLoopController::command(self, time_s)
    }
}
