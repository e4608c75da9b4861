//! Planning: screen the scenario, solve (5), check the result independently.

use std::fmt;
use std::time::Duration;

use ipopt::{OptionError, ProblemError, SolveError, SolveStats, Solver, Status};
use serde::Serialize;

pub use crate::horizon::RowViolation;
use crate::horizon::{residuals, worst_rows as worst_horizon_rows};
use crate::mechanics::{goal_screen, start_screen, KnotLimits, Violation, NV};
use crate::scenario::{Scenario, ScenarioError};

use super::solver_options::PlannerOptions;
use super::trajectory_nlp::TrajectoryNlp;

/// An open-loop plan: one state/force vector per knot.
#[derive(Clone, Debug, Serialize)]
pub struct Plan {
    /// z_k = [θ_O, θ_T, θ_G, f_Ax, f_Ay, f_t, f_n, u_x, u_y], k = 0..N.
    pub knots: Vec<[f64; NV]>,
    pub knot_period_s: f64,
    pub objective: f64,
    pub tracking_cost: f64,
    pub force_cost: f64,
    /// How Ipopt ended (SolveSucceeded or SolvedToAcceptableLevel).
    #[serde(serialize_with = "display")]
    pub status: Status,
    pub iterations: usize,
    pub solve_time_s: f64,
    /// Largest |g_i| over the equality rows, from our own evaluation.
    pub max_equality_residual: f64,
    /// Largest violation of any inequality row or variable bound (≥ 0).
    pub max_inequality_violation: f64,
    #[serde(skip)]
    pub stats: SolveStats,
}

#[derive(Debug)]
pub enum PlanError {
    Scenario(ScenarioError),
    /// The fixed start knot admits no equilibrium within the limits.
    StartInfeasible(Vec<Violation>),
    /// No tool angle holds the object at the goal within the limits.
    GoalInfeasible(Vec<Violation>),
    /// Ipopt found the problem locally infeasible (or failed); the worst rows
    /// of its last iterate are named.
    Solve {
        status: Status,
        worst_rows: Vec<RowViolation>,
    },
    /// Ipopt refused the problem or could not be created.
    Ipopt(ProblemError),
    /// Ipopt refused one of the planner's options.
    Option(OptionError),
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let list = |v: &[Violation]| {
            v.iter()
                .map(|x| x.to_string())
                .collect::<Vec<_>>()
                .join("; ")
        };
        match self {
            PlanError::Scenario(e) => write!(f, "invalid scenario: {e}"),
            PlanError::StartInfeasible(v) => write!(
                f,
                "infeasible start (θ_O = 0, θ_T = task.start_theta_t_rad): {}",
                list(v)
            ),
            PlanError::GoalInfeasible(v) => {
                write!(f, "infeasible goal (task.goal_theta_o_rad): {}", list(v))
            }
            PlanError::Solve { status, worst_rows } => {
                write!(
                    f,
                    "planning failed: {} ({status})",
                    solve_failure_text(*status)
                )?;
                for r in worst_rows {
                    write!(f, "; {} violated by {:.3e}", r.row, r.violation)?;
                }
                Ok(())
            }
            PlanError::Ipopt(e) => write!(f, "Ipopt: {e}"),
            PlanError::Option(e) => write!(f, "Ipopt option: {e}"),
        }
    }
}

/// What a [`PlanError::Solve`] with `status` means, in words.
pub(crate) fn solve_failure_text(status: Status) -> String {
    match status {
        Status::InfeasibleProblemDetected => {
            "Ipopt found the problem locally infeasible".to_owned()
        }
        other => format!("Ipopt stopped without a solution: {other}"),
    }
}

impl std::error::Error for PlanError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            PlanError::Scenario(e) => Some(e),
            PlanError::Ipopt(e) => Some(e),
            PlanError::Option(e) => Some(e),
            _ => None,
        }
    }
}

impl From<ScenarioError> for PlanError {
    fn from(e: ScenarioError) -> Self {
        PlanError::Scenario(e)
    }
}

/// Serialises a value by its `Display` text.
fn display<T: fmt::Display, S: serde::Serializer>(v: &T, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(v)
}

/// Limits of one knot as the mechanics checks need them.
pub fn knot_limits(s: &Scenario) -> KnotLimits {
    KnotLimits {
        kappa_rad: s.bounds.kappa_rad,
        f_max_n: s.bounds.f_max_n,
        f_n_min_n: s.bounds.f_n_min_n,
        u_max_n: s.grasp.u_max_n,
    }
}

/// Physical screens that need no solver. Exact only for the zero-moment
/// grasp: with a moment budget E6 is a range and these would be too strict.
pub fn screen(s: &Scenario) -> Result<(), PlanError> {
    s.validate()?;
    if s.grasp.moment_max_nm > 0.0 {
        return Ok(());
    }
    let (p, limits) = (s.model_params(), knot_limits(s));
    start_screen(&p, s.task.start_theta_t_rad, &limits).map_err(PlanError::StartInfeasible)?;
    goal_screen(&p, s.task.goal_theta_o_rad, &limits).map_err(PlanError::GoalInfeasible)?;
    Ok(())
}

/// Screens, builds and solves the TO for `s` with a fresh solver.
pub fn plan(s: &Scenario, options: &PlannerOptions) -> Result<Plan, PlanError> {
    screen(s)?;
    let mut solver = Solver::new().map_err(PlanError::Ipopt)?;
    options.apply(&mut solver).map_err(PlanError::Option)?;
    let mut nlp = TrajectoryNlp::new(s).map_err(PlanError::Scenario)?;
    solve(&mut solver, &mut nlp, s.task.knot_period_s)
}

/// Solves an already-built TO with a configured solver.
pub fn solve(
    solver: &mut Solver,
    nlp: &mut TrajectoryNlp,
    knot_period_s: f64,
) -> Result<Plan, PlanError> {
    match solver.solve(nlp) {
        Ok(sol) => Ok(build_plan(
            nlp,
            &sol.iterate.x,
            sol.status,
            sol.stats.clone(),
            knot_period_s,
        )),
        Err(SolveError::Problem(e)) => Err(PlanError::Ipopt(e)),
        Err(SolveError::Failed(f)) => {
            let worst_rows = f
                .last_iterate
                .as_ref()
                .map(|it| worst_rows(nlp, &it.x, 5))
                .unwrap_or_default();
            Err(PlanError::Solve {
                status: f.status,
                worst_rows,
            })
        }
    }
}

fn build_plan(
    nlp: &mut TrajectoryNlp,
    x: &[f64],
    status: Status,
    stats: SolveStats,
    knot_period_s: f64,
) -> Plan {
    let (eq, ineq) = residuals(nlp.horizon_mut(), x);
    let cost = nlp.cost_parts(x);
    let (tracking, force) = (cost.tracking, cost.force);
    Plan {
        knots: x
            .chunks_exact(NV)
            .map(|z| z.try_into().expect("NV-sized chunk"))
            .collect(),
        knot_period_s,
        objective: tracking + force,
        tracking_cost: tracking,
        force_cost: force,
        status,
        iterations: stats.iterations,
        solve_time_s: stats.wall_time.max(Duration::ZERO).as_secs_f64(),
        max_equality_residual: eq,
        max_inequality_violation: ineq,
        stats,
    }
}

/// The `count` most violated rows of `x`, named.
pub fn worst_rows(nlp: &mut TrajectoryNlp, x: &[f64], count: usize) -> Vec<RowViolation> {
    worst_horizon_rows(nlp.horizon_mut(), x, count)
}
