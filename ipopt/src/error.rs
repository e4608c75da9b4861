//! Errors: bad problem data (caught before Ipopt runs), callback failures and
//! failed solves.

use std::fmt;

use crate::solution::{Iterate, SolveStats, WarmStart};
use crate::status::Status;

/// Problem data rejected before it reaches Ipopt.
#[derive(Clone, Debug, PartialEq)]
pub enum ProblemError {
    NoVariables,
    Length {
        what: String,
        expected: usize,
        actual: usize,
    },
    NotFinite {
        what: &'static str,
        index: usize,
        value: f64,
    },
    InvertedBounds {
        what: &'static str,
        index: usize,
        lower: f64,
        upper: f64,
    },
    InfiniteBound {
        what: &'static str,
        index: usize,
        value: f64,
    },
    Sparsity {
        what: &'static str,
        entry: usize,
        reason: String,
    },
    Negative {
        what: &'static str,
        index: usize,
        value: f64,
    },
    TooLarge {
        what: &'static str,
    },
    /// Creating the Ipopt application failed (out of memory).
    CreateFailed,
}

impl fmt::Display for ProblemError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use ProblemError::*;
        match self {
            NoVariables => write!(f, "the problem has no variables (n = 0)"),
            Length {
                what,
                expected,
                actual,
            } => {
                write!(f, "{what}: expected length {expected}, got {actual}")
            }
            NotFinite { what, index, value } => {
                write!(f, "{what}[{index}] = {value} is not finite")
            }
            InvertedBounds {
                what,
                index,
                lower,
                upper,
            } => {
                write!(
                    f,
                    "{what}[{index}]: lower bound {lower} > upper bound {upper}"
                )
            }
            InfiniteBound { what, index, value } => {
                write!(
                    f,
                    "{what}[{index}] = {value}: bound is infinite on the wrong side"
                )
            }
            Sparsity {
                what,
                entry,
                reason,
            } => write!(f, "{what} sparsity entry {entry}: {reason}"),
            Negative { what, index, value } => write!(f, "{what}[{index}] = {value} must be ≥ 0"),
            TooLarge { what } => write!(f, "{what} is too large for Ipopt's 32-bit indices"),
            CreateFailed => write!(f, "could not create the Ipopt application"),
        }
    }
}

impl std::error::Error for ProblemError {}

/// Returned by an [`crate::Nlp`] callback that cannot evaluate at `x`.
/// Ipopt then backtracks (in a line search) or stops.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EvalError(pub String);

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "evaluation failed: {}", self.0)
    }
}

impl std::error::Error for EvalError {}

/// Why the observer stopped a solve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    Deadline,
    StopToken,
    Observer,
    CallbackPanicked,
}

/// A solve that did not end at a solution. The last iterate is kept under its
/// own name so it is never mistaken for an optimum.
#[derive(Clone, Debug)]
pub enum SolveError {
    Problem(ProblemError),
    Failed(Box<FailedSolve>),
}

#[derive(Clone, Debug)]
pub struct FailedSolve {
    pub status: Status,
    pub stop_reason: Option<StopReason>,
    /// The callback error Ipopt did not recover from: one after which no
    /// iteration was accepted. Errors Ipopt backtracked from are not kept.
    pub eval_error: Option<EvalError>,
    /// Ipopt's own error message for this solve (e.g. an option it could
    /// not use), captured instead of printed.
    pub message: Option<String>,
    /// Where Ipopt stopped, if it got that far.
    pub last_iterate: Option<Iterate>,
    pub stats: SolveStats,
}

impl SolveError {
    pub fn status(&self) -> Option<Status> {
        match self {
            SolveError::Problem(_) => None,
            SolveError::Failed(f) => Some(f.status),
        }
    }
    pub fn stop_reason(&self) -> Option<StopReason> {
        match self {
            SolveError::Problem(_) => None,
            SolveError::Failed(f) => f.stop_reason,
        }
    }
    pub fn failed(&self) -> Option<&FailedSolve> {
        match self {
            SolveError::Problem(_) => None,
            SolveError::Failed(f) => Some(f),
        }
    }
    /// Where Ipopt stopped, if it got that far.
    pub fn last_iterate(&self) -> Option<&Iterate> {
        self.failed().and_then(|f| f.last_iterate.as_ref())
    }
}

impl FailedSolve {
    /// The last iterate as a warm start for another attempt.
    pub fn warm_start(&self) -> Option<WarmStart> {
        self.last_iterate.as_ref().map(Iterate::warm_start)
    }
}

impl From<ProblemError> for SolveError {
    fn from(e: ProblemError) -> Self {
        SolveError::Problem(e)
    }
}

impl fmt::Display for SolveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolveError::Problem(e) => write!(f, "invalid problem: {e}"),
            SolveError::Failed(fail) => {
                write!(f, "Ipopt stopped with {}", fail.status)?;
                if let Some(reason) = fail.stop_reason {
                    write!(f, " ({reason:?})")?;
                }
                if let Some(e) = &fail.eval_error {
                    write!(f, "; {e}")?;
                }
                write!(f, " after {} iterations", fail.stats.iterations)?;
                if let Some(m) = &fail.message {
                    write!(f, " (Ipopt: {m})")?;
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for SolveError {}
