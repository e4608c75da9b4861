//! The one error type of the commands, with the exit status it maps to.

use std::fmt;
use std::process::ExitCode;

use tool_manip::planner::PlanError;
use tool_manip::report::animation::AnimationError;
use tool_manip::scenario::ScenarioError;

/// Why a command failed; the variant decides the exit status (documented in `--help`).
#[derive(Debug)]
pub enum CliError {
    /// An output file could not be written, or a check could not run: exit 1.
    Other(String),
    /// Bad scenario file, `--set`, catalogue id or out-of-range value: exit 2.
    InvalidInput(String),
    /// Physically infeasible, or the solver failed: exit 3.
    Infeasible(String),
}

impl CliError {
    pub fn exit_code(&self) -> ExitCode {
        ExitCode::from(match self {
            CliError::Other(_) => 1,
            CliError::InvalidInput(_) => 2,
            CliError::Infeasible(_) => 3,
        })
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Other(m) | CliError::InvalidInput(m) | CliError::Infeasible(m) => {
                f.write_str(m)
            }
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
