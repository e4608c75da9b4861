//! Simulated trials: the offline plan replayed open loop (and, later, the
//! closed loop) in the quasi-static plant with sensors and the estimator.

mod closed_loop;
mod controller;
mod disturbance;
mod geometry_trust;
mod open_loop;
mod runner;
mod slip_trigger;
mod weight_estimate;

pub use crate::planner::Reference;
pub use closed_loop::{
    ClosedLoopController, ClosedLoopError, ClosedLoopOptions, OracleFeed, TransientGate,
    MAX_COMMAND_DELAY_STEPS, MAX_TACTILE_WINDOW_S, RECOMMENDED_TACTILE_WINDOW_S,
};
pub use controller::{Controller, Sensed, SolveRecord, Truth};
pub use disturbance::{
    parse as parse_disturbance, Disturbance, DisturbanceError, ForcePulse, MAX_PULSE_N,
    MAX_SLIP_DEG, PULSE_DURATION_S,
};
pub use geometry_trust::GeometryTrust;
pub use open_loop::{knot_gripper_pose, OpenLoopController};
pub use runner::{
    median_noise_factor, run_open_loop, run_trial, tool_angle_std_rad, TrialConfig, TrialError,
    TrialResult, TrialRow, TrialSummary, ESTIMATOR_PERIOD_S, MAX_ORACLE_TRUTH_DELAY_S, MAX_TRIAL_S,
    SUCCESS_TOLERANCE_RAD,
};
pub use slip_trigger::SlipTrigger;
pub use weight_estimate::{WeightEstimator, WeightSample};
