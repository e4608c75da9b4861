//! One trial with a chosen controller.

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

/// Runs `plan` in the trial `c` with the closed loop of `options` (the estimator at
/// `options.estimator_period_s`); bad options are a [`TrialError::Setup`] naming the field.
pub fn run_closed_loop(
    nominal: &Scenario,
    plan: &Plan,
    c: &TrialConfig,
    options: &ClosedLoopOptions,
) -> Result<TrialResult, TrialError> {
    options.validate().map_err(TrialError::ClosedLoop)?;
    let mut c = c.clone();
    c.estimator_period_s = options.estimator_period_s;
    run_trial(nominal, plan, &c, |s, reference, start| {
        ClosedLoopController::with_options(s, reference, start, options.clone())
            .map(|c| Box::new(c) as Box<dyn crate::simulation::Controller>)
            .map_err(TrialError::ClosedLoop)
    })
}
