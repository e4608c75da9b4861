//! The plant's one error type. Every failure is reported, none panics, and a failed step leaves
//! the state untouched (never NaN).

use std::fmt;
use std::sync::Arc;

use clarabel::solver::{SolverError, SolverStatus};

use crate::tool::ToolShapeError;

/// Everything that can go wrong while building or stepping the plant.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub enum PlantError {
    /// A [`super::PlantConfig`] field is out of range; `field` is its name.
    InvalidConfig { field: &'static str, reason: String },
    /// A scenario value the plant uses is out of range; `field` is the dotted scenario key.
    InvalidScenario { field: &'static str, reason: String },
    /// The scenario's tool has no valid outline ([`ToolShapeError::field`] names the key).
    ToolShape(ToolShapeError),
    /// The initial state is not finite.
    InvalidState { reason: String },
    /// A command or external force is not finite (`what` names it).
    InvalidInput { what: String },
    /// Clarabel rejected the step program before solving (a bug in the assembly).
    SolverSetup {
        time_s: f64,
        /// Shared so that the error stays `Clone` (Clarabel's is not).
        source: Arc<SolverError>,
    },
    /// The step program was not solved (infeasible contact set, iteration limit, numerical
    /// trouble). `time_s` is the time at the start of the failed step.
    SolverFailed {
        time_s: f64,
        status: SolverStatus,
        iterations: u32,
    },
    /// The solver reported success with a non-finite solution.
    NonFiniteSolution { time_s: f64 },
}

impl PlantError {
    pub(crate) fn config(field: &'static str, reason: impl Into<String>) -> Self {
        Self::InvalidConfig {
            field,
            reason: reason.into(),
        }
    }

    pub(crate) fn scenario(field: &'static str, reason: impl Into<String>) -> Self {
        Self::InvalidScenario {
            field,
            reason: reason.into(),
        }
    }
}

impl fmt::Display for PlantError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidConfig { field, reason } => write!(f, "invalid plant `{field}`: {reason}"),
            Self::InvalidScenario { field, reason } => {
                write!(f, "invalid scenario `{field}` for the plant: {reason}")
            }
            Self::InvalidState { reason } => write!(f, "invalid plant state: {reason}"),
            Self::InvalidInput { what } => write!(f, "non-finite plant input: {what}"),
            Self::ToolShape(e) => {
                write!(f, "invalid scenario `{}` for the plant: {e}", e.field())
            }
            Self::SolverSetup { time_s, source } => {
                write!(f, "plant step at t = {time_s} s: solver setup failed: {source}")
            }
            Self::SolverFailed {
                time_s,
                status,
                iterations,
            } => write!(
                f,
                "plant step at t = {time_s} s: step program not solved ({status:?} after {iterations} iterations)"
            ),
            Self::NonFiniteSolution { time_s } => {
                write!(f, "plant step at t = {time_s} s: non-finite solution")
            }
        }
    }
}

impl std::error::Error for PlantError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::ToolShape(e) => Some(e),
            Self::SolverSetup { source, .. } => Some(source.as_ref()),
            _ => None,
        }
    }
}
