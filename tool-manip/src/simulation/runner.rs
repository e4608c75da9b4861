//! One simulated trial: plant, sensors, estimator and a controller, stepped
//! together; a row per plant step and a summary.

use ipopt::StopToken;
use serde::Serialize;
use std::collections::VecDeque;
use std::fmt::Write as _;

use crate::estimator::{Estimate, EstimatorConfig, Measurement, TactileEstimator, ToolKinematics};
use crate::mechanics::{TH_G, TH_O};
use crate::planar::rotate;
use crate::planner::Plan;
use crate::plant::{
    initial_state, Body, ContactMode, ContactPair, ExternalForce, FailureKind, FailureMonitor,
    Plant, PlantConfig, PlantError, PlantState, StepReport, GRIPPER, OBJECT, TOOL,
};
use crate::scenario::Scenario;
use crate::sensors::{
    Encoder, EncoderConfig, EncoderSample, FaultConfig, FaultModel, ReadingWindow, TactileConfig,
    TactileSample, TactileSensor,
};

use super::controller::{Controller, Sensed, SolveRecord, Truth};
use super::disturbance::{Disturbance, ForcePulse, MAX_SLIP_DEG};
use super::open_loop::OpenLoopController;
use crate::planner::Reference;

/// The estimator runs at the paper's MPC rate.
pub const ESTIMATOR_PERIOD_S: f64 = 0.5;
/// Success needs |θ_O(T) − θ_O,g| below this (MODEL.md §3.6).
pub const SUCCESS_TOLERANCE_RAD: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// Longest simulated trial (an hour; P0's plan lasts 200 s). Rows are kept in memory.
pub const MAX_TRIAL_S: f64 = 3600.0;

#[derive(Clone, Debug)]
pub struct TrialConfig {
    /// The scenario the plant simulates (possibly randomised).
    pub plant_scenario: Scenario,
    pub plant: PlantConfig,
    pub encoder: EncoderConfig,
    pub tactile: TactileConfig,
    pub tactile_faults: FaultConfig,
    pub estimator: EstimatorConfig,
    pub disturbances: Vec<Disturbance>,
    pub seed: u64,
    /// Simulated time; default = the plan's duration.
    pub duration_s: Option<f64>,
    /// Keep simulating this long after the first failure (to show what the
    /// estimator does then), then stop.
    pub post_failure_s: f64,
    /// Period of the tactile estimator's updates (default [`ESTIMATOR_PERIOD_S`]).
    pub estimator_period_s: f64,
    /// When set (e.g. by SIGINT), the trial ends at its next plant step with
    /// [`TrialError::Stopped`].
    pub stop: Option<StopToken>,
    /// The estimator's θ_S: the median of the GelSlim readings of this window (s) before
    /// each sample; 0 = the newest reading (the paper). Set by the closed loop's options.
    pub tactile_window_s: f64,
    /// Hand the controller the plant's true state ([`Sensed::truth`]) of the newest plant
    /// step at least this old (s; 0 = the step it acts in, at most
    /// [`MAX_ORACLE_TRUTH_DELAY_S`]; the first until a step is that old): the oracle
    /// diagnostic, never a real controller's input. `None` (every real controller): no truth.
    pub oracle_truth_delay_s: Option<f64>,
}

/// The largest [`TrialConfig::oracle_truth_delay_s`].
pub const MAX_ORACLE_TRUTH_DELAY_S: f64 = 1.0;

impl TrialConfig {
    pub fn new(scenario: &Scenario) -> Self {
        let estimator = EstimatorConfig {
            floor_height_m: scenario.object.pivot_m[1],
            prior_size_m: [scenario.object.width_m, scenario.object.height_m],
            prior_pivot_x_m: scenario.object.pivot_m[0],
            ..EstimatorConfig::default()
        };
        Self {
            plant_scenario: scenario.clone(),
            plant: PlantConfig::default(),
            encoder: EncoderConfig::default(),
            tactile: TactileConfig::default(),
            tactile_faults: FaultConfig::default(),
            estimator,
            disturbances: Vec::new(),
            seed: 0,
            duration_s: None,
            post_failure_s: 5.0,
            estimator_period_s: ESTIMATOR_PERIOD_S,
            stop: None,
            oracle_truth_delay_s: None,
            tactile_window_s: 0.0,
        }
    }

    /// Checks everything the run would trip over, for a plan lasting `plan_duration_s`; returns
    /// the simulated duration. Called by [`run_trial`]; callers that plan first (the CLI) call
    /// it before planning, with the duration the scenario's plan will have.
    pub fn check(&self, plan_duration_s: f64) -> Result<f64, TrialError> {
        let step = self.plant.step_s;
        if !(step.is_finite() && step > 0.0) {
            return Err(invalid("plant.step_s", format!("must be > 0, got {step}")));
        }
        let duration = self.duration_s.unwrap_or(plan_duration_s);
        if !(duration >= step && duration <= MAX_TRIAL_S) {
            return Err(invalid(
                "duration_s",
                format!("{duration:?} s: must be in [{step}, {MAX_TRIAL_S}] s"),
            ));
        }
        let period = self.estimator_period_s;
        if !(period >= step && period <= MAX_TRIAL_S) {
            return Err(invalid(
                "estimator_period_s",
                format!("{period:?} s: must be in [{step}, {MAX_TRIAL_S}] s"),
            ));
        }
        let window = self.tactile_window_s;
        if !(window >= 0.0 && window <= period) {
            return Err(invalid(
                "tactile_window_s",
                format!("{window:?} s: must be in [0, estimator_period_s = {period}] s"),
            ));
        }
        if !(self.post_failure_s >= 0.0 && self.post_failure_s <= MAX_TRIAL_S) {
            return Err(invalid(
                "post_failure_s",
                format!("{} s: must be in [0, {MAX_TRIAL_S}] s", self.post_failure_s),
            ));
        }
        if let Some(delay) = self.oracle_truth_delay_s {
            if !(0.0..=MAX_ORACLE_TRUTH_DELAY_S).contains(&delay) {
                return Err(invalid(
                    "oracle_truth_delay_s",
                    format!(
                        "{delay:?} s: must be in [0, {MAX_ORACLE_TRUTH_DELAY_S}] s (oracle-sensed \
                         sets it to tactile.latency_s plus the tactile fault delay)"
                    ),
                ));
            }
        }
        for d in &self.disturbances {
            d.check_inside(duration)
                .map_err(|reason| invalid("disturbance", reason))?;
        }
        let slip_deg = self.initial_slip_rad().to_degrees();
        if !(-MAX_SLIP_DEG..=MAX_SLIP_DEG).contains(&slip_deg) {
            return Err(invalid(
                "disturbance",
                format!("the initial slips add up to {slip_deg}°, above {MAX_SLIP_DEG}°"),
            ));
        }
        Ok(duration)
    }

    fn initial_slip_rad(&self) -> f64 {
        self.disturbances
            .iter()
            .map(|d| match d {
                Disturbance::InitialSlip { theta_s0_rad } => *theta_s0_rad,
                Disturbance::Push(_) => 0.0,
            })
            .sum()
    }

    fn pulses(&self) -> impl Iterator<Item = &ForcePulse> {
        self.disturbances.iter().filter_map(|d| match d {
            Disturbance::Push(p) => Some(p),
            Disturbance::InitialSlip { .. } => None,
        })
    }
}

/// One row per plant step.
#[derive(Clone, Debug, Serialize)]
pub struct TrialRow {
    pub t_s: f64,
    pub theta_o_ref_rad: f64,
    pub theta_o_rad: f64,
    pub theta_o_est_rad: f64,
    pub theta_o_est_std_rad: f64,
    pub theta_s_rad: f64,
    pub theta_s_meas_rad: f64,
    pub theta_g_rad: f64,
    pub theta_g_ref_rad: f64,
    pub f_a_normal_n: f64,
    pub f_a_tangential_n: f64,
    pub mode_a: &'static str,
    pub f_b_normal_n: f64,
    pub f_b_tangential_n: f64,
    pub mode_b: &'static str,
    pub grasp_moment_nm: f64,
    pub grasp_slipping: bool,
    pub pivot_x_m: f64,
    pub slip_flag: bool,
    pub failure: &'static str,
    /// Controller solve made at this step (closed loop), if any.
    pub ctrl_iterations: Option<usize>,
    pub ctrl_solve_time_s: Option<f64>,
    pub ctrl_status: String,
    pub ctrl_fallback: bool,
    /// KKT factorisations of that solve handed to MUMPS (not in sim.csv).
    pub ctrl_kkt_fallbacks: usize,
    /// Poses and world-frame forces for a replay (`report::animation`): gripper S (x, y),
    /// tool tip centre c (x, y, θ_T), corner A's height.
    pub gripper_m: [f64; 2],
    pub tool_pose: [f64; 3],
    pub pivot_y_m: f64,
    /// Forces on the object at A (floor) and at B (tool), and gripper → tool at S, Σ_W (N).
    pub f_a_world_n: [f64; 2],
    pub f_b_world_n: [f64; 2],
    pub f_c_world_n: [f64; 2],
    /// The estimator's p̂_A,x and r̂_O = (ŵ, ĥ) (NaN before its first estimate).
    pub est_pivot_x_m: f64,
    pub est_size_m: [f64; 2],
    /// The tool–object contacts carrying force, by feature: `O2/T0` = object vertex 2 (B)
    /// on tool edge 0 (the tip face, the model's contact), `T0/O1` = tool vertex 0 on object
    /// edge 1 (the right face: the tip has slid off B), several joined by `+`, empty if none.
    pub tool_contact: String,
    /// B's position along the tip face from its centre, along x_T (m): the offset the
    /// estimator assumes is zero (computed from the poses, whatever the contact).
    pub b_tip_offset_m: f64,
}

/// The randomised plant of a trial: what the controller does not know.
#[derive(Clone, Debug, Serialize)]
pub struct PlantParameters {
    pub floor_mu: f64,
    pub tool_mu: f64,
    pub object_mass_kg: f64,
    pub tool_mass_kg: f64,
    pub grip_force_n: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct TrialSummary {
    pub success: bool,
    pub failure: Option<String>,
    pub failure_time_s: Option<f64>,
    pub final_theta_o_rad: f64,
    pub goal_theta_o_rad: f64,
    pub final_theta_s_rad: f64,
    /// RMS of θ̂_O − θ_O over the estimator updates before any failure.
    pub estimator_rms_error_rad: f64,
    /// Share of those updates whose 95 % band θ̂_O ± 1.96σ holds the true θ_O: about 0.95
    /// when the estimator's σ is honest (NaN without updates).
    pub estimator_band_coverage: f64,
    /// The estimator's d̂ at the end, where B touches the tip face along x_T from the
    /// contact point c (m), if it estimates it and a contact event opened it.
    pub estimator_contact_offset_m: Option<f64>,
    /// Whether the estimator's slip monitor flagged slip at any update before a failure.
    pub estimator_slip_flagged: bool,
    /// When the estimator first declared a contact event (from then on it estimates B's place
    /// on the tip face, and θ̂_O's σ includes its doubt), if it did.
    pub estimator_contact_event_s: Option<f64>,
    /// m̂_O / m_O at the end, if the controller estimates the object's mass.
    pub controller_object_mass_ratio: Option<f64>,
    pub estimator_updates: usize,
    pub plant_steps: usize,
    pub plant_solver_reduced_accuracy_steps: usize,
    /// Steps whose penetrations the plant held instead of resolving (wedged bodies).
    pub plant_penetration_held_steps: usize,
    pub simulated_s: f64,
    /// The plant's (possibly randomised) parameters.
    pub plant: PlantParameters,
}

#[derive(Clone, Debug)]
pub struct TrialResult {
    pub rows: Vec<TrialRow>,
    pub summary: TrialSummary,
}

#[derive(Debug)]
#[non_exhaustive]
pub enum TrialError {
    /// A sensor, estimator or plant configuration was refused; the cause is kept as source.
    Setup(Box<dyn std::error::Error + Send + Sync>),
    /// A disturbance spec was refused.
    Disturbance(super::disturbance::DisturbanceError),
    /// The closed loop's options or controller were refused (the field is named).
    ClosedLoop(super::closed_loop::ClosedLoopError),
    /// A value of the trial or the plan outside its limits, found before the run starts.
    Invalid { what: &'static str, reason: String },
    /// The plant's step failed (its solver); the plant's error is the source.
    Plant { time_s: f64, source: PlantError },
    /// The trial's stop token was set; it had simulated up to `time_s`.
    Stopped { time_s: f64 },
}

impl std::fmt::Display for TrialError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TrialError::Setup(m) => write!(f, "trial setup: {m}"),
            TrialError::Disturbance(e) => write!(f, "trial setup: {e}"),
            TrialError::ClosedLoop(e) => write!(f, "trial setup: {e}"),
            TrialError::Invalid { what, reason } => write!(f, "invalid {what}: {reason}"),
            TrialError::Plant { time_s, source } => {
                write!(f, "plant failed at t = {time_s:.2} s: {source}")
            }
            TrialError::Stopped { time_s } => write!(f, "stopped at t = {time_s:.2} s"),
        }
    }
}

impl std::error::Error for TrialError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            TrialError::Setup(e) => Some(e.as_ref()),
            TrialError::Disturbance(e) => Some(e),
            TrialError::ClosedLoop(e) => Some(e),
            TrialError::Plant { source, .. } => Some(source),
            _ => None,
        }
    }
}

fn invalid(what: &'static str, reason: String) -> TrialError {
    TrialError::Invalid { what, reason }
}

/// A plan the trial can follow: at least two knots, a finite positive period, finite values.
fn check_plan(plan: &Plan) -> Result<(), TrialError> {
    if plan.knots.len() < 2 {
        let reason = format!("needs at least 2 knots, has {}", plan.knots.len());
        return Err(invalid("plan", reason));
    }
    let period = plan.knot_period_s;
    if !(period.is_finite() && period > 0.0) {
        return Err(invalid(
            "plan",
            format!("knot period {period} s must be > 0"),
        ));
    }
    if plan.knots.iter().flatten().any(|v| !v.is_finite()) {
        return Err(invalid("plan", "has non-finite knot values".into()));
    }
    Ok(())
}

fn setup<E: Into<Box<dyn std::error::Error + Send + Sync>>>(e: E) -> TrialError {
    TrialError::Setup(e.into())
}

/// Four σ of one GelSlim reading, and at least two quanta: what the estimator's θ_S median
/// treats as a step rather than noise.
fn tactile_step_rad(c: &TactileConfig) -> f64 {
    (4.0 * c.std_rad).max(2.0 * c.quantum_rad)
}

/// σ of the median of the GelSlim readings of `window_s` over σ of one reading:
/// √(π / 2n) for n ≥ 2 readings (a median's large-n efficiency), 1 for the newest alone.
pub fn median_noise_factor(tactile: &TactileConfig, window_s: f64) -> f64 {
    let n = (window_s * tactile.rate_hz).floor();
    if n >= 2.0 {
        (std::f64::consts::FRAC_PI_2 / n).sqrt()
    } else {
        1.0
    }
}

/// The estimator's tool-angle σ (θ_T = θ_G + θ_S + γ_T) when θ_S is the median of the GelSlim
/// readings of `window_s`: the encoder's σ and the median's ([`median_noise_factor`]).
pub fn tool_angle_std_rad(encoder: &EncoderConfig, tactile: &TactileConfig, window_s: f64) -> f64 {
    let median = tactile.std_rad * median_noise_factor(tactile, window_s);
    encoder.angle_std_rad.hypot(median)
}

/// Latest sensor readings and the estimator, updated as the plant steps.
struct Perception {
    encoder: Encoder,
    tactile: TactileSensor,
    estimator: TactileEstimator,
    tool: ToolKinematics,
    last_encoder: Option<EncoderSample>,
    last_tactile: Option<TactileSample>,
    next_update_s: f64,
    period_s: f64,
    /// θ̂_O − θ_O and σ of θ̂_O of every update before a failure.
    errors: Vec<(f64, f64)>,
    slip_flagged: bool,
    /// GelSlim readings of the last `tactile_window_s`, for the estimator's θ_S median.
    recent_tactile: ReadingWindow,
    tactile_window_s: f64,
    /// A θ_S change the median does not average across (a slip, not noise).
    tactile_step_rad: f64,
}

impl Perception {
    fn new(c: &TrialConfig, nominal: &Scenario) -> Result<Self, TrialError> {
        let no_faults = FaultModel::new(FaultConfig::default(), c.seed ^ 0x51).map_err(setup)?;
        let faults = FaultModel::new(c.tactile_faults.clone(), c.seed ^ 0x52).map_err(setup)?;
        Ok(Self {
            encoder: Encoder::new(c.encoder.clone(), no_faults, c.seed ^ 0x53).map_err(setup)?,
            tactile: TactileSensor::new(c.tactile.clone(), faults, c.seed ^ 0x54).map_err(setup)?,
            estimator: TactileEstimator::new(c.estimator.clone()).map_err(setup)?,
            tool: ToolKinematics::from_params(&nominal.model_params()),
            last_encoder: None,
            last_tactile: None,
            next_update_s: 0.0,
            period_s: c.estimator_period_s,
            errors: Vec::new(),
            slip_flagged: false,
            recent_tactile: ReadingWindow::new(c.tactile_window_s),
            tactile_window_s: c.tactile_window_s,
            tactile_step_rad: tactile_step_rad(&c.tactile),
        })
    }

    fn observe(&mut self, time_s: f64, report: &StepReport) {
        let gripper: [f64; 3] = std::array::from_fn(|i| report.q[GRIPPER + i]);
        if let Some(s) = self.encoder.observe(time_s, gripper).pop() {
            self.last_encoder = Some(s);
        }
        // GelSlim reads the rotation relative to the imprint of the nominal
        // grasp, taken before the tool was disturbed: an initial in-grasp
        // rotation (D1) is measured, which is what lets a closed loop react.
        if let Some(s) = self
            .tactile
            .observe(time_s, report.theta_s_rad, report.grasp_wrench[2])
            .pop()
        {
            self.record_tactile(s);
        }
    }

    fn record_tactile(&mut self, s: TactileSample) {
        self.last_tactile = Some(s);
        self.recent_tactile.push(s.time_s, s.theta_s_rad);
    }

    /// The readings at t = 0 of the grasp at rest, where the robot found the contact, and
    /// the estimator's first update from them: its gauge sample (θ_O,0 = 0) is taken while
    /// the box is known to be flat, before the first command can lift it.
    fn start_at_rest(&mut self, gripper: [f64; 3], theta_s_rad: f64, true_theta_o: f64) {
        if let Some(s) = self.encoder.observe(0.0, gripper).pop() {
            self.last_encoder = Some(s);
        }
        // No grasp moment is known before the plant's first step; it only matters with a
        // compliant gel, whose offset the first step's reading then adds.
        if let Some(s) = self.tactile.observe_at_rest(0.0, theta_s_rad, 0.0) {
            self.record_tactile(s);
        }
        self.update(0.0, true_theta_o, false);
    }

    /// The estimator's θ_S at `time_s`: the newest reading, or the median of the window's.
    fn theta_s_rad(&self, time_s: f64) -> f64 {
        if self.tactile_window_s > 0.0 {
            self.recent_tactile
                .median_since_step(time_s, self.tactile_window_s, self.tactile_step_rad)
                .unwrap_or(f64::NAN)
        } else {
            self.last_tactile.map_or(f64::NAN, |t| t.theta_s_rad)
        }
    }

    /// Runs the estimator when its period is due; returns the newest estimate.
    fn update(&mut self, time_s: f64, true_theta_o: f64, failed: bool) -> Option<&Estimate> {
        if time_s + 1e-9 >= self.next_update_s {
            self.next_update_s += self.period_s;
            self.run_estimator(time_s, true_theta_o, failed);
        }
        self.estimator.estimate()
    }

    /// Feeds the newest readings to the estimator (at its period, or when the controller
    /// asks for a fresh estimate); errors are kept for the coverage until a failure.
    fn run_estimator(&mut self, time_s: f64, true_theta_o: f64, failed: bool) {
        let Some(e) = self.last_encoder else {
            return;
        };
        let m = Measurement {
            time_s,
            p_s_m: [e.pose[0], e.pose[1]],
            theta_g_rad: e.pose[2],
            theta_s_rad: self.theta_s_rad(time_s),
        };
        if let Ok(est) = self.estimator.push(&m, &self.tool) {
            if !failed {
                let error = est.theta_o_rad - true_theta_o;
                self.errors.push((error, est.theta_o_std_rad));
                self.slip_flagged |= est.slip_detected;
            }
        }
    }
}

/// Runs one open-loop trial of `plan` (planned for `nominal`) in the plant.
pub fn run_open_loop(
    nominal: &Scenario,
    plan: &Plan,
    c: &TrialConfig,
) -> Result<TrialResult, TrialError> {
    run_trial(nominal, plan, c, |s, reference, start_gripper| {
        Ok(Box::new(OpenLoopController::new(
            s,
            reference,
            start_gripper,
        )))
    })
}

/// Runs one trial of `plan` (planned for `nominal`) with the controller that
/// `make` builds from the nominal scenario, the reference and the gripper pose
/// at which the robot found the contact.
pub fn run_trial<'a>(
    nominal: &Scenario,
    plan: &Plan,
    c: &TrialConfig,
    make: impl FnOnce(&Scenario, Reference, [f64; 3]) -> Result<Box<dyn Controller + 'a>, TrialError>,
) -> Result<TrialResult, TrialError> {
    check_plan(plan)?;
    let reference = Reference::new(plan);
    let duration = c.check(reference.duration_s())?;
    let theta_s0 = c.initial_slip_rad();
    let start = initial_state(&c.plant_scenario, plan.knots[0][TH_G], theta_s0);
    let start_gripper: [f64; 3] = std::array::from_fn(|i| start.q[GRIPPER + i]);
    let mut plant = Plant::new(&c.plant_scenario, &c.plant, start).map_err(setup)?;
    let mut controller = make(nominal, reference.clone(), start_gripper)?;
    let mut perception = Perception::new(c, nominal)?;
    perception.start_at_rest(
        start_gripper,
        plant.grasp_pose()[2],
        plant.state().q[OBJECT + 2],
    );
    let mut monitor = FailureMonitor::new(plant.pivot_a_m());
    let mut truths = DelayedTruth::default();
    let steps = (duration / c.plant.step_s).round() as usize;
    let goal = nominal.task.goal_theta_o_rad;
    let mut rows = Vec::with_capacity(steps);
    let mut reduced = 0;
    let mut held = 0;
    let mut last_report = None;
    let mut failed = false;
    for k in 0..steps {
        let t = k as f64 * c.plant.step_s;
        if c.stop.as_ref().is_some_and(StopToken::is_stopped) {
            return Err(TrialError::Stopped { time_s: t });
        }
        let theta_t = plant.state().q[TOOL + 2];
        let external: Vec<ExternalForce> = c
            .pulses()
            .filter_map(|p| p.external_force(t, theta_t))
            .collect();
        let truth = c.oracle_truth_delay_s.map(|delay_s| {
            let now = truth(plant.state(), plant.pivot_a_m(), &c.plant_scenario);
            truths.observe(t, now, delay_s)
        });
        let readings = Sensed {
            estimate: None,
            encoder: perception.last_encoder,
            tactile: perception.last_tactile,
            truth,
        };
        if controller.wants_estimate(t, &readings) {
            let true_theta_o = plant.state().q[OBJECT + 2];
            perception.run_estimator(t, true_theta_o, failed);
        }
        let sensed = Sensed {
            estimate: perception.estimator.estimate(),
            ..readings
        };
        let command = controller.command(t, &sensed);
        let solve = controller.last_solve();
        let report = plant
            .step(&command, &external)
            .map_err(|source| TrialError::Plant { time_s: t, source })?;
        reduced += report.solver_reduced_accuracy as usize;
        held += report.penetration_held as usize;
        let t_end = report.time_s;
        let failure = monitor.observe(&report, reference.theta_o_rad(t_end), goal);
        failed |= failure.is_some();
        perception.observe(t_end, &report);
        let true_theta_o = report.q[OBJECT + 2];
        let estimate = perception.update(t_end, true_theta_o, failed).cloned();
        let mut r = row(
            &report,
            &c.plant_scenario,
            &reference,
            estimate.as_ref(),
            perception.last_tactile,
            failure.map(|f| f.kind),
        );
        record_solve(&mut r, solve);
        rows.push(r);
        last_report = Some(report);
        if failure.is_some_and(|f| t_end >= f.time_s + c.post_failure_s) {
            break;
        }
    }
    let last = last_report.ok_or_else(|| setup("the trial has no steps"))?;
    let mut summary = summarise(&last, &monitor, &perception, goal, rows.len(), reduced);
    summary.controller_object_mass_ratio = controller.object_mass_ratio();
    summary.plant_penetration_held_steps = held;
    summary.plant = PlantParameters {
        floor_mu: c.plant_scenario.floor.mu,
        tool_mu: c.plant_scenario.tool.mu,
        object_mass_kg: c.plant_scenario.object.mass_kg,
        tool_mass_kg: c.plant_scenario.tool.mass_kg,
        grip_force_n: c.plant.grip_force_n,
    };
    Ok(TrialResult { rows, summary })
}

fn mode_name(mode: ContactMode) -> &'static str {
    match mode {
        ContactMode::Stick => "stick",
        ContactMode::Slip => "slip",
        ContactMode::Separated => "separated",
    }
}

/// Sums of normal and tangential force and the dominant mode over contacts matching `pick`.
fn contact_sum(
    report: &StepReport,
    pick: impl Fn(&ContactPair) -> bool,
) -> (f64, f64, &'static str) {
    let mut n = 0.0;
    let mut t = 0.0;
    let mut mode = ContactMode::Separated;
    for c in report.contacts.iter().filter(|c| pick(&c.pair)) {
        n += c.normal_force_n;
        t += c.tangential_force_n;
        if c.mode == ContactMode::Slip
            || (c.mode == ContactMode::Stick && mode == ContactMode::Separated)
        {
            mode = c.mode;
        }
    }
    (n, t, mode_name(mode))
}

fn failure_name(kind: FailureKind) -> &'static str {
    match kind {
        FailureKind::ContactLost => "contact lost",
        FailureKind::ObjectFallen => "object fallen",
        FailureKind::PivotSlipped => "pivot slipped",
    }
}

fn record_solve(row: &mut TrialRow, solve: Option<SolveRecord>) {
    if let Some(s) = solve {
        row.ctrl_iterations = Some(s.iterations);
        row.ctrl_solve_time_s = Some(s.solve_time_s);
        row.ctrl_status = s.status;
        row.ctrl_fallback = s.fallback;
        row.ctrl_kkt_fallbacks = s.kkt_fallbacks;
    }
}

fn row(
    report: &StepReport,
    plant_scenario: &Scenario,
    reference: &Reference,
    estimate: Option<&Estimate>,
    tactile: Option<TactileSample>,
    failure: Option<FailureKind>,
) -> TrialRow {
    let z_ref = reference.at(report.time_s);
    let (fa_n, fa_t, mode_a) =
        contact_sum(report, |p| matches!(p, ContactPair::FloorObject { .. }));
    let (fb_n, fb_t, mode_b) = contact_sum(report, ContactPair::is_tool_object);
    TrialRow {
        t_s: report.time_s,
        theta_o_ref_rad: z_ref[TH_O],
        theta_o_rad: report.q[OBJECT + 2],
        theta_o_est_rad: estimate.map_or(f64::NAN, |e| e.theta_o_rad),
        theta_o_est_std_rad: estimate.map_or(f64::NAN, |e| e.theta_o_std_rad),
        theta_s_rad: report.theta_s_rad,
        theta_s_meas_rad: tactile.map_or(f64::NAN, |s| s.theta_s_rad),
        theta_g_rad: report.q[GRIPPER + 2],
        theta_g_ref_rad: z_ref[TH_G],
        f_a_normal_n: fa_n,
        f_a_tangential_n: fa_t,
        mode_a,
        f_b_normal_n: fb_n,
        f_b_tangential_n: fb_t,
        mode_b,
        grasp_moment_nm: report.grasp_wrench[2],
        grasp_slipping: report.grasp_slipping,
        pivot_x_m: report.pivot_a_m[0],
        slip_flag: estimate.is_some_and(|e| e.slip_detected),
        failure: failure.map_or("", failure_name),
        ctrl_iterations: None,
        ctrl_solve_time_s: None,
        ctrl_status: String::new(),
        ctrl_fallback: false,
        ctrl_kkt_fallbacks: 0,
        gripper_m: [report.q[GRIPPER], report.q[GRIPPER + 1]],
        tool_pose: [report.q[TOOL], report.q[TOOL + 1], report.q[TOOL + 2]],
        pivot_y_m: report.pivot_a_m[1],
        f_a_world_n: world_force_on_object(report, |p| {
            matches!(p, ContactPair::FloorObject { .. })
        }),
        f_b_world_n: world_force_on_object(report, ContactPair::is_tool_object),
        f_c_world_n: rotate(
            report.q[GRIPPER + 2],
            [report.grasp_wrench[0], report.grasp_wrench[1]],
        ),
        est_pivot_x_m: estimate.map_or(f64::NAN, |e| e.pivot_m[0]),
        est_size_m: estimate.map_or([f64::NAN; 2], |e| e.size_m),
        tool_contact: tool_contact_features(report),
        b_tip_offset_m: b_tip_offset_m(&report.q, plant_scenario),
    }
}

/// The plant's true states by step time, for an oracle that sees them late.
#[derive(Default)]
struct DelayedTruth {
    steps: VecDeque<(f64, Truth)>,
}

impl DelayedTruth {
    /// Records the truth of the step at `time_s` and returns the newest one at least
    /// `delay_s` old (the first if none is that old); drops the older ones.
    fn observe(&mut self, time_s: f64, truth: Truth, delay_s: f64) -> Truth {
        self.steps.push_back((time_s, truth));
        let seen_s = time_s - delay_s + 1e-9;
        while self.steps.get(1).is_some_and(|&(t, _)| t <= seen_s) {
            self.steps.pop_front();
        }
        self.steps.front().map_or(truth, |&(_, t)| t)
    }
}

fn truth(state: &PlantState, pivot_m: [f64; 2], plant_scenario: &Scenario) -> Truth {
    let [_, _, theta_g] = state.gripper();
    let [_, _, theta_t] = state.tool();
    Truth {
        contact_offset_m: b_tip_offset_m(&state.q, plant_scenario),
        object_mass_kg: plant_scenario.object.mass_kg,
        theta_o_rad: state.object()[2],
        pivot_m,
        size_m: [
            plant_scenario.object.width_m,
            plant_scenario.object.height_m,
        ],
        theta_g_rad: theta_g,
        theta_s_rad: theta_t - theta_g - plant_scenario.tool.gamma_rad,
    }
}

/// The force-carrying tool–object contacts as `O2/T0`-style features (see [`TrialRow`]).
fn tool_contact_features(report: &StepReport) -> String {
    let mut out = String::new();
    for c in report.contacts.iter().filter(|c| c.normal_force_n > 0.0) {
        if let ContactPair::ToolObject {
            vertex_body,
            vertex,
            edge,
        } = c.pair
        {
            let (v, e) = match vertex_body {
                Body::Tool => ('T', 'O'),
                Body::Object => ('O', 'T'),
            };
            if !out.is_empty() {
                out.push('+');
            }
            let _ = write!(out, "{v}{vertex}/{e}{edge}");
        }
    }
    out
}

/// x_T of B in the tip frame Σ_T (origin at the tip centre).
fn b_tip_offset_m(q: &[f64; crate::plant::NQ], plant_scenario: &Scenario) -> f64 {
    let o = &plant_scenario.object;
    let [x_a, y_a, theta_o] = [q[OBJECT], q[OBJECT + 1], q[OBJECT + 2]];
    let b = rotate(theta_o, [o.width_m, o.height_m]);
    let [x_c, y_c, theta_t] = [q[TOOL], q[TOOL + 1], q[TOOL + 2]];
    rotate(-theta_t, [x_a + b[0] - x_c, y_a + b[1] - y_c])[0]
}

/// Σ_W force on the object over the contacts matching `pick`: a contact reports the force on
/// its vertex body, so a tool vertex on an object edge counts with the opposite sign.
fn world_force_on_object(report: &StepReport, pick: impl Fn(&ContactPair) -> bool) -> [f64; 2] {
    let mut sum = [0.0; 2];
    for c in report.contacts.iter().filter(|c| pick(&c.pair)) {
        let sign = match c.pair {
            ContactPair::ToolObject {
                vertex_body: Body::Tool,
                ..
            } => -1.0,
            _ => 1.0,
        };
        let f = c.force_world_n();
        sum[0] += sign * f[0];
        sum[1] += sign * f[1];
    }
    sum
}

fn summarise(
    last: &StepReport,
    monitor: &FailureMonitor,
    perception: &Perception,
    goal: f64,
    steps: usize,
    reduced: usize,
) -> TrialSummary {
    let final_theta_o = last.q[OBJECT + 2];
    let failure = monitor.failure();
    let errors = &perception.errors;
    let count = errors.len() as f64;
    let rms = (errors.iter().map(|(e, _)| e * e).sum::<f64>() / count).sqrt();
    let covered = errors
        .iter()
        .filter(|(e, std)| e.abs() <= 1.96 * std)
        .count();
    let coverage = covered as f64 / count;
    TrialSummary {
        success: failure.is_none() && (final_theta_o - goal).abs() < SUCCESS_TOLERANCE_RAD,
        failure: failure.map(|f| failure_name(f.kind).to_owned()),
        failure_time_s: failure.map(|f| f.time_s),
        final_theta_o_rad: final_theta_o,
        goal_theta_o_rad: goal,
        final_theta_s_rad: last.theta_s_rad,
        estimator_rms_error_rad: rms,
        estimator_band_coverage: coverage,
        estimator_slip_flagged: perception.slip_flagged,
        estimator_contact_event_s: perception
            .estimator
            .estimate()
            .and_then(|e| e.contact_event_s),
        estimator_contact_offset_m: perception
            .estimator
            .estimate()
            .filter(|e| e.contact_event_s.is_some())
            .filter(|_| perception.estimator.config().estimate_contact_offset)
            .map(|e| e.contact_offset_m),
        controller_object_mass_ratio: None,
        estimator_updates: errors.len(),
        plant_steps: steps,
        plant_solver_reduced_accuracy_steps: reduced,
        plant_penetration_held_steps: 0,
        simulated_s: last.time_s,
        plant: PlantParameters {
            floor_mu: f64::NAN,
            tool_mu: f64::NAN,
            object_mass_kg: f64::NAN,
            tool_mass_kg: f64::NAN,
            grip_force_n: f64::NAN,
        },
    }
}
