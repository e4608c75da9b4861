//! The open-loop planner: trajectory optimisation (5) on the knot model.

mod initial_guess;
mod plan;
mod reference;
mod solver_options;
mod trajectory_nlp;

pub use initial_guess::initial_guess;
pub(crate) use plan::solve_failure_text;
pub use plan::{knot_limits, plan, screen, solve, worst_rows, Plan, PlanError, RowViolation};
pub use reference::Reference;
pub use solver_options::PlannerOptions;
pub use trajectory_nlp::{InitialPointError, TrajectoryNlp};
