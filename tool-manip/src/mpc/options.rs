//! MPC settings: horizon, weights, rate bounds, the per-step compute budget (iterations;
//! optionally wall clock) and the Ipopt options of cold and warm solves (PERF.md; measured with `cargo bench -p tool-manip --bench
//! mpc`).

use std::ops::RangeInclusive;
use std::time::Duration;

use ipopt::{OptionValue, Solver};

use super::error::MpcError;

/// Re-planning and estimator rates of a closed loop (Hz): at most the plant's 20 Hz; at least
/// one update every 20 s (a tenth of P0's plan).
pub const CLOSED_LOOP_RATE_HZ: RangeInclusive<f64> = 0.05..=20.0;
/// Longest MPC horizon (knots): P0's is 160; beyond this a solve cannot keep up with any rate.
pub const MAX_MPC_HORIZON_KNOTS: usize = 1000;

/// Everything the MPC (9) needs besides the scenario and the reference (MODEL.md §2.12).
#[derive(Clone, Debug, PartialEq)]
pub struct MpcOptions {
    /// N: knots z_{t+1}..z_{t+N} in the horizon (160 → an 80 s lookahead at 0.5 s).
    pub horizon_knots: usize,
    /// Δt: MPC period and knot spacing \[R14\].
    pub period_s: f64,
    /// q_M: weight of (θ_O,k − θ̄_O,k)² [1/rad²]. q_M ≫ r, or the force cost makes θ_O lag.
    pub q_m: f64,
    /// r: weight of ‖u_k‖² [1/N²].
    pub r: f64,
    /// ρ_σ: weight of each elastic slack of the first rate row [1/rad].
    pub slack_weight: f64,
    /// MPC rate bound / reference rate bound, per second. Must exceed 1, or a lag behind a
    /// reference that ramps at its own bound can never be recovered (§2.12: 2×).
    pub rate_factor: f64,
    /// Optional wall-clock budget of one solve ([`ipopt::SolveControl::deadline`]), for
    /// real-time use; Ipopt stops at the first iteration that ends after it, so a step may
    /// overrun it by one iteration. `None` (the default, and what every simulated trial
    /// uses) leaves the iteration limits [`MpcSolverOptions::max_iter`] and
    /// [`MpcSolverOptions::cold_max_iter`] as the only budget, so that a trial's outcome
    /// does not depend on the machine or its load.
    pub deadline: Option<Duration>,
    /// Warm-start every step after the first from the previous solution shifted.
    pub warm_start: bool,
    /// Δμ ≥ 0: friction margin at B. The MPC's rows I3/I4 use μ_B − Δμ instead of μ_B,
    /// |f_t| ≤ (μ_B − Δμ) f_n (MODEL.md §4 item 4). 0 = the paper's MPC. Must be < μ_B.
    pub friction_margin: f64,
    /// m_G,max of the MPC's E6 rows (§2.13), overriding the scenario's
    /// `grasp.moment_max_nm` for the MPC only (the offline plan keeps the scenario's);
    /// `None` = the scenario's value (0 for P0, the paper's zero-moment grasp).
    pub moment_max_nm: Option<f64>,
    /// With `moment_max_nm`: the bound of the knots whose reference θ̄_O is past the
    /// balance angle atan(ŵ/ĥ) (the restoring phase, where the tool holds the box back):
    /// `None` = the same bound everywhere. The bounded moment helps while the tool tips the
    /// box and hurts once it holds it back (docs/table2.md); > 0, so the E6 rows stay
    /// ranged (an equality would change Ipopt's structure whenever the phase boundary moves).
    pub restoring_moment_max_nm: Option<f64>,
    /// Accept B's offset d̂ along the tip face ([`super::MpcMeasurement::contact_offset_m`])
    /// as a parameter of the knot rows: E6's f_n entry (s_x − d̂) is then always in the
    /// pattern. Off: the pattern drops it for a tool with s_x = 0 (MODEL.md's counts) and
    /// a measurement with d̂ ≠ 0 is refused.
    pub contact_offset: bool,
    pub solver: MpcSolverOptions,
}

impl Default for MpcOptions {
    fn default() -> Self {
        Self {
            horizon_knots: 160,
            period_s: 0.5,
            q_m: 100.0,
            r: 0.01,
            slack_weight: 1e3,
            rate_factor: 2.0,
            deadline: None,
            warm_start: true,
            friction_margin: 0.0,
            moment_max_nm: None,
            restoring_moment_max_nm: None,
            contact_offset: false,
            solver: MpcSolverOptions::default(),
        }
    }
}

impl MpcOptions {
    /// Range checks; the error names the field.
    pub fn validate(&self) -> Result<(), MpcError> {
        let positive = [
            ("period_s", self.period_s),
            ("q_m", self.q_m),
            ("r", self.r),
            ("slack_weight", self.slack_weight),
            ("rate_factor", self.rate_factor),
            ("solver.tol", self.solver.tol),
            ("solver.cold_mu_init", self.solver.cold_mu_init),
            ("solver.warm_mu_init", self.solver.warm_mu_init),
            ("solver.warm_bound_push", self.solver.warm_bound_push),
            (
                "solver.warm_mult_bound_push",
                self.solver.warm_mult_bound_push,
            ),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(MpcError::invalid(field, format!("{value} must be > 0")));
            }
        }
        if !(self.friction_margin.is_finite() && self.friction_margin >= 0.0) {
            return Err(MpcError::invalid(
                "friction_margin",
                format!("{} must be finite and ≥ 0", self.friction_margin),
            ));
        }
        if let Some(m) = self.moment_max_nm {
            // The limit of the scenario's grasp.moment_max_nm.
            if !(m.is_finite() && (0.0..=10.0).contains(&m)) {
                return Err(MpcError::invalid(
                    "moment_max_nm",
                    format!("{m} must be in [0, 10] N·m"),
                ));
            }
        }
        if let Some(m) = self.restoring_moment_max_nm {
            let Some(bound) = self.moment_max_nm else {
                return Err(MpcError::invalid(
                    "restoring_moment_max_nm",
                    "needs moment_max_nm (the bound of the tipping phase)",
                ));
            };
            if !(m.is_finite() && m > 0.0 && m <= bound) {
                return Err(MpcError::invalid(
                    "restoring_moment_max_nm",
                    format!("{m} must be in (0, moment_max_nm = {bound}]"),
                ));
            }
        }
        let n = self.horizon_knots;
        if !(2..=MAX_MPC_HORIZON_KNOTS).contains(&n) {
            return Err(MpcError::invalid(
                "horizon_knots",
                format!("{n}: must be in [2, {MAX_MPC_HORIZON_KNOTS}]"),
            ));
        }
        if !CLOSED_LOOP_RATE_HZ.contains(&(1.0 / self.period_s)) {
            return Err(MpcError::invalid(
                "period_s",
                format!(
                    "{} s: the rate must be in [{}, {}] Hz",
                    self.period_s,
                    CLOSED_LOOP_RATE_HZ.start(),
                    CLOSED_LOOP_RATE_HZ.end()
                ),
            ));
        }
        if self.solver.max_iter < 1 {
            return Err(MpcError::invalid("solver.max_iter", "must be ≥ 1"));
        }
        if self.solver.cold_max_iter < 1 {
            return Err(MpcError::invalid("solver.cold_max_iter", "must be ≥ 1"));
        }
        if self.deadline.is_some_and(|d| d.is_zero()) {
            return Err(MpcError::invalid("deadline", "must be > 0 when set"));
        }
        if self.solver.warm_bound_push >= 0.5 {
            return Err(MpcError::invalid("solver.warm_bound_push", "must be < 0.5"));
        }
        Ok(())
    }
}

/// Ipopt options of the MPC solves, chosen on `benches/mpc.rs` (P0, N = 160, 60 steps, 2
/// cores; iteration counts are load-independent, times moved 1.5× with machine load):
/// * `mu_strategy monotone`: Ipopt builds the barrier update once, at the first (cold)
///   solve, and every re-optimisation keeps it, so one strategy serves all steps. Adaptive
///   halves the cold solve (12 vs 29 iterations) but warm steps take 7 (max 15-23) instead
///   of 4 (max 8-22) and each iteration is dearer; the cold solve happens once.
/// * warm `mu_init 1e-8` (PERF.md has 1e-6): 4 iterations median vs 8, and a more accurate
///   objective at `tol 1e-6` (1.3e-5 from J* vs 1.2e-4 with 1e-6: the bias is ~μ per active
///   bound); 1e-9 lengthens the tail (p95 10). `warm_start_*_push/frac 1e-6` (1e-3: 6).
/// * `warm_start_mult_bound_push 1e-5` (x and slack pushes stay 1e-6): the floor of the
///   shifted bound multipliers. Every warm solve spends its first iterations on the active
///   set change (steps cut by the fraction to the boundary, μ stays 1e-8, no restoration or
///   inertia correction); a floor of 1e-5 instead of 1e-6 shortens that, in the kkt
///   bench's 29 warm steps 4.0 iterations mean (p50 4, max 7) instead of 4.4 (p50 5, max 8),
///   over 79 steps p95 7 instead of 9; the closed-loop bench (3 trials per cell) 2.68
///   instead of 2.74 mean, same quantiles and outcomes. Step costs move 6e-9 relative
///   (median; max 6e-8 over the 29 steps, 1.7e-7 over 79), far inside the 1.5e-5 that both
///   stay from the `tol 1e-10` optimum. 1e-4 or 3e-6 help less, 1e-8 not at all.
/// * `tol 1e-6`: 1e-8 costs 8-12 warm iterations.
/// * SCOTCH ordering (`mumps_pivot_order 3`): its 12 ms analysis is paid once, because
///   re-optimisation with `mumps_permuting_scaling 0` skips MUMPS's analysis, and its
///   factorisations are 2.5× cheaper than AMD/AMF/METIS here; explicit because `auto`
///   changes with N. Without the analysis reuse a warm step costs 12 ms more.
/// * `mumps_scaling 0`, `mumps_permuting_scaling 0`: value-independent analysis (the
///   condition for the reuse) and less KKT time.
/// * `min_refinement_steps 0`: a solve is refined only when its residual asks for it; warm
///   steps then need 4.0 MUMPS solves instead of 7.9, same iterations.
/// * Iteration limits as the compute budget: 60 for a warm step, 200 for a cold one (the
///   robot waits for the first solve). The paper re-plans at 2 Hz; a warm iteration costs
///   2.3 ms on a nominal step and up to 8 ms after a disturbance (inertia corrections) on
///   the reference 2-core machine, so 60 iterations are what a 0.4-0.5 s slot holds there.
#[derive(Clone, Debug, PartialEq)]
pub struct MpcSolverOptions {
    pub tol: f64,
    /// Iteration budget of a warm step (Ipopt's `max_iter`).
    pub max_iter: i32,
    /// Iteration budget of a cold step: the first, or one after a reset.
    pub cold_max_iter: i32,
    /// `monotone` or `adaptive` (never Mehrotra: it fails on this nonconvex NLP, PERF.md).
    pub mu_strategy: &'static str,
    /// MUMPS ICNTL(7): 0 AMD, 2 AMF, 3 SCOTCH, 4 PORD, 5 METIS, 6 QAMD.
    pub mumps_pivot_order: i32,
    /// μ of a cold solve (Ipopt's default).
    pub cold_mu_init: f64,
    /// μ of a warm solve: the previous solution is already near the optimum.
    pub warm_mu_init: f64,
    /// `warm_start_bound_push`, `_bound_frac`, `_slack_bound_push`, `_slack_bound_frac`.
    pub warm_bound_push: f64,
    /// `warm_start_mult_bound_push`.
    pub warm_mult_bound_push: f64,
    /// Ipopt's `min_refinement_steps` (Ipopt's default 1).
    pub min_refinement_steps: i32,
    pub print_level: i32,
    /// Anything else, applied last.
    pub extra: Vec<(String, OptionValue)>,
}

impl Default for MpcSolverOptions {
    fn default() -> Self {
        Self {
            tol: 1e-6,
            max_iter: 60,
            cold_max_iter: 200,
            mu_strategy: "monotone",
            mumps_pivot_order: 3,
            cold_mu_init: 0.1,
            warm_mu_init: 1e-8,
            warm_bound_push: 1e-6,
            warm_mult_bound_push: 1e-5,
            min_refinement_steps: 0,
            print_level: 0,
            extra: Vec::new(),
        }
    }
}

/// Which start the next solve uses; `mu_init` differs between the two.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Regime {
    Cold,
    Warm,
}

impl MpcSolverOptions {
    /// Options that hold for every solve (set once, at construction).
    pub(crate) fn apply(&self, solver: &mut Solver) -> Result<(), MpcError> {
        let set = |solver: &mut Solver, name: &str, value: OptionValue| {
            solver.set_option(name, value).map_err(MpcError::from)
        };
        set(solver, "tol", self.tol.into())?;
        set(solver, "mu_strategy", self.mu_strategy.into())?;
        set(solver, "mumps_pivot_order", self.mumps_pivot_order.into())?;
        // Value-independent analysis: the condition for skipping it on re-optimisation.
        set(solver, "mumps_permuting_scaling", 0.into())?;
        set(solver, "mumps_scaling", 0.into())?;
        for name in [
            "warm_start_bound_push",
            "warm_start_bound_frac",
            "warm_start_slack_bound_push",
            "warm_start_slack_bound_frac",
        ] {
            set(solver, name, self.warm_bound_push.into())?;
        }
        set(
            solver,
            "warm_start_mult_bound_push",
            self.warm_mult_bound_push.into(),
        )?;
        set(
            solver,
            "min_refinement_steps",
            self.min_refinement_steps.into(),
        )?;
        set(solver, "print_level", self.print_level.into())?;
        for (name, value) in &self.extra {
            set(solver, name, value.clone())?;
        }
        Ok(())
    }

    /// The options that differ between a cold and a warm solve.
    pub(crate) fn apply_regime(&self, solver: &mut Solver, regime: Regime) -> Result<(), MpcError> {
        let (mu_init, max_iter) = match regime {
            Regime::Cold => (self.cold_mu_init, self.cold_max_iter),
            Regime::Warm => (self.warm_mu_init, self.max_iter),
        };
        solver.set_option("mu_init", mu_init)?;
        solver.set_option("max_iter", max_iter)?;
        Ok(())
    }
}
