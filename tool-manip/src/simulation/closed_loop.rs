//! The paper's closed loop (MODEL.md §2.12): every MPC period the tactile
//! estimate, the encoders and the GelSlim reading form the measured state,
//! the MPC re-plans from it, and its first knot is commanded until the next
//! period. Before the first estimate exists the plan's own command is used.
//!
//! [`ClosedLoopOptions`] adds robustifications that are not in the paper (MODEL.md §4 items
//! 4 and 10), all off by default: the MPC's friction margin at B and grasp-moment bound
//! ([`MpcOptions::friction_margin`], [`MpcOptions::moment_max_nm`]), its rate
//! ([`MpcOptions::period_s`]), and a tactile-transient gate ([`TransientGate`]).

use std::collections::VecDeque;

use crate::mechanics::{NV, TH_G, TH_T};
use crate::mpc::{
    CommandGeometry, MpcController, MpcError, MpcMeasurement, MpcOptions, MpcStatus, ObjectEstimate,
};
use crate::planar;
use crate::plant::{GripperCommand, PlantConfig};
use crate::scenario::{ObjectSection, Scenario};

use super::controller::{Controller, Sensed, SolveRecord};
use super::geometry_trust::GeometryTrust;
use super::open_loop::OpenLoopController;
use super::runner::ESTIMATOR_PERIOD_S;
use super::slip_trigger::SlipTrigger;
use super::weight_estimate::{WeightEstimator, WeightSample};
use crate::planner::Reference;
use crate::sensors::{EncoderSample, FaultConfig, ReadingWindow, TactileConfig, TactileSample};

/// Why closed-loop options or a controller were refused; names the field.
#[derive(Debug)]
pub enum ClosedLoopError {
    /// A closed-loop option (or a transient-gate field) is out of range.
    Invalid { field: &'static str, reason: String },
    /// The MPC's options, or building it, failed.
    Mpc(MpcError),
}

impl std::fmt::Display for ClosedLoopError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Invalid { field, reason } => {
                write!(f, "invalid closed-loop option {field}: {reason}")
            }
            Self::Mpc(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for ClosedLoopError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Mpc(e) => Some(e),
            Self::Invalid { .. } => None,
        }
    }
}

impl From<MpcError> for ClosedLoopError {
    fn from(e: MpcError) -> Self {
        Self::Mpc(e)
    }
}

/// Gating of MPC updates on a tactile transient: while the GelSlim's θ_S changes fast
/// (an in-grasp slip in progress, e.g. during a knock) the controller keeps its last
/// command instead of re-planning from a state that is still moving and that the
/// estimator mis-reads; once θ_S has settled it re-plans at once (event-triggered) and
/// moves slowly for a few steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransientGate {
    /// A change of θ_S (median of the last 0.1 s against the median 0.1 s ending
    /// `window_s` earlier) above this is a transient (rad).
    pub threshold_rad: f64,
    /// The span over which the change is measured (s).
    pub window_s: f64,
    /// No MPC update until θ_S has been quiet for this long (s).
    pub settle_s: f64,
    /// Re-plan as soon as the transient has settled instead of at the next period.
    pub replan_on_settle: bool,
    /// The first `slow_steps` MPC steps after a transient scale the first-step rate bounds
    /// θ_t ± Δ by this ∈ (0, 1], and the commanded tool rotation is clamped to it (the
    /// first rate rows are elastic, so their bounds alone are soft).
    pub slow_rate_scale: f64,
    pub slow_steps: usize,
    /// While gated, press the held gripper pose this far along the tool axis towards the
    /// tip (m, ≥ 0; 0 = just hold): a reflex that keeps the tip on B while the tool is
    /// being knocked.
    pub press_m: f64,
}

impl Default for TransientGate {
    fn default() -> Self {
        Self {
            threshold_rad: 0.75f64.to_radians(),
            window_s: 0.2,
            settle_s: 0.3,
            replan_on_settle: true,
            slow_rate_scale: 1.0,
            slow_steps: 0,
            press_m: 0.0,
        }
    }
}

impl TransientGate {
    /// Range checks; the error names the field.
    pub fn validate(&self) -> Result<(), ClosedLoopError> {
        let bad =
            |field: &'static str, why: String| Err(ClosedLoopError::Invalid { field, reason: why });
        if !(self.threshold_rad.is_finite() && self.threshold_rad > 0.0) {
            return bad(
                "transient_gate.threshold_rad",
                format!("{} must be > 0", self.threshold_rad),
            );
        }
        // Past 10 s a window or settling time would hold the gate for most of a trial.
        if !(self.window_s.is_finite() && (0.1..=10.0).contains(&self.window_s)) {
            return bad(
                "transient_gate.window_s",
                format!("{} must be in [0.1, 10] s", self.window_s),
            );
        }
        if !(self.settle_s.is_finite() && (0.0..=10.0).contains(&self.settle_s)) {
            return bad(
                "transient_gate.settle_s",
                format!("{} must be in [0, 10] s", self.settle_s),
            );
        }
        let r = self.slow_rate_scale;
        if !(r.is_finite() && r > 0.0 && r <= 1.0) {
            return bad(
                "transient_gate.slow_rate_scale",
                format!("{r} must be in (0, 1]"),
            );
        }
        if !(self.press_m.is_finite() && (0.0..=0.02).contains(&self.press_m)) {
            return bad(
                "transient_gate.press_m",
                format!("{} must be in [0, 0.02] m", self.press_m),
            );
        }
        Ok(())
    }
}

/// Settings of the closed loop. The default is the paper's controller: the MPC's defaults
/// (2 Hz, no margins) and no gate.
#[derive(Clone, Debug, PartialEq)]
pub struct ClosedLoopOptions {
    pub mpc: MpcOptions,
    pub transient_gate: Option<TransientGate>,
    /// Period of the tactile estimator in the trial (s); the paper's (and the default) is
    /// the 2 Hz MPC rate. A faster MPC wants estimates as often as it re-plans.
    pub estimator_period_s: f64,
    /// The oracle diagnostic (never a real controller): the MPC is fed the plant's true
    /// state ([`super::Sensed::truth`]; the trial sets `TrialConfig::oracle_truth_delay_s`) instead
    /// of the estimate and the sensors, and re-plans at once (at the next plant step)
    /// whenever that state has moved 0.1° since the last solve (`ORACLE_REPLAN_RAD`), besides
    /// its period. What better sensing and a faster reaction buy this MPC (not a bound:
    /// docs/oracle-replay.md).
    /// (Interpolating the first interval as well was tried: with re-plans every 0.25 s it
    /// lets the feed-forward force run the box ahead of the plan and lose it.)
    /// `None`: a real controller (the default).
    pub oracle: Option<OracleFeed>,
    /// Re-plan at the next plant step when the GelSlim's θ_S moves away from the last
    /// solve's ([`SlipTrigger`]), besides the period.
    pub slip_trigger: Option<SlipTrigger>,
    /// Modelled solve latency: a solve's command takes effect this many plant steps after
    /// the sample it was solved from (0 = in the step that starts at the sample, the
    /// default; at most [`MAX_COMMAND_DELAY_STEPS`]). Until then the previous command holds.
    pub command_delay_steps: usize,
    /// After a contact event the estimator estimates where B touches the tip face
    /// ([`crate::estimator::EstimatorConfig::estimate_contact_offset`]) and the MPC plans
    /// with it (knot rows and command; sets [`MpcOptions::contact_offset`]). Off (the
    /// default, and `recommended()`): B stays at the contact point c, as in the paper; on
    /// Table II's seeds 0-9 it won no trial, lost one and lowered the band coverage
    /// (docs/table2.md).
    pub contact_offset: bool,
    /// Offset-free action on the object's weight: the controller estimates m̂_O / m_O from
    /// the stiffness force that holds the lifted box ([`WeightEstimator`]) and the MPC plans
    /// with that mass. Off in the paper's loop, on in `recommended()`: on Table II's seeds
    /// 0-9 it won one trial and changed no coverage by more than 0.01 there, and it tracks
    /// boxes of 0.5× and 1.5× the model's mass (docs/table2.md).
    pub weight_estimate: bool,
    /// The estimator's θ_S at each sample: the median of the GelSlim readings of this many
    /// seconds before it, cut at a step ([`crate::sensors::ReadingWindow::median_since_step`]),
    /// with the estimator's tool-angle σ lowered to match; 0 = the newest reading alone (the
    /// paper, MODEL.md §2.11). At most [`MAX_TACTILE_WINDOW_S`].
    pub estimator_tactile_window_s: f64,
    /// Plan with the scenario's box size and pivot until the estimator has pinned them
    /// ([`GeometryTrust`]); `None` (the paper): with the estimate from the first sample on.
    pub geometry_trust: Option<GeometryTrust>,
}

/// What the oracle diagnostic ([`ClosedLoopOptions::oracle`]) is fed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OracleFeed {
    /// The plant's true state at the sample: what perfect, instant sensing buys this MPC.
    Instant,
    /// What the robot cannot sense (θ_O, A, the box's size, where B touches the tip face,
    /// the box's mass) true but from the newest plant step at least the GelSlim's latency
    /// old ([`Self::truth_delay_s`]; the previous step at 33 ms and 20 Hz), and θ_S and θ_G
    /// as the closed loop's MPC reads them (the encoders; the median of the GelSlim's
    /// readings since the last period or slip). Re-plans when that θ_O moves 0.1°, and on
    /// the slip trigger: what a perfect estimator behind these sensors buys this MPC.
    SensorLimited,
}

impl OracleFeed {
    /// How old the truth handed to the oracle is: the GelSlim's latency, faults included,
    /// for [`Self::SensorLimited`] (`TrialConfig::oracle_truth_delay_s`).
    pub fn truth_delay_s(self, tactile: &TactileConfig, faults: &FaultConfig) -> f64 {
        match self {
            Self::Instant => 0.0,
            Self::SensorLimited => tactile.latency_s + faults.extra_delay_s,
        }
    }
}

/// The largest [`ClosedLoopOptions::estimator_tactile_window_s`]: one estimator period.
pub const MAX_TACTILE_WINDOW_S: f64 = ESTIMATOR_PERIOD_S;

/// The recommended closed loop's [`ClosedLoopOptions::estimator_tactile_window_s`]: about
/// seven 30 Hz readings, which halve the tactile noise of a sample, at 0.12 s of lag.
pub const RECOMMENDED_TACTILE_WINDOW_S: f64 = 0.25;

/// The largest [`ClosedLoopOptions::command_delay_steps`]: half a second at the 20 Hz plant.
pub const MAX_COMMAND_DELAY_STEPS: usize = 10;

/// The oracle re-plans once θ_O (or, fed the true one, θ_S) has moved this much since its
/// last solve.
pub const ORACLE_REPLAN_RAD: f64 = 0.1 * std::f64::consts::PI / 180.0;

impl Default for ClosedLoopOptions {
    fn default() -> Self {
        Self {
            mpc: MpcOptions::default(),
            transient_gate: None,
            estimator_period_s: ESTIMATOR_PERIOD_S,
            oracle: None,
            slip_trigger: None,
            command_delay_steps: 0,
            contact_offset: false,
            weight_estimate: false,
            estimator_tactile_window_s: 0.0,
            geometry_trust: None,
        }
    }
}

impl ClosedLoopOptions {
    /// The paper's closed loop, unchanged (`--controller paper`): the same as `default()`.
    pub fn paper() -> Self {
        Self::default()
    }

    /// This project's closed loop (`--controller closed-loop`, the CLI's default closed
    /// loop): the MPC may use a bounded grasp moment |m_G| ≤ ½ m_max (MODEL.md §2.13's
    /// suggested margin; m_max = 2 μ_C F_N r̄ of the nominal grasp, 0.089 N·m for P0) on the
    /// knots before the balance angle, and almost none (|m_G| ≤ 0.002 N·m) past it, where
    /// the tool holds the box back and a moment budget there lowers the normal force at B;
    /// and a tactile slip trigger ([`SlipTrigger::default`]: θ_S moving 0.6° from the last
    /// solve's re-plans at the next plant step with a fresh estimate), which saves the
    /// late pushes that the 2 Hz loop answers too late. The estimator's θ_S is the median
    /// of 0.25 s of GelSlim readings ([`RECOMMENDED_TACTILE_WINDOW_S`]), and the MPC plans
    /// with the scenario's box and pivot until the estimator has pinned the pivot
    /// ([`GeometryTrust::RECOMMENDED`]); the MPC plans with the object's mass estimated
    /// from the holding force ([`Self::weight_estimate`]). Everything else as the paper; the
    /// offline plan is unchanged. Chosen from the screens in docs/table2.md.
    pub fn recommended() -> Self {
        let grasp = crate::plant::PlantConfig::default();
        let m_max = 2.0 * grasp.grasp_mu * grasp.grip_force_n * grasp.pad_mean_radius_m;
        Self {
            mpc: MpcOptions {
                moment_max_nm: Some(RECOMMENDED_MOMENT_FRACTION * m_max),
                restoring_moment_max_nm: Some(RECOMMENDED_RESTORING_MOMENT_NM),
                ..MpcOptions::default()
            },
            slip_trigger: Some(SlipTrigger::default()),
            estimator_tactile_window_s: RECOMMENDED_TACTILE_WINDOW_S,
            geometry_trust: Some(GeometryTrust::RECOMMENDED),
            weight_estimate: true,
            ..Self::default()
        }
    }

    /// A one-line description of what differs from the paper's closed loop.
    pub fn describe(&self) -> String {
        let m = &self.mpc;
        let mut parts = vec![format!(
            "MPC every {:.2} s, N = {} ({:.0} s lookahead)",
            m.period_s,
            m.horizon_knots,
            m.period_s * m.horizon_knots as f64
        )];
        if m.friction_margin > 0.0 {
            parts.push(format!("friction margin Δμ = {}", m.friction_margin));
        }
        if let Some(b) = m.moment_max_nm {
            parts.push(format!("MPC grasp moment bound {b} N·m"));
        }
        if let Some(b) = m.restoring_moment_max_nm {
            parts.push(format!("{b} N·m past the balance angle"));
        }
        if let Some(g) = &self.transient_gate {
            parts.push(format!(
                "transient gate {:.2}° / {:.2} s, settle {:.2} s{}{}",
                g.threshold_rad.to_degrees(),
                g.window_s,
                g.settle_s,
                if g.replan_on_settle {
                    ", re-plan on settle"
                } else {
                    ""
                },
                if g.slow_steps > 0 {
                    format!(
                        ", then {} steps at {}× rate",
                        g.slow_steps, g.slow_rate_scale
                    )
                } else {
                    String::new()
                }
            ));
            if g.press_m > 0.0 {
                parts.push(format!("press {} mm while gated", g.press_m * 1e3));
            }
        }
        match self.oracle {
            Some(OracleFeed::Instant) => {
                parts.push("oracle: the true state, re-planned on every change".to_owned())
            }
            Some(OracleFeed::SensorLimited) => parts.push(
                "oracle: the true state at the GelSlim's latency, θ_S and θ_G as sensed, \
                 re-planned on every change"
                    .to_owned(),
            ),
            None => {}
        }
        if let Some(t) = &self.slip_trigger {
            parts.push(t.describe());
        }
        if self.contact_offset {
            parts.push("B's place on the tip face estimated after a contact event".to_owned());
        }
        if self.weight_estimate {
            parts.push("the object's mass estimated from the holding force".to_owned());
        }
        if let Some(t) = &self.geometry_trust {
            parts.push(format!(
                "the scenario's box and pivot planned with until σ(p̂_A,x) < {:.0} mm, the estimate's below {:.0} mm",
                t.nominal_above_std_m * 1e3,
                t.estimate_below_std_m * 1e3
            ));
        }
        if self.estimator_tactile_window_s > 0.0 {
            parts.push(format!(
                "estimator θ_S the median of {:.2} s of GelSlim readings",
                self.estimator_tactile_window_s
            ));
        }
        if self.command_delay_steps > 0 {
            parts.push(format!(
                "commands take effect {} plant steps after their sample",
                self.command_delay_steps
            ));
        }
        parts.push(format!(
            "estimator every {:.2} s; solve budget {} iterations ({} cold){}",
            self.estimator_period_s,
            m.solver.max_iter,
            m.solver.cold_max_iter,
            m.deadline.map_or(String::new(), |d| format!(
                ", {} ms wall clock",
                d.as_millis()
            ))
        ));
        parts.join("; ")
    }

    /// Range checks of every part; the error names the field.
    pub fn validate(&self) -> Result<(), ClosedLoopError> {
        self.mpc.validate()?;
        if let Some(g) = &self.transient_gate {
            g.validate()?;
        }
        if let Some(t) = &self.slip_trigger {
            t.validate()?;
        }
        if self.command_delay_steps > MAX_COMMAND_DELAY_STEPS {
            return Err(ClosedLoopError::Invalid {
                field: "command_delay_steps",
                reason: format!(
                    "{} must be at most {MAX_COMMAND_DELAY_STEPS} plant steps",
                    self.command_delay_steps
                ),
            });
        }
        if let Some(t) = &self.geometry_trust {
            t.validate()
                .map_err(|(field, reason)| ClosedLoopError::Invalid { field, reason })?;
        }
        let w = self.estimator_tactile_window_s;
        if !(w.is_finite() && (0.0..=MAX_TACTILE_WINDOW_S).contains(&w)) {
            return Err(ClosedLoopError::Invalid {
                field: "estimator_tactile_window_s",
                reason: format!("{w} s must be in [0, {MAX_TACTILE_WINDOW_S}] s"),
            });
        }
        let p = self.estimator_period_s;
        let rates = &crate::mpc::CLOSED_LOOP_RATE_HZ;
        if !(p.is_finite() && p >= 0.05 && rates.contains(&(1.0 / p))) {
            return Err(ClosedLoopError::Invalid {
                field: "estimator_period_s",
                reason: format!(
                    "{p} s must be ≥ 0.05 s (the plant step) and the rate in [{}, {}] Hz",
                    rates.start(),
                    rates.end()
                ),
            });
        }
        Ok(())
    }
}

/// The recommended closed loop's MPC grasp-moment bound past the balance angle (N·m).
pub const RECOMMENDED_RESTORING_MOMENT_NM: f64 = 0.002;

/// The recommended closed loop's MPC grasp-moment bound as a fraction of the nominal m_max.
pub const RECOMMENDED_MOMENT_FRACTION: f64 = 0.5;

/// The least wall-clock budget of the first, cold MPC solve (when a deadline is set).
pub const FIRST_SOLVE_BUDGET: std::time::Duration = std::time::Duration::from_millis(400);

pub struct ClosedLoopController {
    mpc: MpcController,
    gate: Option<TransientGate>,
    /// Time of the last step at which θ_S was changing fast.
    last_transient_s: Option<f64>,
    /// A transient has been seen and no MPC update has followed it yet.
    replan_pending: bool,
    /// MPC steps still to run with the slowed first move.
    slow_left: usize,
    /// MPC updates are held back by the gate at the current step.
    gating: bool,
    geometry: CommandGeometry,
    /// Δ_T of the MPC per knot.
    rate_t_rad: f64,
    /// The per-solve budget after the first solve; the first (cold) one gets at least
    /// [`FIRST_SOLVE_BUDGET`], as the robot waits for it before it moves.
    steady_deadline: Option<std::time::Duration>,
    start: OpenLoopController,
    period_s: f64,
    next_solve_s: f64,
    tool_gamma_rad: f64,
    /// [`ClosedLoopOptions::contact_offset`].
    contact_offset: bool,
    /// [`ClosedLoopOptions::geometry_trust`] and the scenario's object it falls back to.
    geometry_trust: Option<(GeometryTrust, ObjectSection)>,
    /// Half the tip face's width: |d̂| beyond it would put B off the face.
    tip_half_width_m: f64,
    /// [`ClosedLoopOptions::weight_estimate`]'s estimator.
    weight: Option<WeightEstimator>,
    /// The command returned at the last call: the one the current encoder reading settled
    /// under (the plant is quasi-static).
    in_effect: Option<GripperCommand>,
    /// The plan, for the weight estimate's stuck-box test.
    reference: Reference,
    /// Recent finite GelSlim readings (capture times and values): the MPC gets
    /// their median, so a spike or a NaN sample never reaches it. Kept for the longer of
    /// a period and the transient gate's and the trigger's windows.
    tactile: ReadingWindow,
    held: Option<GripperCommand>,
    /// Solved commands not yet in effect: (the `command` call that applies it, command).
    delayed: VecDeque<(u64, GripperCommand)>,
    /// `command` calls so far (one per plant step).
    calls: u64,
    command_delay_steps: usize,
    last: Option<SolveRecord>,
    /// The measurement of the oracle's last solve.
    oracle_last_solve: Option<MpcMeasurement>,
    oracle: Option<OracleFeed>,
    trigger: Option<SlipTrigger>,
    /// The trigger has fired and the re-plan is still to be made.
    trigger_pending: bool,
    /// Time and θ_S of the last MPC solve.
    last_solve: Option<(f64, f64)>,
    /// The last solve's measured θ_O was past the balance angle atan(ŵ/ĥ).
    past_balance: bool,
    /// The last solve's measured tool angle θ_T (its y_T points from the tip face into
    /// the box).
    solved_tool_angle_rad: f64,
    /// Encoder positions (time, x, y) of the last window, for the trigger.
    encoder: VecDeque<(f64, f64, f64)>,
    /// θ_S medians use no reading captured before this (the last trigger's window), so a
    /// re-plan after a slip sees the new θ_S, not a period's mix of old and new.
    theta_s_since_s: f64,
}

impl ClosedLoopController {
    pub fn new(
        scenario: &Scenario,
        reference: Reference,
        start_gripper_pose: [f64; 3],
        options: MpcOptions,
    ) -> Result<Self, ClosedLoopError> {
        Self::with_options(
            scenario,
            reference,
            start_gripper_pose,
            ClosedLoopOptions {
                mpc: options,
                ..ClosedLoopOptions::default()
            },
        )
    }

    /// The closed loop with robustification options (validated; the error names the field).
    pub fn with_options(
        scenario: &Scenario,
        reference: Reference,
        start_gripper_pose: [f64; 3],
        options: ClosedLoopOptions,
    ) -> Result<Self, ClosedLoopError> {
        options.validate()?;
        let period_s = options.mpc.period_s;
        let gate = options.transient_gate;
        let history_s = gate.map_or(period_s, |g| period_s.max(g.window_s + 0.15));
        let history_s = options
            .slip_trigger
            .map_or(history_s, |t| history_s.max(t.window_s));
        let steady = options.mpc.deadline;
        let mpc_options = MpcOptions {
            contact_offset: options.mpc.contact_offset || options.contact_offset,
            ..options.mpc.clone()
        };
        let mut mpc = MpcController::new(scenario, reference.clone(), mpc_options)?;
        let steady_deadline = steady.filter(|&d| d < FIRST_SOLVE_BUDGET);
        if steady_deadline.is_some() {
            mpc.set_deadline(Some(FIRST_SOLVE_BUDGET))?;
        }
        Ok(Self {
            steady_deadline,
            rate_t_rad: mpc.nlp().rate_bounds_rad()[1],
            mpc,
            gate,
            gating: false,
            geometry: CommandGeometry::new(scenario),
            last_transient_s: None,
            replan_pending: false,
            slow_left: 0,
            start: OpenLoopController::new(scenario, reference.clone(), start_gripper_pose),
            reference,
            period_s,
            next_solve_s: period_s,
            tool_gamma_rad: scenario.tool.gamma_rad,
            contact_offset: options.contact_offset,
            geometry_trust: options.geometry_trust.map(|t| (t, scenario.object.clone())),
            tip_half_width_m: 0.5 * scenario.tool.tip_width_m,
            weight: options
                .weight_estimate
                .then(|| WeightEstimator::new(scenario, &PlantConfig::default())),
            in_effect: None,
            tactile: ReadingWindow::new(history_s),
            held: None,
            delayed: VecDeque::new(),
            calls: 0,
            command_delay_steps: options.command_delay_steps,
            last: None,
            oracle_last_solve: None,
            oracle: options.oracle,
            trigger: options.slip_trigger,
            trigger_pending: false,
            last_solve: None,
            past_balance: false,
            solved_tool_angle_rad: 0.0,
            encoder: VecDeque::new(),
            theta_s_since_s: f64::NEG_INFINITY,
        })
    }

    /// Keeps the finite tactile readings of the last MPC period.
    fn record_tactile(&mut self, tactile: Option<TactileSample>) {
        if let Some(t) = tactile {
            self.tactile.push(t.time_s, t.theta_s_rad);
        }
    }

    /// Median θ_S of the readings of the last MPC period (since the last trigger's window).
    fn theta_s_median_rad(&self) -> f64 {
        let now = self.tactile.latest().map_or(0.0, |(t, _)| t);
        let from = (now - self.period_s).max(self.theta_s_since_s);
        self.tactile.median_between(from, now).unwrap_or(0.0)
    }

    /// Keeps the encoder positions of the trigger's window.
    fn record_encoder(&mut self, encoder: Option<EncoderSample>) {
        let (Some(t), Some(e)) = (self.trigger, encoder) else {
            return;
        };
        if self
            .encoder
            .back()
            .is_some_and(|&(time, ..)| time >= e.time_s)
        {
            return;
        }
        self.encoder.push_back((e.time_s, e.pose[0], e.pose[1]));
        while self
            .encoder
            .front()
            .is_some_and(|&(time, ..)| time < e.time_s - t.window_s - 1e-9)
        {
            self.encoder.pop_front();
        }
    }

    /// The gripper's displacement (x, y) over the window, if the command was held all along: the
    /// window must start after the plant step that moved the gripper to the last solve's
    /// command. The gripper's settling after that step (~20 % of the move per step) can
    /// still fire it after a large move (about 15 re-plans in an undisturbed trial, near
    /// the balance angle); waiting one more step for it to settle cost the knocks it is
    /// for (D2 150 s seeds 2-4 lost again: they need the re-plan 0.15 s after the knock).
    fn held_encoder_move_m(&self, solved_at_s: f64) -> Option<planar::Vec2> {
        const COMMAND_TAKEN_S: f64 = 0.04;
        let (&(t0, x0, y0), &(_, x1, y1)) = (self.encoder.front()?, self.encoder.back()?);
        (t0 >= solved_at_s + COMMAND_TAKEN_S).then_some([x1 - x0, y1 - y0])
    }

    /// Checks the slip trigger against the newest readings; true once it has fired.
    fn check_trigger(&mut self, time_s: f64) -> bool {
        let (Some(t), Some((solved_at, solved_theta_s))) = (self.trigger, self.last_solve) else {
            return false;
        };
        if self.trigger_pending {
            return true;
        }
        let moved = self.held_encoder_move_m(solved_at);
        let encoder_fired = moved.is_some_and(|d| {
            if self.past_balance {
                t.encoder_fires(time_s, planar::norm(d), solved_at)
            } else {
                // Along the tool's y_T, from the tip face into the box.
                let y_t = planar::rotate(self.solved_tool_angle_rad, [0.0, 1.0]);
                t.unload_fires(time_s, planar::dot(y_t, d), solved_at)
            }
        });
        if encoder_fired {
            self.trigger_pending = true;
            return true;
        }
        let Some((now, _)) = self.tactile.latest() else {
            return false;
        };
        let window_start = now - t.window_s;
        let Some(recent) = self.tactile.median_between(window_start + 1e-6, now) else {
            return false;
        };
        if t.fires(time_s, recent, solved_theta_s, solved_at) {
            self.trigger_pending = true;
            self.theta_s_since_s = window_start;
        }
        self.trigger_pending
    }

    /// The command of knot `z` with the tool rotation limited to `scale` Δ_T from the
    /// measured tool angle; θ_G follows through the knot's grasp offset and the grasp
    /// position is recomputed for the limited angle.
    fn clamp_rotation(
        &self,
        z: &[f64; NV],
        m: &MpcMeasurement,
        scale: f64,
    ) -> Option<GripperCommand> {
        let limit = scale * self.rate_t_rad;
        let offset = z[TH_T] - z[TH_G];
        let mut limited = *z;
        limited[TH_T] = z[TH_T].clamp(m.theta_t_rad - limit, m.theta_t_rad + limit);
        limited[TH_G] = limited[TH_T] - offset;
        self.geometry.knot_command(&limited, ObjectEstimate::of(m))
    }

    /// `command` with its pose moved `press_m` along the tool axis towards the tip (the
    /// tool angle from the commanded gripper angle and the latest θ_S).
    fn pressed(&self, mut command: GripperCommand, press_m: f64) -> GripperCommand {
        let theta_s = self.tactile.latest().map_or(0.0, |(_, x)| x);
        let theta_t = command.pose[2] + theta_s + self.tool_gamma_rad;
        // The tip lies along +y of Σ_T from the grasp.
        command.pose[0] -= press_m * theta_t.sin();
        command.pose[1] += press_m * theta_t.cos();
        command
    }

    /// Updates the transient state at `time_s`; true while MPC updates are gated.
    fn gated(&mut self, time_s: f64) -> bool {
        let Some(g) = self.gate else {
            return false;
        };
        let Some((now, _)) = self.tactile.latest() else {
            return false;
        };
        let recent = self.tactile.median_between(now - 0.1, now);
        let earlier = self
            .tactile
            .median_between(now - g.window_s - 0.1, now - g.window_s);
        if let (Some(a), Some(b)) = (recent, earlier) {
            if (a - b).abs() > g.threshold_rad {
                self.last_transient_s = Some(time_s);
                self.replan_pending = true;
            }
        }
        self.last_transient_s
            .is_some_and(|t| time_s < t + g.settle_s - 1e-9)
    }

    /// Whether an MPC update is due at `time_s`: the period, or the end of a transient.
    fn due(&mut self, time_s: f64) -> bool {
        let scheduled = time_s + 1e-9 >= self.next_solve_s;
        if scheduled {
            self.next_solve_s += self.period_s;
            while self.next_solve_s <= time_s + 1e-9 {
                self.next_solve_s += self.period_s;
            }
        }
        self.gating = self.gated(time_s);
        if self.gating {
            return false;
        }
        let settle_replan = self.replan_pending && self.gate.is_some_and(|g| g.replan_on_settle);
        if self.replan_pending && (scheduled || settle_replan) {
            self.replan_pending = false;
            self.slow_left = self.gate.map_or(0, |g| g.slow_steps);
            if settle_replan {
                // The next regular update is one period after this one.
                self.next_solve_s = time_s + self.period_s;
            }
            return true;
        }
        scheduled
    }

    fn measurement(&mut self, sensed: &Sensed<'_>) -> Option<MpcMeasurement> {
        if let Some(feed) = self.oracle {
            let t = sensed.truth?;
            let (theta_g_rad, theta_s_rad) = match feed {
                OracleFeed::Instant => (t.theta_g_rad, t.theta_s_rad),
                OracleFeed::SensorLimited => (sensed.encoder?.pose[2], self.theta_s_median_rad()),
            };
            let m = MpcMeasurement::from_sensors(
                t.theta_o_rad,
                theta_g_rad,
                theta_s_rad,
                self.tool_gamma_rad,
                t.size_m,
                t.pivot_m,
            );
            let ratio = self
                .weight
                .as_ref()
                .map_or(1.0, |w| t.object_mass_kg / w.nominal_mass_kg());
            let m = self.with_offset(m, t.contact_offset_m);
            return Some(self.with_mass_ratio(m, ratio));
        }
        let estimate = sensed.estimate?;
        let encoder = sensed.encoder?;
        let (size_m, pivot_m) = self
            .geometry_trust
            .as_ref()
            .map_or((estimate.size_m, estimate.pivot_m), |(t, o)| {
                t.geometry(o, estimate)
            });
        let m = MpcMeasurement::from_sensors(
            estimate.theta_o_rad,
            encoder.pose[2],
            self.theta_s_median_rad(),
            self.tool_gamma_rad,
            size_m,
            pivot_m,
        );
        let offset = estimate
            .contact_event_s
            .map_or(0.0, |_| estimate.contact_offset_m);
        let ratio = self
            .weight
            .as_ref()
            .map_or(1.0, WeightEstimator::mass_ratio);
        Some(self.with_mass_ratio(self.with_offset(m, offset), ratio))
    }

    /// `m` with the object `ratio` times the modelled mass, if the options estimate it (the
    /// MPC validates the ratio with the rest of the measurement).
    fn with_mass_ratio(&self, m: MpcMeasurement, ratio: f64) -> MpcMeasurement {
        match self.weight {
            Some(_) => m.with_object_mass_ratio(ratio),
            None => m,
        }
    }

    /// The robot's stiffness gains for the weight estimate (the default plant's until set).
    pub fn with_robot(mut self, plant: &PlantConfig, scenario: &Scenario) -> Self {
        if self.weight.is_some() {
            self.weight = Some(WeightEstimator::new(scenario, plant));
        }
        self
    }

    /// Adds the encoder reading settled under the last command to the weight estimate.
    fn record_weight(&mut self, sensed: &Sensed<'_>) {
        let (Some(w), Some(command), Some(estimate), Some(encoder)) = (
            self.weight.as_mut(),
            self.in_effect,
            sensed.estimate,
            sensed.encoder,
        ) else {
            return;
        };
        let theta_s_rad = self.tactile.latest().map_or(f64::NAN, |(_, x)| x);
        w.add(&WeightSample {
            command,
            gripper_pose: encoder.pose,
            theta_s_rad,
            theta_o_rad: estimate.theta_o_rad,
            size_m: estimate.size_m,
            pivot_m: estimate.pivot_m,
            theta_o_ref_rad: self.reference.theta_o_rad(encoder.time_s),
        });
    }

    /// `m` with B at `offset_m` on the tip face, kept on the face, if the options use it.
    fn with_offset(&self, m: MpcMeasurement, offset_m: f64) -> MpcMeasurement {
        if !self.contact_offset || !offset_m.is_finite() {
            return m;
        }
        let half = self.tip_half_width_m;
        m.with_contact_offset(offset_m.clamp(-half, half))
    }
}

fn status_text(status: &MpcStatus) -> String {
    match status {
        MpcStatus::Solved(s) => s.to_string(),
        MpcStatus::SolverFailed(s) => format!("failed: {s}"),
        MpcStatus::DeadlineExceeded => "deadline".to_owned(),
        MpcStatus::IterationBudgetExceeded => "iteration budget".to_owned(),
        MpcStatus::InvalidMeasurement(field) => format!("invalid measurement: {field}"),
        MpcStatus::InvalidProblem(e) => format!("invalid problem: {e}"),
    }
}

impl ClosedLoopController {
    /// Puts a solved command in effect now, or after the modelled latency.
    fn apply(&mut self, command: GripperCommand) {
        match self.command_delay_steps {
            0 => self.held = Some(command),
            d => self.delayed.push_back((self.calls + d as u64, command)),
        }
    }

    /// Whether the oracle's state has moved since its last solve (θ_S only when it is the
    /// true one: a sensed θ_S re-plans through the slip trigger).
    fn oracle_moved(&self, sensed: &Sensed<'_>) -> bool {
        let (Some(feed), Some(last), Some(t)) = (self.oracle, self.oracle_last_solve, sensed.truth)
        else {
            return false;
        };
        let theta_s_moved = feed == OracleFeed::Instant
            && (t.theta_s_rad - last.theta_s_rad).abs() > ORACLE_REPLAN_RAD;
        (t.theta_o_rad - last.theta_o_rad).abs() > ORACLE_REPLAN_RAD || theta_s_moved
    }
}

impl Controller for ClosedLoopController {
    fn wants_estimate(&mut self, time_s: f64, sensed: &Sensed<'_>) -> bool {
        self.record_tactile(sensed.tactile);
        self.record_encoder(sensed.encoder);
        self.check_trigger(time_s) && self.trigger.is_some_and(|t| t.refresh_estimate)
    }

    fn command(&mut self, time_s: f64, sensed: &Sensed<'_>) -> GripperCommand {
        self.calls += 1;
        while let Some(&(due, c)) = self.delayed.front() {
            if due > self.calls {
                break;
            }
            self.held = Some(c);
            self.delayed.pop_front();
        }
        self.record_tactile(sensed.tactile);
        self.record_encoder(sensed.encoder);
        self.record_weight(sensed);
        let moved = self.oracle_moved(sensed);
        let triggered = self.check_trigger(time_s);
        if self.due(time_s) || moved || triggered {
            if let Some(m) = self.measurement(sensed) {
                let scale = match self.gate {
                    Some(g) if self.slow_left > 0 => {
                        self.slow_left -= 1;
                        g.slow_rate_scale
                    }
                    _ => 1.0,
                };
                if self.gate.is_some() {
                    // Validated in (0, 1]: the setter cannot fail.
                    let _ = self.mpc.set_first_rate_scale(scale);
                }
                let step = self.mpc.step(time_s, m);
                self.trigger_pending = false;
                self.last_solve = Some((time_s, m.theta_s_rad));
                self.past_balance = m.theta_o_rad > m.balance_angle_rad();
                self.solved_tool_angle_rad = m.theta_t_rad;
                if let Some(d) = self.steady_deadline.take() {
                    // Validated with the options.
                    let _ = self.mpc.set_deadline(Some(d));
                }
                self.last = Some(SolveRecord {
                    iterations: step.iterations,
                    solve_time_s: step.solve_time_s,
                    status: status_text(&step.status),
                    fallback: step.fallback,
                    kkt_fallbacks: step.stats.as_ref().map_or(0, |s| s.kkt.fallbacks()),
                });
                let clamped = (scale < 1.0)
                    .then(|| step.knot.and_then(|z| self.clamp_rotation(&z, &m, scale)))
                    .flatten();
                self.apply(clamped.unwrap_or(step.command));
                if self.oracle.is_some() {
                    self.oracle_last_solve = Some(m);
                    self.next_solve_s = time_s + self.period_s;
                }
            }
        }
        let command = self.held.unwrap_or_else(|| self.start.command(time_s));
        let command = match self.gate {
            Some(g) if self.gating && g.press_m > 0.0 && self.held.is_some() => {
                self.pressed(command, g.press_m)
            }
            _ => command,
        };
        self.in_effect = Some(command);
        command
    }

    fn last_solve(&mut self) -> Option<SolveRecord> {
        self.last.take()
    }

    fn object_mass_ratio(&self) -> Option<f64> {
        self.weight.as_ref().map(WeightEstimator::mass_ratio)
    }
}

#[cfg(test)]
mod tests;
