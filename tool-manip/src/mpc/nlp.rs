//! The MPC (9) as an [`ipopt::Nlp`] (MODEL.md §2.12): the horizon of knots z_{t+1}..z_{t+N}
//! with an elastic start ([`crate::horizon::Start::Elastic`]): 9N + 4 variables (the knots,
//! then σ_O⁺, σ_O⁻, σ_T⁺, σ_T⁻), 16N rows (14 per knot, then the rate rows of the N
//! intervals t→t+1, …, t+N−1→t+N; the first reads θ_{t+1} + σ⁺ − σ⁻ within θ_t ± Δ).
//!
//! The measured θ_S, ŵ, ĥ and B's offset d̂ along the tip face are constants of the knot
//! model (d̂ moves S and T relative to B: s − d̂ e_x, t − d̂ e_x, so E6's f_n entry is always
//! in the pattern); the reference θ̄_O is a constant of the cost. Hence the sparsity never
//! changes between steps and Ipopt re-optimises (keeping the KKT analysis).

use crate::horizon::{
    knot_variable_bounds, CostParts, HorizonLayout, HorizonNlp, HorizonSpec, StageCost,
};
use crate::mechanics::{KnotModel, TH_O, TH_T};
use crate::params::ModelParams;
use crate::scenario::Scenario;

pub use crate::horizon::{
    RATE_ROWS, SLACKS, SLACK_O_MINUS, SLACK_O_PLUS, SLACK_T_MINUS, SLACK_T_PLUS,
};

use super::error::MpcError;
use super::options::MpcOptions;
use super::parameters::{MpcMeasurement, MpcParameters};

/// The MPC's layout: a horizon with an elastic start.
pub type MpcLayout = HorizonLayout;
/// The three parts of the MPC cost: Σ q_M (θ_O,k − θ̄_O,k)², Σ r ‖u_k‖², ρ_σ Σ σ.
pub type MpcCost = CostParts;

/// Rate bounds per MPC knot: the reference's per-second bounds × `rate_factor` × Δt.
pub fn mpc_rate_bounds_rad(scenario: &Scenario, options: &MpcOptions) -> [f64; 2] {
    let per_knot = |rate_per_plan_knot: f64| {
        rate_per_plan_knot / scenario.task.knot_period_s * options.rate_factor * options.period_s
    };
    [
        per_knot(scenario.task.rate_theta_o_rad),
        per_knot(scenario.task.rate_theta_t_rad),
    ]
}

pub struct MpcNlp {
    horizon: HorizonNlp,
    /// The scenario's nominal constants; size and θ_S are replaced per step.
    nominal: ModelParams,
    /// Scale of Δ in the first (elastic) rate rows; 1 = the MPC's rate bounds.
    first_rate_scale: f64,
    /// [`MpcOptions::restoring_moment_max_nm`].
    restoring_moment_max_nm: Option<f64>,
    /// [`MpcOptions::contact_offset`].
    contact_offset: bool,
}

/// The knot model of `p`, with E6's f_n entry kept whatever s_x if the contact offset is a
/// parameter (so the pattern does not depend on it).
fn knot_model(p: &ModelParams, contact_offset: bool) -> KnotModel {
    if contact_offset {
        KnotModel::with_full_pattern(p)
    } else {
        KnotModel::new(p)
    }
}

crate::forward_horizon_nlp!(MpcNlp, horizon);

impl MpcNlp {
    /// The problem for a validated scenario; its parameters start at the nominal object,
    /// θ_S = 0, x_t = 0 and θ̄_O = 0 until [`Self::set_parameters`].
    pub fn new(scenario: &Scenario, options: &MpcOptions) -> Result<Self, MpcError> {
        scenario.validate()?;
        options.validate()?;
        let mut nominal = scenario.model_params();
        if options.friction_margin >= nominal.tool_mu {
            return Err(MpcError::invalid(
                "friction_margin",
                format!(
                    "{} must be below the tool's μ_B = {}",
                    options.friction_margin, nominal.tool_mu
                ),
            ));
        }
        nominal.tool_mu -= options.friction_margin;
        let knots = options.horizon_knots;
        let horizon = HorizonNlp::new(HorizonSpec {
            layout: HorizonLayout::elastic(knots),
            model: knot_model(&nominal, options.contact_offset),
            cost: StageCost {
                q_theta_o: options.q_m,
                r: options.r,
                slack_weight: options.slack_weight,
                tracked_from: 0,
                targets_rad: vec![0.0; knots],
            },
            knot_bounds: knot_variable_bounds(scenario),
            kappa_rad: scenario.bounds.kappa_rad,
            moment_max_nm: options
                .moment_max_nm
                .unwrap_or(scenario.grasp.moment_max_nm),
            rate_rad: mpc_rate_bounds_rad(scenario, options),
        })
        .ok_or_else(|| MpcError::invalid("horizon_knots", "needs at least 2 knots"))?;
        Ok(Self {
            horizon,
            nominal,
            first_rate_scale: 1.0,
            restoring_moment_max_nm: options.restoring_moment_max_nm,
            contact_offset: options.contact_offset,
        })
    }

    pub fn horizon(&self) -> &HorizonNlp {
        &self.horizon
    }
    pub fn horizon_mut(&mut self) -> &mut HorizonNlp {
        &mut self.horizon
    }
    pub fn layout(&self) -> MpcLayout {
        self.horizon.layout()
    }
    pub fn horizon_knots(&self) -> usize {
        self.horizon.layout().knots
    }
    /// Δ_O, Δ_T per MPC knot.
    pub fn rate_bounds_rad(&self) -> [f64; 2] {
        self.horizon.rate_bounds_rad()
    }
    pub fn model(&self) -> &KnotModel {
        self.horizon.model()
    }
    pub fn row_bounds(&self) -> (&[f64], &[f64]) {
        self.horizon.row_bounds()
    }
    pub fn variable_bounds_ref(&self) -> (&[f64], &[f64]) {
        self.horizon.variable_bounds_ref()
    }
    pub fn reference_theta_o_rad(&self) -> &[f64] {
        &self.horizon.cost().targets_rad
    }
    pub fn initial_point_ref(&self) -> &[f64] {
        self.horizon.initial_point_ref()
    }
    /// Names row `i` ("I3 tool friction +x_T at B at knot 4", "rate of theta_t from the
    /// measured state").
    pub fn row_name(&self, i: usize) -> String {
        self.horizon.row_name(i)
    }

    /// Loads a step's parameters: the knot constants (ŵ, ĥ, COM scaled with the size, θ_S),
    /// the bounds of the elastic first rate rows (θ_t ± Δ) and θ̄_O. Nothing structural.
    pub fn set_parameters(&mut self, p: &MpcParameters) -> Result<(), MpcError> {
        let m = &p.measurement;
        if let Some(field) = m.invalid_field() {
            return Err(MpcError::invalid(field, "measurement is not usable"));
        }
        let knots = self.horizon_knots();
        if p.reference_theta_o_rad.len() != knots {
            return Err(MpcError::invalid(
                "reference_theta_o_rad",
                format!("{} values for {knots} knots", p.reference_theta_o_rad.len()),
            ));
        }
        if p.reference_theta_o_rad.iter().any(|v| !v.is_finite()) {
            return Err(MpcError::invalid("reference_theta_o_rad", "not finite"));
        }
        if m.contact_offset_m != 0.0 && !self.contact_offset {
            return Err(MpcError::invalid(
                "contact_offset_m",
                "needs MpcOptions::contact_offset (the knot rows' pattern)",
            ));
        }
        let model = knot_model(&self.step_params(m), self.contact_offset);
        let start = [m.theta_o_rad, m.theta_t_rad];
        if !self.horizon.set_model(model, start, self.first_rate_scale) {
            return Err(MpcError::invalid(
                "measurement",
                "changes the knot model's sparsity",
            ));
        }
        self.horizon
            .targets_mut()
            .copy_from_slice(&p.reference_theta_o_rad);
        if let Some(restoring) = self.restoring_moment_max_nm {
            let balance_rad = m.balance_angle_rad();
            let tipping = self.horizon.moment_max_nm();
            let targets = &p.reference_theta_o_rad;
            self.horizon.set_knot_moment_bounds(|k| {
                if targets[k] > balance_rad {
                    restoring
                } else {
                    tipping
                }
            });
        }
        Ok(())
    }

    /// Scales the bounds θ_t ± Δ of the first (elastic) rate rows by `scale` ∈ (0, 1] from
    /// the next [`Self::set_parameters`] on: a slower first move (e.g. after a tactile
    /// transient). The later intervals keep Δ.
    pub fn set_first_rate_scale(&mut self, scale: f64) -> Result<(), MpcError> {
        if !(scale.is_finite() && scale > 0.0 && scale <= 1.0) {
            return Err(MpcError::invalid(
                "first_rate_scale",
                format!("{scale} must be in (0, 1]"),
            ));
        }
        self.first_rate_scale = scale;
        Ok(())
    }

    /// m_G,max of the E6 rows.
    pub fn moment_max_nm(&self) -> f64 {
        self.horizon.moment_max_nm()
    }

    /// Replaces the starting point of the next cold solve.
    pub fn set_initial_point(&mut self, x0: &[f64]) -> Result<(), MpcError> {
        let start = self.horizon.initial_point_mut();
        if x0.len() != start.len() || x0.iter().any(|v| !v.is_finite()) {
            return Err(MpcError::invalid(
                "initial point",
                "wrong length or not finite",
            ));
        }
        start.copy_from_slice(x0);
        Ok(())
    }

    /// The initial point buffer, for filling in place (the controller's cold start).
    pub(crate) fn initial_point_mut(&mut self) -> &mut [f64] {
        self.horizon.initial_point_mut()
    }

    /// The least slacks that satisfy the first rate rows for the knots in `x` (0 when
    /// z_{t+1} is within θ_t ± Δ): a start that violates nothing there, however far the
    /// measurement jumped.
    pub fn minimal_slacks(&self, x: &[f64]) -> [f64; SLACKS] {
        let layout = self.layout();
        let (g_l, g_u) = self.horizon.row_bounds();
        let mut sigma = [0.0; SLACKS];
        let pairs = [
            (TH_O, SLACK_O_PLUS, SLACK_O_MINUS),
            (TH_T, SLACK_T_PLUS, SLACK_T_MINUS),
        ];
        for (which, (var, plus, minus)) in pairs.into_iter().enumerate() {
            let row = layout.rate_row(0, which);
            let value = x[layout.knot_var(0, var)];
            sigma[plus] = (g_l[row] - value).max(0.0);
            sigma[minus] = (value - g_u[row]).max(0.0);
        }
        sigma
    }

    /// Cost parts at `x`.
    pub fn cost(&self, x: &[f64]) -> MpcCost {
        self.horizon.cost_parts(x)
    }

    /// Knot constants of a step: the measured size (the COM keeps its place relative to
    /// the size, as for a scenario resized without a COM), in-grasp rotation, the estimated
    /// mass, and B's place d̂ on the tip face (Σ_T's origin moves to B, so s and t move by
    /// −d̂ along x_T).
    fn step_params(&self, m: &MpcMeasurement) -> ModelParams {
        let n = &self.nominal;
        let size_m = m.size_m;
        let scale = [size_m[0] / n.object_width_m, size_m[1] / n.object_height_m];
        let d = m.contact_offset_m;
        ModelParams {
            object_width_m: size_m[0],
            object_height_m: size_m[1],
            object_com_m: [n.object_com_m[0] * scale[0], n.object_com_m[1] * scale[1]],
            theta_s_rad: m.theta_s_rad,
            object_mass_kg: n.object_mass_kg * m.object_mass_ratio,
            tool_grasp_m: [n.tool_grasp_m[0] - d, n.tool_grasp_m[1]],
            tool_com_m: [n.tool_com_m[0] - d, n.tool_com_m[1]],
            ..n.clone()
        }
    }
}
