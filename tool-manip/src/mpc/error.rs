//! The one error type of the MPC: only construction and configuration can fail. A step never
//! fails; it falls back (see [`super::MpcStep::fallback`]).

use std::fmt;

use ipopt::{OptionError, ProblemError};

use crate::scenario::ScenarioError;

#[derive(Debug)]
#[non_exhaustive]
pub enum MpcError {
    /// An [`super::MpcOptions`] field (or a setter's argument) is out of range.
    Invalid {
        field: &'static str,
        reason: String,
    },
    Scenario(ScenarioError),
    /// The reference is unusable.
    Reference(ReferenceError),
    /// Ipopt rejected an option.
    Option(OptionError),
    /// The Ipopt application could not be created.
    Solver(ProblemError),
}

/// Why a plan cannot serve as the MPC's reference.
#[derive(Clone, Debug, PartialEq)]
pub enum ReferenceError {
    /// No duration: a plan with fewer than two knots.
    TooShort { duration_s: f64 },
    /// A knot is not finite.
    NonFinite,
}

impl fmt::Display for ReferenceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::TooShort { duration_s } => {
                write!(
                    f,
                    "duration {duration_s} s: the plan needs at least two knots"
                )
            }
            Self::NonFinite => write!(f, "non-finite knot"),
        }
    }
}

impl MpcError {
    pub(crate) fn invalid(field: &'static str, reason: impl Into<String>) -> Self {
        Self::Invalid {
            field,
            reason: reason.into(),
        }
    }
}

impl fmt::Display for MpcError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Invalid { field, reason } => write!(f, "invalid MPC option {field}: {reason}"),
            Self::Scenario(e) => write!(f, "invalid scenario: {e}"),
            Self::Reference(e) => write!(f, "unusable reference: {e}"),
            Self::Option(e) => write!(f, "Ipopt option: {e}"),
            Self::Solver(e) => write!(f, "Ipopt: {e}"),
        }
    }
}

impl std::error::Error for MpcError {}

impl From<ScenarioError> for MpcError {
    fn from(e: ScenarioError) -> Self {
        Self::Scenario(e)
    }
}

impl From<OptionError> for MpcError {
    fn from(e: OptionError) -> Self {
        Self::Option(e)
    }
}

impl From<ProblemError> for MpcError {
    fn from(e: ProblemError) -> Self {
        Self::Solver(e)
    }
}
