//! The one error type of the commands, with the exit status it maps to.

use std::fmt;
use std::process::ExitCode;

use tool_manip::planner::PlanError;
use tool_manip::report::animation::AnimationError;
use tool_manip::report::OutputError;
use tool_manip::scenario::ScenarioError;
use tool_manip::simulation::TrialError;

/// Why a command failed; the variant decides the exit status (documented in `--help`).
#[derive(Debug)]
pub enum CliError {
    /// An output file could not be written, or a check could not run: exit 1.
    Other(String),
    /// Bad scenario file, `--set`, catalogue id or out-of-range value: exit 2.
    InvalidInput(String),
    /// Physically infeasible, or the solver failed: exit 3.
    Infeasible(String),
    /// Stopped by SIGINT or SIGTERM; the message says how far the run got: exit 130.
    Interrupted(String),
}

impl CliError {
    pub fn exit_code(&self) -> ExitCode {
        ExitCode::from(match self {
            CliError::Other(_) => 1,
            CliError::InvalidInput(_) => 2,
            CliError::Infeasible(_) => 3,
            CliError::Interrupted(_) => 130,
        })
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Other(m)
            | CliError::InvalidInput(m)
            | CliError::Infeasible(m)
            | CliError::Interrupted(m) => f.write_str(m),
        }
    }
}

impl From<ScenarioError> for CliError {
    fn from(e: ScenarioError) -> Self {
        CliError::InvalidInput(e.to_string())
    }
}

/// A scenario the planner rejects as invalid is the user's input; everything else it reports
/// (screens, Ipopt) is about the physics or the solver.
impl From<PlanError> for CliError {
    fn from(e: PlanError) -> Self {
        match e {
            PlanError::Scenario(e) => e.into(),
            other => CliError::Infeasible(other.to_string()),
        }
    }
}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        CliError::Other(e.to_string())
    }
}

/// A `--out` that is a file or someone else's directory is the user's input; a write that
/// fails is not.
impl From<OutputError> for CliError {
    fn from(e: OutputError) -> Self {
        if e.is_bad_target() {
            CliError::InvalidInput(format!("--out: {e}"))
        } else {
            CliError::Other(e.to_string())
        }
    }
}

/// Bad files or options are the user's input (exit 2); a failed write is exit 1.
impl From<AnimationError> for CliError {
    fn from(e: AnimationError) -> Self {
        if e.is_invalid_input() {
            CliError::InvalidInput(e.to_string())
        } else {
            CliError::Other(e.to_string())
        }
    }
}

/// A trial's settings out of range are the user's input; a plant or MPC that fails mid-run is a
/// solver failure; a stop request is an interruption.
impl From<TrialError> for CliError {
    fn from(e: TrialError) -> Self {
        match e {
            TrialError::Invalid { .. }
            | TrialError::Setup(_)
            | TrialError::Disturbance(_)
            | TrialError::ClosedLoop(_) => CliError::InvalidInput(e.to_string()),
            TrialError::Stopped { .. } => CliError::Interrupted(e.to_string()),
            _ => CliError::Infeasible(e.to_string()),
        }
    }
}
