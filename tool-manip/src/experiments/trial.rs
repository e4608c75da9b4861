//! One trial with a chosen controller.

use std::ops::RangeInclusive;

use serde::Serialize;

use crate::planner::Plan;
use crate::scenario::Scenario;
use crate::simulation::{
    run_trial, ClosedLoopController, ClosedLoopOptions, OpenLoopController, TrialConfig,
    TrialError, TrialResult,
};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum ControllerKind {
    OpenLoop,
    ClosedLoop,
    /// The closed loop with the robustifications of [`ClosedLoopOptions::robust`].
    RobustClosedLoop,
}

impl ControllerKind {
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::OpenLoop => "open-loop",
            ControllerKind::ClosedLoop => "closed-loop",
            ControllerKind::RobustClosedLoop => "robust-closed-loop",
        }
    }

    /// The closed-loop settings of this kind (`None` for the open loop).
    pub fn closed_loop_options(self) -> Option<ClosedLoopOptions> {
        match self {
            ControllerKind::OpenLoop => None,
            ControllerKind::ClosedLoop => Some(ClosedLoopOptions::default()),
            ControllerKind::RobustClosedLoop => Some(ClosedLoopOptions::robust()),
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

/// Re-planning and estimator rates of a closed loop (Hz): at most the plant's 20 Hz; at least
/// one update every 20 s (a tenth of P0's plan).
pub const CLOSED_LOOP_RATE_HZ: RangeInclusive<f64> = 0.05..=20.0;
/// Longest MPC horizon (knots): P0's is 160; beyond this a solve cannot keep up with any rate.
pub const MAX_MPC_HORIZON_KNOTS: usize = 1000;

/// The limits of [`CLOSED_LOOP_RATE_HZ`] and [`MAX_MPC_HORIZON_KNOTS`], then the options' own
/// validation; errors name the field.
pub fn check_closed_loop(options: &ClosedLoopOptions) -> Result<(), TrialError> {
    let rates = [
        ("mpc.period_s", options.mpc.period_s),
        ("estimator_period_s", options.estimator_period_s),
    ];
    for (what, period_s) in rates {
        if !CLOSED_LOOP_RATE_HZ.contains(&(1.0 / period_s)) {
            return Err(TrialError::Invalid {
                what,
                reason: format!(
                    "{period_s} s: the rate must be in [{}, {}] Hz",
                    CLOSED_LOOP_RATE_HZ.start(),
                    CLOSED_LOOP_RATE_HZ.end()
                ),
            });
        }
    }
    let n = options.mpc.horizon_knots;
    if !(2..=MAX_MPC_HORIZON_KNOTS).contains(&n) {
        return Err(TrialError::Invalid {
            what: "mpc.horizon_knots",
            reason: format!("{n}: must be in [2, {MAX_MPC_HORIZON_KNOTS}]"),
        });
    }
    options.validate().map_err(TrialError::Setup)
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
    run_trial(nominal, plan, &c, |s, reference, start| {
        ClosedLoopController::with_options(s, reference, start, options.clone())
            .map(|c| Box::new(c) as Box<dyn crate::simulation::Controller>)
            .map_err(TrialError::Setup)
    })
}
