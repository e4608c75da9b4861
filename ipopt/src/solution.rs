//! What a solve returns: the point, multipliers and statistics.

use std::time::Duration;

use crate::kkt::KktStats;
use crate::options::OptionValue;
use crate::status::Status;
use crate::structure::FreshReason;

/// Primal-dual point: x, g(x), constraint multipliers λ and bound
/// multipliers z_L, z_U (Ipopt's sign convention).
#[derive(Clone, Debug, PartialEq)]
pub struct Iterate {
    pub x: Vec<f64>,
    pub g: Vec<f64>,
    pub lambda: Vec<f64>,
    pub z_l: Vec<f64>,
    pub z_u: Vec<f64>,
    pub objective: f64,
}

/// A warm start: a previous (possibly shifted) primal-dual point.
#[derive(Clone, Debug, PartialEq)]
pub struct WarmStart {
    pub x: Vec<f64>,
    pub lambda: Vec<f64>,
    pub z_l: Vec<f64>,
    pub z_u: Vec<f64>,
}

/// Time spent in Ipopt's parts (wall clock).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Timings {
    pub total: Duration,
    /// MUMPS analysis (ordering and symbolic factorisation).
    pub symbolic_factorization: Duration,
    /// Reads 0 with MUMPS in 3.11 (see PERF.md); kept for other solvers.
    pub numeric_factorization: Duration,
    pub back_solve: Duration,
    /// Whole primal-dual system solves (factorisation + solves + refinement).
    pub pd_system: Duration,
    /// Function evaluations as Ipopt timed them.
    pub function_evaluations: Duration,
    /// Time inside this crate's callbacks (measured in Rust).
    pub callbacks: Duration,
    /// Wall time inside MUMPS by phase, measured around each `dmumps_c` call.
    pub mumps_analysis: Duration,
    pub mumps_factorization: Duration,
    pub mumps_solve: Duration,
}

#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct EvalCounts {
    pub objective: usize,
    pub gradient: usize,
    pub constraints: usize,
    pub jacobian: usize,
    pub hessian: usize,
}

/// A user option a solve did not use as set, what it used and why.
#[derive(Clone, Debug, PartialEq)]
pub struct OptionOverride {
    pub name: String,
    pub requested: OptionValue,
    pub used: OptionValue,
    pub reason: &'static str,
}

/// Statistics of one solve. After an abnormal end (invalid number, evaluation
/// error) Ipopt keeps no statistics: the iteration and evaluation counts are
/// then read from its iterate data and the four infeasibilities are NaN.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SolveStats {
    pub iterations: usize,
    pub cpu_time: Duration,
    pub wall_time: Duration,
    /// Unscaled final infeasibilities as Ipopt reports them.
    pub dual_infeasibility: f64,
    pub constraint_violation: f64,
    pub complementarity: f64,
    pub kkt_error: f64,
    pub evaluations: EvalCounts,
    pub timings: Timings,
    /// True if the solve reused the previous structure (`ReOptimizeTNLP`).
    pub reoptimized: bool,
    /// Why the solve built a fresh structure; `None` exactly when `reoptimized`.
    pub fresh_reason: Option<FreshReason>,
    /// Options this solve could not use as the user set them.
    pub overridden_options: Vec<OptionOverride>,
    /// MUMPS analyses (ordering + symbolic factorisation) run in this solve,
    /// and analyses skipped because the structure was unchanged.
    pub mumps_analyses: usize,
    pub mumps_analyses_reused: usize,
    /// MUMPS numeric factorisations (one per inertia-correction trial) and
    /// solves with the factors (iterative refinement included).
    pub mumps_factorizations: usize,
    pub mumps_solves: usize,
    /// The native KKT solver's work and its fallbacks to MUMPS (which the
    /// `mumps_*` counts and timings above include).
    pub kkt: KktStats,
}

/// A solve that ended at a solution (see [`Status::is_success`]).
#[derive(Clone, Debug)]
pub struct Solution {
    pub status: Status,
    pub iterate: Iterate,
    pub stats: SolveStats,
}

impl Solution {
    pub fn x(&self) -> &[f64] {
        &self.iterate.x
    }
    pub fn objective(&self) -> f64 {
        self.iterate.objective
    }
    /// g(x) at the solution.
    pub fn constraints(&self) -> &[f64] {
        &self.iterate.g
    }
    /// Constraint multipliers λ.
    pub fn lambda(&self) -> &[f64] {
        &self.iterate.lambda
    }
    /// Lower-bound multipliers z_L (≥ 0).
    pub fn z_l(&self) -> &[f64] {
        &self.iterate.z_l
    }
    /// Upper-bound multipliers z_U (≥ 0).
    pub fn z_u(&self) -> &[f64] {
        &self.iterate.z_u
    }
    /// The primal-dual point as a warm start for a similar problem.
    pub fn warm_start(&self) -> WarmStart {
        self.iterate.warm_start()
    }
}

impl Iterate {
    /// This point as a warm start (e.g. a failed run's last iterate).
    pub fn warm_start(&self) -> WarmStart {
        WarmStart {
            x: self.x.clone(),
            lambda: self.lambda.clone(),
            z_l: self.z_l.clone(),
            z_u: self.z_u.clone(),
        }
    }
}

pub(crate) fn seconds(s: f64) -> Duration {
    if s.is_finite() && s > 0.0 {
        Duration::from_secs_f64(s)
    } else {
        Duration::ZERO
    }
}
