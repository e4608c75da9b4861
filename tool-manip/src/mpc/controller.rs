//! The MPC controller: one persistent Ipopt solver and one NLP, re-solved every period from
//! the measured state (MODEL.md §2.12).
//!
//! * The first step (and any step after [`MpcController::reset`]) starts cold from the
//!   plan's knots; later steps start warm from the previous solution shifted by the knots
//!   elapsed (x, λ, z_L, z_U; last knot repeated).
//! * Each solve has an iteration budget (and, for real-time use, optionally a wall-clock
//!   one). A failed, stopped or unusable solve falls back to the previous solution shifted;
//!   without one, the gripper holds its measured pose with no feed-forward. Until a first
//!   solution exists, a solve stopped by its budget leaves its last iterate as the next
//!   step's warm start, so the solver keeps converging across steps instead of restarting
//!   cold. A step never returns an error and never a non-finite command.

use std::time::{Duration, Instant};

use ipopt::{
    OptionError, ProblemError, SolveControl, SolveError, SolveStats, Solver, Status, StopReason,
    WarmStart,
};

use crate::command::GripperCommand;
use crate::horizon::{worst_rows, RowViolation};
use crate::mechanics::NV;
use crate::planner::Reference;
use crate::scenario::Scenario;

use super::command::{CommandGeometry, ObjectEstimate};
use super::error::MpcError;
use super::nlp::{MpcCost, MpcNlp, SLACKS};
use super::options::{MpcOptions, Regime};
use super::parameters::{HorizonReference, MpcMeasurement, MpcParameters};
use super::shift::{empty_warm_start, shift_primal_dual};

/// How a step's solve ended.
#[derive(Clone, Debug, PartialEq)]
pub enum MpcStatus {
    /// Ipopt reached an optimum (to `tol` or the acceptable level).
    Solved(Status),
    /// Ipopt stopped without one.
    SolverFailed(Status),
    /// The iteration budget ran out (the simulated compute budget).
    IterationBudgetExceeded,
    /// The wall-clock budget ran out.
    DeadlineExceeded,
    /// A measurement field (or the time) was non-finite or out of range: no solve ran.
    InvalidMeasurement(&'static str),
    /// The problem data or options were rejected, or the solution was not finite.
    InvalidProblem(StepProblem),
}

/// What made a step's problem or solution unusable.
#[derive(Clone, Debug, PartialEq)]
pub enum StepProblem {
    /// The step's parameters were refused (the field is named).
    Parameters { field: &'static str, reason: String },
    /// Ipopt refused an option of the cold or warm regime.
    Option(OptionError),
    /// Ipopt refused the problem.
    Problem(ProblemError),
    /// The solution, or the command made from it, is not finite.
    NotFinite,
}

impl std::fmt::Display for StepProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Parameters { field, reason } => write!(f, "parameter {field}: {reason}"),
            Self::Option(e) => write!(f, "Ipopt option: {e}"),
            Self::Problem(e) => write!(f, "Ipopt: {e}"),
            Self::NotFinite => write!(f, "the solution or its command is not finite"),
        }
    }
}

impl From<MpcError> for StepProblem {
    fn from(e: MpcError) -> Self {
        match e {
            MpcError::Invalid { field, reason } => Self::Parameters { field, reason },
            MpcError::Option(e) => Self::Option(e),
            MpcError::Solver(e) => Self::Problem(e),
            other => Self::Parameters {
                field: "scenario",
                reason: other.to_string(),
            },
        }
    }
}

/// Where the step's command came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CommandSource {
    /// The first knot of this step's solution.
    Solution,
    /// The last accepted solution, shifted by this many knots.
    PreviousSolution { knots_shifted: usize },
    /// No solution yet: the measured pose, zero feed-forward.
    HoldMeasuredPose,
    /// No solution and no usable measurement: the last command's pose, zero feed-forward.
    HoldLastCommand,
    /// Nothing at all yet: the plan's pose at this time, zero feed-forward.
    HoldReferencePose,
}

/// The outcome of one MPC step.
#[derive(Clone, Debug)]
pub struct MpcStep {
    pub time_s: f64,
    /// Always finite; u within ±u_max.
    pub command: GripperCommand,
    pub status: MpcStatus,
    /// True whenever the command is not from this step's solution.
    pub fallback: bool,
    pub source: CommandSource,
    /// Whether the solve started from the shifted previous solution.
    pub warm_started: bool,
    pub iterations: usize,
    /// Wall time of the solve call (validation + Ipopt), 0 if none ran.
    pub solve_time_s: f64,
    /// Wall time of the whole step.
    pub step_time_s: f64,
    /// The objective and its parts at this step's solution.
    pub objective: Option<f64>,
    pub cost: Option<MpcCost>,
    /// The knot z_{t+1} the command was computed from (this step's or the shifted one).
    pub knot: Option<[f64; NV]>,
    /// σ_O⁺, σ_O⁻, σ_T⁺, σ_T⁻ of this step's solution (0 otherwise).
    pub slacks_rad: [f64; SLACKS],
    /// Ipopt's statistics (iterations, timings, MUMPS analyses run and reused).
    pub stats: Option<SolveStats>,
    /// After a failed or stopped solve: the rows its last iterate violates most, named
    /// ("I3 tool friction +x_T at B at knot 4"), worst first.
    pub worst_rows: Vec<RowViolation>,
}

impl MpcStep {
    /// MUMPS analyses skipped in this solve because the structure was unchanged.
    pub fn mumps_analyses_reused(&self) -> usize {
        self.stats.as_ref().map_or(0, |s| s.mumps_analyses_reused)
    }
}

/// Violated rows named in a failed step.
const WORST_ROWS: usize = 3;

/// The last accepted solution and the time of its step.
struct Trajectory {
    solution: WarmStart,
    time_s: f64,
}

/// What one solve attempt produced before the command is chosen.
struct Attempt {
    status: MpcStatus,
    warm_started: bool,
    solve_time_s: f64,
    stats: Option<SolveStats>,
    worst_rows: Vec<RowViolation>,
}

pub struct MpcController {
    options: MpcOptions,
    horizon: HorizonReference,
    geometry: CommandGeometry,
    tool_gamma_rad: f64,
    /// The nominal object, for the last-resort reference pose.
    nominal_size_m: [f64; 2],
    nominal_pivot_m: [f64; 2],
    nlp: MpcNlp,
    solver: Solver,
    parameters: MpcParameters,
    /// Buffer of the shifted warm start (allocated once).
    warm: WarmStart,
    trajectory: Option<Trajectory>,
    /// The last iterate of a solve stopped by its budget: the next warm start while there
    /// is no accepted solution.
    unfinished: Option<Trajectory>,
    last_measurement: Option<MpcMeasurement>,
    last_command: Option<GripperCommand>,
    regime: Option<Regime>,
}

impl MpcController {
    /// A controller for a validated scenario and its offline plan.
    pub fn new(
        scenario: &Scenario,
        reference: Reference,
        options: MpcOptions,
    ) -> Result<Self, MpcError> {
        let nlp = MpcNlp::new(scenario, &options)?;
        let horizon =
            HorizonReference::new(reference, scenario.task.goal_theta_o_rad, options.period_s)?;
        let mut solver = Solver::new()?;
        options.solver.apply(&mut solver)?;
        let layout = nlp.layout();
        let measurement = MpcMeasurement {
            theta_o_rad: 0.0,
            theta_t_rad: 0.0,
            theta_g_rad: 0.0,
            theta_s_rad: 0.0,
            size_m: [scenario.object.width_m, scenario.object.height_m],
            pivot_m: scenario.object.pivot_m,
            contact_offset_m: 0.0,
            object_mass_ratio: 1.0,
        };
        Ok(Self {
            geometry: CommandGeometry::new(scenario),
            tool_gamma_rad: scenario.tool.gamma_rad,
            nominal_size_m: measurement.size_m,
            nominal_pivot_m: measurement.pivot_m,
            parameters: MpcParameters {
                measurement,
                reference_theta_o_rad: vec![0.0; layout.knots],
            },
            warm: empty_warm_start(layout),
            nlp,
            solver,
            horizon,
            options,
            trajectory: None,
            unfinished: None,
            last_measurement: None,
            last_command: None,
            regime: None,
        })
    }

    pub fn options(&self) -> &MpcOptions {
        &self.options
    }
    pub fn nlp(&self) -> &MpcNlp {
        &self.nlp
    }
    /// The last accepted solution (variables in the layout of [`MpcNlp`]) and its time.
    pub fn last_solution(&self) -> Option<(&[f64], f64)> {
        self.trajectory
            .as_ref()
            .map(|t| (t.solution.x.as_slice(), t.time_s))
    }

    /// Forget the previous solution: the next step starts cold (the solver and its MUMPS
    /// analysis are kept).
    pub fn reset(&mut self) {
        self.trajectory = None;
        self.unfinished = None;
    }

    /// Scales the first-step rate bounds θ_t ± Δ of the following steps by `scale` ∈ (0, 1]
    /// (1 = the MPC's bounds); see [`MpcNlp::set_first_rate_scale`].
    pub fn set_first_rate_scale(&mut self, scale: f64) -> Result<(), MpcError> {
        self.nlp.set_first_rate_scale(scale)
    }

    /// Changes the per-step wall-clock budget (`None`: iterations only).
    pub fn set_deadline(&mut self, deadline: Option<Duration>) -> Result<(), MpcError> {
        if deadline.is_some_and(|d| d.is_zero()) {
            return Err(MpcError::invalid("deadline", "must be > 0 when set"));
        }
        self.options.deadline = deadline;
        Ok(())
    }

    /// Changes the iteration budget of warm steps (cold steps keep theirs).
    pub fn set_max_iterations(&mut self, max_iter: i32) -> Result<(), MpcError> {
        if max_iter < 1 {
            return Err(MpcError::invalid("solver.max_iter", "must be ≥ 1"));
        }
        self.options.solver.max_iter = max_iter;
        // Re-applied with the next solve's regime.
        self.regime = None;
        Ok(())
    }

    /// One MPC step at `time_s` (call once per period): solve from `measured`, return the
    /// command for the next period.
    pub fn step(&mut self, time_s: f64, measured: MpcMeasurement) -> MpcStep {
        let started = Instant::now();
        let invalid = if time_s.is_finite() {
            measured.invalid_field()
        } else {
            Some("time_s")
        };
        if let Some(field) = invalid {
            let attempt = Attempt::none(MpcStatus::InvalidMeasurement(field));
            return self.fall_back(time_s, None, attempt, started);
        }
        self.last_measurement = Some(measured);
        let mut attempt = self.solve(time_s, &measured);
        if matches!(attempt.status, MpcStatus::Solved(_)) {
            match self.accept(time_s, &measured, &attempt, started) {
                Ok(step) => return step,
                Err(status) => attempt.status = status,
            }
        }
        self.fall_back(time_s, Some(&measured), attempt, started)
    }

    /// Loads the parameters, prepares the start and runs Ipopt.
    fn solve(&mut self, time_s: f64, measured: &MpcMeasurement) -> Attempt {
        self.parameters.measurement = *measured;
        self.horizon
            .fill_theta_o(time_s, &mut self.parameters.reference_theta_o_rad);
        if let Err(e) = self.nlp.set_parameters(&self.parameters) {
            return Attempt::none(MpcStatus::InvalidProblem(e.into()));
        }
        let warm = self.prepare_warm_start(time_s);
        if !warm {
            self.prepare_cold_start(time_s, measured);
        }
        let regime = if warm { Regime::Warm } else { Regime::Cold };
        if self.regime != Some(regime) {
            if let Err(e) = self.options.solver.apply_regime(&mut self.solver, regime) {
                return Attempt::none(MpcStatus::InvalidProblem(e.into()));
            }
            self.regime = Some(regime);
        }
        let mut control = SolveControl::new();
        if let Some(deadline) = self.options.deadline {
            control = control.deadline(deadline);
        }
        if warm {
            control = control.warm_start(&self.warm);
        }
        let t0 = Instant::now();
        let result = self.solver.solve_with(&mut self.nlp, control);
        let solve_time_s = t0.elapsed().as_secs_f64();
        self.unfinished = None;
        let mut worst = Vec::new();
        let (status, stats) = match result {
            Ok(solution) => {
                let status = if self.store_solution(time_s, &solution.iterate) {
                    MpcStatus::Solved(solution.status)
                } else {
                    MpcStatus::InvalidProblem(StepProblem::NotFinite)
                };
                (status, Some(solution.stats))
            }
            Err(SolveError::Problem(e)) => {
                (MpcStatus::InvalidProblem(StepProblem::Problem(e)), None)
            }
            Err(SolveError::Failed(f)) => {
                let status = match (f.stop_reason, f.status) {
                    (Some(StopReason::Deadline), _) => MpcStatus::DeadlineExceeded,
                    (_, Status::MaximumIterationsExceeded) => MpcStatus::IterationBudgetExceeded,
                    (_, status) => MpcStatus::SolverFailed(status),
                };
                let stopped = matches!(
                    status,
                    MpcStatus::DeadlineExceeded | MpcStatus::IterationBudgetExceeded
                );
                if let Some(it) = f.last_iterate.as_ref() {
                    worst = worst_rows(self.nlp.horizon_mut(), &it.x, WORST_ROWS);
                    if stopped {
                        self.unfinished = finite_trajectory(time_s, it, self.nlp.layout());
                    }
                }
                (status, Some(f.stats))
            }
        };
        Attempt {
            status,
            warm_started: warm,
            solve_time_s,
            stats,
            worst_rows: worst,
        }
    }

    /// Knots elapsed from a solution's step to `time_s` (0 for a re-solve of the same time).
    fn knots_since(&self, solution_time_s: f64, time_s: f64) -> usize {
        let knots = ((time_s - solution_time_s) / self.options.period_s).round();
        knots.clamp(0.0, self.nlp.horizon_knots() as f64) as usize
    }

    /// Shifts the previous solution into the warm-start buffer; false if there is none to
    /// use (first step, after a reset, warm starts off, or older than the horizon).
    fn prepare_warm_start(&mut self, time_s: f64) -> bool {
        // An accepted solution first: continuing a stopped iterate was measured to converge,
        // after a state jump, to optima that the plant punishes (tests/closed_loop.rs, sensor
        // faults); before any solution, the stopped iterate beats a cold start every step.
        let latest = self.trajectory.as_ref().or(self.unfinished.as_ref());
        let Some(previous) = latest.filter(|_| self.options.warm_start) else {
            return false;
        };
        let shift = self.knots_since(previous.time_s, time_s);
        if shift >= self.nlp.horizon_knots() {
            return false;
        }
        let layout = self.nlp.layout();
        shift_primal_dual(
            &previous.solution,
            shift,
            layout,
            self.options.slack_weight,
            &mut self.warm,
        );
        let sigma = self.nlp.minimal_slacks(&self.warm.x);
        self.warm.x[NV * layout.knots..].copy_from_slice(&sigma);
        true
    }

    /// The plan's knots over the horizon, θ_G through E7 for the measured θ_S; slacks at
    /// the least values that make the elastic rows feasible.
    fn prepare_cold_start(&mut self, time_s: f64, measured: &MpcMeasurement) {
        let offset = measured.theta_s_rad + self.tool_gamma_rad;
        let knots = NV * self.nlp.horizon_knots();
        let x0 = self.nlp.initial_point_mut();
        self.horizon
            .fill_initial_knots(time_s, offset, &mut x0[..knots]);
        let sigma = self.nlp.minimal_slacks(self.nlp.initial_point_ref());
        self.nlp.initial_point_mut()[knots..].copy_from_slice(&sigma);
    }

    /// Keeps a finite solution as the next warm start and fallback; false if it is not.
    fn store_solution(&mut self, time_s: f64, it: &ipopt::Iterate) -> bool {
        if !is_finite_iterate(it) {
            return false;
        }
        let layout = self.nlp.layout();
        let trajectory = self.trajectory.get_or_insert_with(|| Trajectory {
            solution: empty_warm_start(layout),
            time_s,
        });
        trajectory.time_s = time_s;
        copy_iterate(it, &mut trajectory.solution);
        true
    }

    /// The command of a solved step, or why its solution is unusable.
    fn accept(
        &mut self,
        time_s: f64,
        measured: &MpcMeasurement,
        attempt: &Attempt,
        started: Instant,
    ) -> Result<MpcStep, MpcStatus> {
        // A `Solved` status means store_solution has just kept this step's solution.
        let Some(x) = self.trajectory.as_ref().map(|t| t.solution.x.as_slice()) else {
            return Err(MpcStatus::InvalidProblem(StepProblem::NotFinite));
        };
        let knot: [f64; NV] = x[..NV].try_into().expect("NV-sized knot");
        let Some(command) = self
            .geometry
            .knot_command(&knot, ObjectEstimate::of(measured))
        else {
            return Err(MpcStatus::InvalidProblem(StepProblem::NotFinite));
        };
        let cost = self.nlp.cost(x);
        let mut slacks_rad = [0.0; SLACKS];
        slacks_rad.copy_from_slice(&x[NV * self.nlp.horizon_knots()..]);
        self.last_command = Some(command);
        Ok(MpcStep {
            time_s,
            command,
            status: attempt.status.clone(),
            fallback: false,
            source: CommandSource::Solution,
            warm_started: attempt.warm_started,
            iterations: attempt.stats.as_ref().map_or(0, |s| s.iterations),
            solve_time_s: attempt.solve_time_s,
            step_time_s: started.elapsed().as_secs_f64(),
            objective: Some(cost.total()),
            cost: Some(cost),
            knot: Some(knot),
            slacks_rad,
            stats: attempt.stats.clone(),
            worst_rows: Vec::new(),
        })
    }

    /// The fallback command: the previous solution shifted, else hold the measured pose,
    /// else the last command's pose, else the plan's pose; zero feed-forward when holding.
    fn fall_back(
        &mut self,
        time_s: f64,
        measured: Option<&MpcMeasurement>,
        attempt: Attempt,
        started: Instant,
    ) -> MpcStep {
        let (command, source, knot) = self
            .previous_knot_command(time_s)
            .map(|(c, shift, z)| {
                (
                    c,
                    CommandSource::PreviousSolution {
                        knots_shifted: shift,
                    },
                    Some(z),
                )
            })
            .or_else(|| {
                measured
                    .and_then(|m| self.geometry.hold_measured(m))
                    .map(|c| (c, CommandSource::HoldMeasuredPose, None))
            })
            .or_else(|| {
                self.last_command.map(|c| {
                    (
                        GripperCommand::hold(c.pose),
                        CommandSource::HoldLastCommand,
                        None,
                    )
                })
            })
            .unwrap_or_else(|| {
                (
                    self.reference_hold(time_s),
                    CommandSource::HoldReferencePose,
                    None,
                )
            });
        self.last_command = Some(command);
        MpcStep {
            time_s,
            command,
            status: attempt.status,
            fallback: true,
            source,
            warm_started: attempt.warm_started,
            iterations: attempt.stats.as_ref().map_or(0, |s| s.iterations),
            solve_time_s: attempt.solve_time_s,
            step_time_s: started.elapsed().as_secs_f64(),
            objective: None,
            cost: None,
            knot,
            slacks_rad: [0.0; SLACKS],
            stats: attempt.stats,
            worst_rows: attempt.worst_rows,
        }
    }

    /// The command of the previous solution's knot for `time_s`, with the estimated object
    /// of the last usable measurement.
    fn previous_knot_command(&self, time_s: f64) -> Option<(GripperCommand, usize, [f64; NV])> {
        let (previous, m) = (self.trajectory.as_ref()?, self.last_measurement?);
        let shift = if time_s.is_finite() {
            self.knots_since(previous.time_s, time_s)
        } else {
            1
        };
        let mut shifted = [0.0; NV];
        let layout = self.nlp.layout();
        let k = shift.min(layout.knots - 1);
        shifted.copy_from_slice(&previous.solution.x[NV * k..NV * (k + 1)]);
        let command = self
            .geometry
            .knot_command(&shifted, ObjectEstimate::of(&m))?;
        Some((command, shift, shifted))
    }

    /// Hold the plan's gripper pose at `time_s` for the nominal object (finite: the plan
    /// was checked at construction and the time is clamped).
    fn reference_hold(&self, time_s: f64) -> GripperCommand {
        let z = self.horizon.knot_at(time_s);
        self.geometry
            .knot_command(
                &z,
                ObjectEstimate {
                    pivot_m: self.nominal_pivot_m,
                    size_m: self.nominal_size_m,
                    contact_offset_m: 0.0,
                },
            )
            .map_or(GripperCommand::hold([0.0; 3]), |c| {
                GripperCommand::hold(c.pose)
            })
    }
}

/// A copy of a finite iterate as a trajectory of `time_s`; `None` if any part is not finite.
fn finite_trajectory(
    time_s: f64,
    it: &ipopt::Iterate,
    layout: super::nlp::MpcLayout,
) -> Option<Trajectory> {
    if !is_finite_iterate(it) {
        return None;
    }
    let mut solution = empty_warm_start(layout);
    copy_iterate(it, &mut solution);
    Some(Trajectory { solution, time_s })
}

fn is_finite_iterate(it: &ipopt::Iterate) -> bool {
    [&it.x, &it.lambda, &it.z_l, &it.z_u]
        .iter()
        .all(|v| v.iter().all(|x| x.is_finite()))
}

fn copy_iterate(it: &ipopt::Iterate, to: &mut WarmStart) {
    to.x.copy_from_slice(&it.x);
    to.lambda.copy_from_slice(&it.lambda);
    to.z_l.copy_from_slice(&it.z_l);
    to.z_u.copy_from_slice(&it.z_u);
}

impl Attempt {
    fn none(status: MpcStatus) -> Self {
        Self {
            status,
            warm_started: false,
            solve_time_s: 0.0,
            stats: None,
            worst_rows: Vec::new(),
        }
    }
}
