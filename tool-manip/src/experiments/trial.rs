//! One trial with a chosen controller.

use std::ops::RangeInclusive;

use serde::Serialize;

use crate::planner::Plan;
use crate::scenario::Scenario;
use crate::simulation::{
    median_noise_factor, run_trial, tool_angle_std_rad, ClosedLoopController, ClosedLoopOptions,
    OpenLoopController, OracleFeed, TrialConfig, TrialError, TrialResult,
};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum ControllerKind {
    /// The offline plan replayed (the paper's open loop).
    OpenLoop,
    /// The paper's closed loop, unchanged ([`ClosedLoopOptions::paper`]).
    Paper,
    /// This project's closed loop ([`ClosedLoopOptions::recommended`]): the default.
    ClosedLoop,
    /// A diagnostic, not a controller: the closed loop fed the plant's true state, re-planning
    /// on every change ([`OracleFeed::Instant`]): what perfect, instant sensing buys.
    Oracle,
    /// The oracle with the sensors' latency and noise ([`OracleFeed::SensorLimited`]): what a
    /// perfect estimator behind these sensors buys.
    OracleSensed,
}

impl ControllerKind {
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::OpenLoop => "open-loop",
            ControllerKind::Paper => "paper",
            ControllerKind::ClosedLoop => "closed-loop",
            ControllerKind::Oracle => "oracle",
            ControllerKind::OracleSensed => "oracle-sensed",
        }
    }

    /// The closed-loop settings of this kind (`None` for the open loop).
    pub fn closed_loop_options(self) -> Option<ClosedLoopOptions> {
        match self {
            ControllerKind::OpenLoop => None,
            ControllerKind::Paper => Some(ClosedLoopOptions::paper()),
            ControllerKind::ClosedLoop => Some(ClosedLoopOptions::recommended()),
            ControllerKind::Oracle => Some(ClosedLoopOptions {
                oracle: Some(OracleFeed::Instant),
                ..ClosedLoopOptions::recommended()
            }),
            ControllerKind::OracleSensed => Some(ClosedLoopOptions {
                oracle: Some(OracleFeed::SensorLimited),
                ..ClosedLoopOptions::recommended()
            }),
        }
    }
}

/// Runs `plan` for `nominal` in the trial `c` with the controller `kind`.
pub fn run_controller(
    nominal: &Scenario,
    plan: &Plan,
    c: &TrialConfig,
    kind: ControllerKind,
) -> Result<TrialResult, TrialError> {
    match kind.closed_loop_options() {
        None => run_trial(nominal, plan, c, |s, reference, start| {
            Ok(Box::new(OpenLoopController::new(s, reference, start)))
        }),
        Some(options) => run_closed_loop(nominal, plan, c, &options),
    }
}

/// The seeds of `trials` trials from `base_seed` (trial k uses base_seed + k); an error when
/// there are none or they would wrap past u64::MAX (seed 18446744073709551615 + 1 is not 0).
pub fn trial_seeds(base_seed: u64, trials: usize) -> Result<RangeInclusive<u64>, TrialError> {
    let last = (trials as u64)
        .checked_sub(1)
        .and_then(|k| base_seed.checked_add(k));
    last.map(|last| base_seed..=last)
        .ok_or_else(|| TrialError::Invalid {
            what: "seeds",
            reason: format!(
                "{trials} trials from seed {base_seed}: need at least one trial, and the last \
                 seed must not exceed {}",
                u64::MAX
            ),
        })
}

pub use crate::mpc::{CLOSED_LOOP_RATE_HZ, MAX_MPC_HORIZON_KNOTS};

/// The closed loop's options, validated where they are built ([`ClosedLoopOptions::validate`],
/// [`crate::mpc::MpcOptions::validate`]); errors name the field.
pub fn check_closed_loop(options: &ClosedLoopOptions) -> Result<(), TrialError> {
    options.validate().map_err(TrialError::ClosedLoop)
}

/// Runs `plan` in the trial `c` with the closed loop of `options` (the estimator at
/// `options.estimator_period_s`); bad options are an error naming the field.
pub fn run_closed_loop(
    nominal: &Scenario,
    plan: &Plan,
    c: &TrialConfig,
    options: &ClosedLoopOptions,
) -> Result<TrialResult, TrialError> {
    check_closed_loop(options)?;
    let mut c = c.clone();
    c.estimator_period_s = options.estimator_period_s;
    c.oracle_truth_delay_s = options
        .oracle
        .map(|feed| feed.truth_delay_s(&c.tactile, &c.tactile_faults));
    c.estimator.estimate_contact_offset = options.contact_offset;
    c.tactile_window_s = options.estimator_tactile_window_s;
    if c.tactile_window_s > 0.0 {
        c.estimator.tool_angle_std_rad =
            tool_angle_std_rad(&c.encoder, &c.tactile, c.tactile_window_s);
        // The θ_S step test keeps its false-alarm rate: the same number of σ of a median.
        c.estimator.theta_s_event_rad *= median_noise_factor(&c.tactile, c.tactile_window_s);
    }
    let plant = c.plant.clone();
    run_trial(nominal, plan, &c, |s, reference, start| {
        ClosedLoopController::with_options(s, reference, start, options.clone())
            .map(|ctl| {
                Box::new(ctl.with_robot(&plant, s)) as Box<dyn crate::simulation::Controller>
            })
            .map_err(TrialError::ClosedLoop)
    })
}
