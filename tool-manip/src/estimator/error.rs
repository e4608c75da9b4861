//! The one error type of the estimator.

use std::fmt;

/// What can go wrong when building or feeding a [`super::TactileEstimator`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum EstimatorError {
    /// A configuration or tool value is out of range; `field` is its name in
    /// [`super::EstimatorConfig`] (or `tool.grasp_m`, `tool.gamma_rad`).
    Invalid { field: &'static str, reason: String },
    /// No usable sample has arrived since construction or the last reset, so there is no
    /// estimate to return.
    NoEstimate,
}

impl EstimatorError {
    pub(crate) fn invalid(field: &'static str, reason: impl Into<String>) -> Self {
        Self::Invalid {
            field,
            reason: reason.into(),
        }
    }

    /// The field an [`EstimatorError::Invalid`] is about.
    pub fn field(&self) -> Option<&'static str> {
        match self {
            Self::Invalid { field, .. } => Some(field),
            Self::NoEstimate => None,
        }
    }
}

impl fmt::Display for EstimatorError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Invalid { field, reason } => {
                write!(f, "invalid estimator input {field}: {reason}")
            }
            Self::NoEstimate => write!(
                f,
                "no estimate yet: every sample so far was missing or non-finite"
            ),
        }
    }
}

impl std::error::Error for EstimatorError {}
