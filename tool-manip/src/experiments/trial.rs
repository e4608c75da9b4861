//! One trial with a chosen controller.

use serde::Serialize;

use crate::mpc::MpcOptions;
use crate::planner::Plan;
use crate::scenario::Scenario;
use crate::simulation::{
    run_trial, ClosedLoopController, OpenLoopController, TrialConfig, TrialError, TrialResult,
};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum ControllerKind {
    OpenLoop,
    ClosedLoop,
}

impl ControllerKind {
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::OpenLoop => "open-loop",
            ControllerKind::ClosedLoop => "closed-loop",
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
    run_trial(nominal, plan, c, |s, reference, start| match kind {
        ControllerKind::OpenLoop => Ok(Box::new(OpenLoopController::new(s, reference, start))),
        ControllerKind::ClosedLoop => {
            ClosedLoopController::new(s, reference, start, MpcOptions::default())
                .map(|c| Box::new(c) as Box<dyn crate::simulation::Controller>)
                .map_err(TrialError::Setup)
        }
    })
}
