//! The MPC (9) as an [`Nlp`] (MODEL.md §2.12).
//!
//! Layout (fixed for a scenario and horizon N, whatever the measurement):
//! * variables: z_{t+1}..z_{t+N} knot-major (9 each, order `TH_O`..`U_Y`), then the four
//!   elastic slacks σ_O⁺, σ_O⁻, σ_T⁺, σ_T⁻ ≥ 0 → 9N + 4;
//! * rows: E1-E7, I1-I6, G1 of each knot (14 each), then the rate rows (θ_O, θ_T) of the N
//!   intervals t→t+1, …, t+N−1→t+N → 16N. The first interval starts at the measured x_t,
//!   which is not a variable: its rows read θ_{t+1} + σ⁺ − σ⁻ with bounds θ_t ± Δ, so the
//!   measurement moves bounds only.
//!
//! The measured θ_S, ŵ and ĥ are constants of the knot model; the reference θ̄_O is a
//! constant of the cost. Hence the sparsity never changes between steps and Ipopt
//! re-optimises (keeping MUMPS's analysis). Callbacks write in place and do not allocate.

use ipopt::{EvalError, Nlp, Sparsity};

pub use crate::mechanics::chain::RATE_ROWS;
use crate::mechanics::chain::{chain_rate_jacobian_values, chain_rate_rows, RATE_NNZ, RATE_VARS};
use crate::mechanics::{KnotModel, NR, NV, TH_O, TH_T, U_X, U_Y};
use crate::params::ModelParams;
use crate::scenario::Scenario;

use super::error::MpcError;
use super::options::MpcOptions;
use super::parameters::MpcParameters;

/// Elastic slacks of the first rate row, in variable order after the knots.
pub const SLACK_O_PLUS: usize = 0;
pub const SLACK_O_MINUS: usize = 1;
pub const SLACK_T_PLUS: usize = 2;
pub const SLACK_T_MINUS: usize = 3;
pub const SLACKS: usize = 4;
/// Jacobian entries of the first (elastic) interval: θ_{t+1}, σ⁺, σ⁻ per row.
const FIRST_RATE_NNZ: usize = 6;

/// Index arithmetic of the layout above.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MpcLayout {
    pub knots: usize,
}

impl MpcLayout {
    pub fn num_variables(&self) -> usize {
        NV * self.knots + SLACKS
    }
    pub fn num_rows(&self) -> usize {
        (NR + RATE_ROWS) * self.knots
    }
    /// Variable `var` (`TH_O`..`U_Y`) of horizon knot `k` (0-based: knot t+1+k).
    pub fn knot_var(&self, k: usize, var: usize) -> usize {
        NV * k + var
    }
    pub fn slack_var(&self, slack: usize) -> usize {
        NV * self.knots + slack
    }
    pub fn knot_row(&self, k: usize, row: usize) -> usize {
        NR * k + row
    }
    /// Rate row of `interval` (0 = the elastic one from x_t); `which` 0 is θ_O, 1 is θ_T.
    pub fn rate_row(&self, interval: usize, which: usize) -> usize {
        NR * self.knots + RATE_ROWS * interval + which
    }
}

/// The three parts of the MPC cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MpcCost {
    /// Σ q_M (θ_O,k − θ̄_O,k)².
    pub tracking: f64,
    /// Σ r ‖u_k‖².
    pub force: f64,
    /// ρ_σ Σ σ.
    pub slack: f64,
}

impl MpcCost {
    pub fn total(&self) -> f64 {
        self.tracking + self.force + self.slack
    }
}

#[derive(Clone, Copy, Debug)]
struct Weights {
    q_m: f64,
    r: f64,
    slack: f64,
}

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
    layout: MpcLayout,
    /// The scenario's nominal constants; size and θ_S are replaced per step.
    nominal: ModelParams,
    model: KnotModel,
    weights: Weights,
    /// Δ_O, Δ_T per MPC knot.
    rate_rad: [f64; 2],
    kappa_rad: f64,
    moment_max_nm: f64,
    /// Scale of Δ in the first (elastic) rate rows; 1 = the MPC's rate bounds.
    first_rate_scale: f64,
    x_l: Vec<f64>,
    x_u: Vec<f64>,
    g_l: Vec<f64>,
    g_u: Vec<f64>,
    x0: Vec<f64>,
    /// θ̄_O,k, k = t+1..t+N.
    reference_theta_o_rad: Vec<f64>,
    jacobian: Sparsity,
    hessian: Sparsity,
    knot_nnz: usize,
    hess_theta_o: usize,
    hess_u_x: usize,
    hess_u_y: usize,
}

impl MpcNlp {
    /// The problem for a validated scenario; its parameters start at the nominal object,
    /// θ_S = 0, x_t = 0 and θ̄_O = 0 until [`Self::set_parameters`].
    pub fn new(scenario: &Scenario, options: &MpcOptions) -> Result<Self, MpcError> {
        scenario.validate()?;
        options.validate()?;
        let layout = MpcLayout {
            knots: options.horizon_knots,
        };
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
        let model = KnotModel::new(&nominal);
        let hess_index = |i, j| {
            model
                .hessian_index(i, j)
                .expect("cost entries are in the knot pattern")
        };
        let (hess_theta_o, hess_u_x, hess_u_y) = (
            hess_index(TH_O, TH_O),
            hess_index(U_X, U_X),
            hess_index(U_Y, U_Y),
        );
        let (x_l, x_u) = variable_bounds(scenario, layout);
        let (jacobian, hessian) = (
            jacobian_sparsity(&model, layout),
            hessian_sparsity(&model, layout),
        );
        let mut nlp = Self {
            layout,
            knot_nnz: model.jacobian_structure().len(),
            nominal,
            model,
            weights: Weights {
                q_m: options.q_m,
                r: options.r,
                slack: options.slack_weight,
            },
            rate_rad: mpc_rate_bounds_rad(scenario, options),
            kappa_rad: scenario.bounds.kappa_rad,
            moment_max_nm: options
                .moment_max_nm
                .unwrap_or(scenario.grasp.moment_max_nm),
            first_rate_scale: 1.0,
            x_l,
            x_u,
            g_l: vec![0.0; layout.num_rows()],
            g_u: vec![0.0; layout.num_rows()],
            x0: vec![0.0; layout.num_variables()],
            reference_theta_o_rad: vec![0.0; layout.knots],
            jacobian,
            hessian,
            hess_theta_o,
            hess_u_x,
            hess_u_y,
        };
        nlp.fill_row_bounds([0.0, 0.0]);
        Ok(nlp)
    }

    pub fn layout(&self) -> MpcLayout {
        self.layout
    }
    pub fn horizon_knots(&self) -> usize {
        self.layout.knots
    }
    /// Δ_O, Δ_T per MPC knot.
    pub fn rate_bounds_rad(&self) -> [f64; 2] {
        self.rate_rad
    }
    pub fn model(&self) -> &KnotModel {
        &self.model
    }
    pub fn row_bounds(&self) -> (&[f64], &[f64]) {
        (&self.g_l, &self.g_u)
    }
    pub fn variable_bounds_ref(&self) -> (&[f64], &[f64]) {
        (&self.x_l, &self.x_u)
    }
    pub fn reference_theta_o_rad(&self) -> &[f64] {
        &self.reference_theta_o_rad
    }
    pub fn initial_point_ref(&self) -> &[f64] {
        &self.x0
    }

    /// Loads a step's parameters: the knot constants (ŵ, ĥ, COM scaled with the size, θ_S),
    /// the bounds of the elastic first rate rows (θ_t ± Δ) and θ̄_O. Nothing structural.
    pub fn set_parameters(&mut self, p: &MpcParameters) -> Result<(), MpcError> {
        let m = &p.measurement;
        if let Some(field) = m.invalid_field() {
            return Err(MpcError::invalid(field, "measurement is not usable"));
        }
        if p.reference_theta_o_rad.len() != self.layout.knots {
            return Err(MpcError::invalid(
                "reference_theta_o_rad",
                format!(
                    "{} values for {} knots",
                    p.reference_theta_o_rad.len(),
                    self.layout.knots
                ),
            ));
        }
        if p.reference_theta_o_rad.iter().any(|v| !v.is_finite()) {
            return Err(MpcError::invalid("reference_theta_o_rad", "not finite"));
        }
        self.model = KnotModel::new(&self.step_params(m.size_m, m.theta_s_rad));
        debug_assert_eq!(self.model.jacobian_structure().len(), self.knot_nnz);
        self.fill_row_bounds([m.theta_o_rad, m.theta_t_rad]);
        self.reference_theta_o_rad
            .copy_from_slice(&p.reference_theta_o_rad);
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
        self.moment_max_nm
    }

    /// Replaces the starting point of the next cold solve.
    pub fn set_initial_point(&mut self, x0: &[f64]) -> Result<(), MpcError> {
        if x0.len() != self.x0.len() || x0.iter().any(|v| !v.is_finite()) {
            return Err(MpcError::invalid(
                "initial point",
                "wrong length or not finite",
            ));
        }
        self.x0.copy_from_slice(x0);
        Ok(())
    }

    /// The initial point buffer, for filling in place (the controller's cold start).
    pub(crate) fn initial_point_mut(&mut self) -> &mut [f64] {
        &mut self.x0
    }

    /// The least slacks that satisfy the first rate rows for the knots in `x` (0 when
    /// z_{t+1} is within θ_t ± Δ): a start that violates nothing there, however far the
    /// measurement jumped.
    pub fn minimal_slacks(&self, x: &[f64]) -> [f64; SLACKS] {
        let mut sigma = [0.0; SLACKS];
        let pairs = [
            (TH_O, SLACK_O_PLUS, SLACK_O_MINUS),
            (TH_T, SLACK_T_PLUS, SLACK_T_MINUS),
        ];
        for (which, (var, plus, minus)) in pairs.into_iter().enumerate() {
            let row = self.layout.rate_row(0, which);
            let value = x[self.layout.knot_var(0, var)];
            sigma[plus] = (self.g_l[row] - value).max(0.0);
            sigma[minus] = (value - self.g_u[row]).max(0.0);
        }
        sigma
    }

    /// Cost parts at `x`.
    pub fn cost(&self, x: &[f64]) -> MpcCost {
        let w = self.weights;
        let knots = &x[..NV * self.layout.knots];
        let (mut tracking, mut force) = (0.0, 0.0);
        for (z, reference) in knots.chunks_exact(NV).zip(&self.reference_theta_o_rad) {
            tracking += w.q_m * (z[TH_O] - reference).powi(2);
            force += w.r * (z[U_X] * z[U_X] + z[U_Y] * z[U_Y]);
        }
        let slack = w.slack * x[NV * self.layout.knots..].iter().sum::<f64>();
        MpcCost {
            tracking,
            force,
            slack,
        }
    }

    /// Knot constants of a step: the measured size (the COM keeps its place relative to
    /// the size, as for a scenario resized without a COM) and in-grasp rotation.
    fn step_params(&self, size_m: [f64; 2], theta_s_rad: f64) -> ModelParams {
        let n = &self.nominal;
        let scale = [size_m[0] / n.object_width_m, size_m[1] / n.object_height_m];
        ModelParams {
            object_width_m: size_m[0],
            object_height_m: size_m[1],
            object_com_m: [n.object_com_m[0] * scale[0], n.object_com_m[1] * scale[1]],
            theta_s_rad,
            ..n.clone()
        }
    }

    /// Knot rows from the model, rate rows ±Δ; the first interval around x_t.
    fn fill_row_bounds(&mut self, initial_rad: [f64; 2]) {
        let (lo, up) = self.model.row_bounds(self.kappa_rad, self.moment_max_nm);
        let knot_rows = NR * self.layout.knots;
        for (l, u) in self.g_l[..knot_rows]
            .chunks_exact_mut(NR)
            .zip(self.g_u[..knot_rows].chunks_exact_mut(NR))
        {
            l.copy_from_slice(&lo);
            u.copy_from_slice(&up);
        }
        for interval in 0..self.layout.knots {
            // Only the first interval starts at the measurement; the others are differences.
            let (centres, scale) = if interval == 0 {
                (initial_rad, self.first_rate_scale)
            } else {
                ([0.0; 2], 1.0)
            };
            for (which, (centre, rate)) in centres.iter().zip(self.rate_rad).enumerate() {
                let rate = rate * scale;
                let row = self.layout.rate_row(interval, which);
                self.g_l[row] = centre - rate;
                self.g_u[row] = centre + rate;
            }
        }
    }
}

fn variable_bounds(s: &Scenario, layout: MpcLayout) -> (Vec<f64>, Vec<f64>) {
    let (f_max, u_max) = (s.bounds.f_max_n, s.grasp.u_max_n);
    let (goal, margin) = (s.task.goal_theta_o_rad, s.bounds.theta_o_margin_rad);
    let inf = f64::INFINITY;
    #[rustfmt::skip]
    let lower = [-margin, -inf, -inf, -f_max, 0.0, -f_max, s.bounds.f_n_min_n, -u_max, -u_max];
    #[rustfmt::skip]
    let upper = [goal + margin, inf, inf, f_max, f_max, f_max, f_max, u_max, u_max];
    let knots = NV * layout.knots;
    let mut x_l: Vec<f64> = lower.iter().copied().cycle().take(knots).collect();
    let mut x_u: Vec<f64> = upper.iter().copied().cycle().take(knots).collect();
    x_l.extend([0.0; SLACKS]);
    x_u.extend([inf; SLACKS]);
    (x_l, x_u)
}

fn jacobian_sparsity(model: &KnotModel, layout: MpcLayout) -> Sparsity {
    let knot_nnz = model.jacobian_structure().len();
    let mut entries = Vec::with_capacity(
        knot_nnz * layout.knots + FIRST_RATE_NNZ + RATE_NNZ * (layout.knots - 1),
    );
    for k in 0..layout.knots {
        entries.extend(
            model
                .jacobian_structure()
                .iter()
                .map(|&(r, v)| (layout.knot_row(k, r), layout.knot_var(k, v))),
        );
    }
    let slack_pairs = [[SLACK_O_PLUS, SLACK_O_MINUS], [SLACK_T_PLUS, SLACK_T_MINUS]];
    for (which, (var, [plus, minus])) in RATE_VARS.into_iter().zip(slack_pairs).enumerate() {
        let row = layout.rate_row(0, which);
        entries.push((row, layout.knot_var(0, var)));
        entries.push((row, layout.slack_var(plus)));
        entries.push((row, layout.slack_var(minus)));
    }
    for interval in 1..layout.knots {
        for (which, var) in RATE_VARS.into_iter().enumerate() {
            let row = layout.rate_row(interval, which);
            entries.push((row, layout.knot_var(interval - 1, var)));
            entries.push((row, layout.knot_var(interval, var)));
        }
    }
    Sparsity::new(layout.num_rows(), layout.num_variables(), &entries)
        .expect("MPC Jacobian pattern is valid by construction")
}

fn hessian_sparsity(model: &KnotModel, layout: MpcLayout) -> Sparsity {
    let per_knot = model.hessian_structure();
    let entries: Vec<_> = (0..layout.knots)
        .flat_map(|k| {
            per_knot
                .iter()
                .map(move |&(i, j)| (layout.knot_var(k, i), layout.knot_var(k, j)))
        })
        .collect();
    Sparsity::lower_triangular(layout.num_variables(), &entries)
        .expect("MPC Hessian pattern is valid by construction")
}

impl Nlp for MpcNlp {
    fn num_variables(&self) -> usize {
        self.layout.num_variables()
    }
    fn num_constraints(&self) -> usize {
        self.layout.num_rows()
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.copy_from_slice(&self.x_l);
        upper.copy_from_slice(&self.x_u);
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.copy_from_slice(&self.g_l);
        upper.copy_from_slice(&self.g_u);
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.x0);
    }
    /// Built once in [`MpcNlp::new`]; a clone per solve, never re-validated.
    fn jacobian_sparsity(&self) -> Sparsity {
        self.jacobian.clone()
    }
    fn hessian_sparsity(&self) -> Option<Sparsity> {
        Some(self.hessian.clone())
    }

    fn objective(&mut self, x: &[f64], _new_x: bool) -> Result<f64, EvalError> {
        Ok(self.cost(x).total())
    }

    fn gradient(&mut self, x: &[f64], _new_x: bool, grad: &mut [f64]) -> Result<(), EvalError> {
        let w = self.weights;
        let split = NV * self.layout.knots;
        let (knot_grad, slack_grad) = grad.split_at_mut(split);
        let knots = x[..split]
            .chunks_exact(NV)
            .zip(knot_grad.chunks_exact_mut(NV));
        for ((z, g), reference) in knots.zip(&self.reference_theta_o_rad) {
            g.fill(0.0);
            g[TH_O] = 2.0 * w.q_m * (z[TH_O] - reference);
            g[U_X] = 2.0 * w.r * z[U_X];
            g[U_Y] = 2.0 * w.r * z[U_Y];
        }
        slack_grad.fill(w.slack);
        Ok(())
    }

    fn constraints(&mut self, x: &[f64], _new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        let (knots, n) = (&x[..NV * self.layout.knots], self.layout.knots);
        let (knot_rows, rate_rows) = g.split_at_mut(NR * n);
        self.model.chain_rows(knots, knot_rows);
        let sigma = &x[NV * n..];
        rate_rows[0] = x[TH_O] + sigma[SLACK_O_PLUS] - sigma[SLACK_O_MINUS];
        rate_rows[1] = x[TH_T] + sigma[SLACK_T_PLUS] - sigma[SLACK_T_MINUS];
        chain_rate_rows(knots, &mut rate_rows[RATE_ROWS..]);
        Ok(())
    }

    fn jacobian_values(
        &mut self,
        x: &[f64],
        _new_x: bool,
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        let n = self.layout.knots;
        let (knot_vals, rate_vals) = values.split_at_mut(self.knot_nnz * n);
        self.model.chain_jacobian_values(&x[..NV * n], knot_vals);
        let (first, rest) = rate_vals.split_at_mut(FIRST_RATE_NNZ);
        first.copy_from_slice(&[1.0, 1.0, -1.0, 1.0, 1.0, -1.0]);
        chain_rate_jacobian_values(rest);
        Ok(())
    }

    fn hessian_values(
        &mut self,
        x: &[f64],
        _new_x: bool,
        obj_factor: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        let (n, w) = (self.layout.knots, self.weights);
        let (theta_o, u_x, u_y) = (self.hess_theta_o, self.hess_u_x, self.hess_u_y);
        // The rate rows are linear and the slacks enter linearly: only the knot blocks.
        self.model
            .chain_hessian_values(&x[..NV * n], &lambda[..NR * n], values, |_, block| {
                block[theta_o] += obj_factor * 2.0 * w.q_m;
                block[u_x] += obj_factor * 2.0 * w.r;
                block[u_y] += obj_factor * 2.0 * w.r;
            });
        Ok(())
    }
}
