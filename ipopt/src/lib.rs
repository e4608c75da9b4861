//! A safe layer over Debian's Ipopt 3.11.9 (MUMPS), through `ipopt-sys`.
//!
//! - [`Nlp`]: the problem trait (dims, bounds, validated [`Sparsity`],
//!   f, ∇f, g, Jacobian and Hessian values).
//! - [`Solver`]: a persistent application with typed options; a re-solve goes
//!   through `ReOptimizeTNLP` (skipping MUMPS's symbolic analysis) only when
//!   the re-solve rule proves Ipopt sees the same structure, else it starts
//!   fresh ([`SolveStats::fresh_reason`] says why). Warm starts, observers,
//!   deadlines and stop tokens via [`SolveControl`].
//! - Everything is validated before Ipopt runs; panics in callbacks are
//!   caught and resumed after Ipopt returns; one process-wide re-entrant lock
//!   serialises Ipopt (Debian's MUMPS is not thread-safe).
//! - KKT solver: the native sparse LDLᵀ by default, or MUMPS with option
//!   `kkt_solver mumps` (or `TM_KKT_SOLVER=mumps`); see [`KktSolver`].
//! - [`fd`]: finite-difference checks of gradient, Jacobian (including
//!   entries outside the pattern) and Hessian; [`derivative_test`]: Ipopt's
//!   own checker with its verdict parsed.

mod availability;
mod callbacks;
pub mod derivative_test;
mod error;
pub mod fd;
mod forward;
mod kkt;
mod lock;
mod nlp;
mod observer;
mod options;
mod solution;
mod solver;
mod sparsity;
mod status;
mod structure;
pub mod test_problems;
mod validate;

pub use error::{EvalError, FailedSolve, ProblemError, SolveError, StopReason};
pub use kkt::{KktSolver, KktStats, UnknownKktSolver, KKT_SOLVER_ENV, KKT_SOLVER_OPTION};
pub use nlp::{Nlp, Scaling};
pub use observer::{Control, Iteration, StopToken};
pub use options::{OptionError, OptionValue};
pub use solution::{EvalCounts, Iterate, OptionOverride, Solution, SolveStats, Timings, WarmStart};
pub use solver::{set_mumps_analysis_reuse, SolveControl, Solver};
pub use sparsity::Sparsity;
pub use status::Status;
pub use structure::FreshReason;
