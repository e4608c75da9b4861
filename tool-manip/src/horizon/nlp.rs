//! The horizon as an [`Nlp`]: the knot model's rows, Jacobian and Hessian blocks at every
//! knot, the rate rows of every interval (elastic for the first one of
//! [`super::Start::Elastic`]),
//! the stage cost. Structure built once; the model, the targets, the first interval's
//! centre and the starting point may change between solves without changing it.

use ipopt::{EvalError, Nlp, Sparsity};

use crate::mechanics::{KnotModel, KnotTrig, NR, NV, ROW_E6, TH_O, U_X, U_Y};

use super::cost::{CostParts, StageCost};
use super::layout::{HorizonLayout, RATE_ROWS, RATE_VARS, SLACK_PAIRS};

/// Jacobian entries of an elastic rate row: θ_{t+1} (+1), σ⁺ (+1), σ⁻ (−1).
const ELASTIC_COEFFICIENTS: [f64; 3] = [1.0, 1.0, -1.0];
/// Jacobian entries of a rate row between two knots: knot k (−1), knot k + 1 (+1).
const INTERVAL_COEFFICIENTS: [f64; 2] = [-1.0, 1.0];

pub struct HorizonNlp {
    layout: HorizonLayout,
    model: KnotModel,
    cost: StageCost,
    /// Knot-row bounds of the model: κ of G1 and m_G,max of E6.
    kappa_rad: f64,
    moment_max_nm: f64,
    /// Δ_O, Δ_T per interval.
    rate_rad: [f64; 2],
    x_l: Vec<f64>,
    x_u: Vec<f64>,
    g_l: Vec<f64>,
    g_u: Vec<f64>,
    x0: Vec<f64>,
    jacobian: Sparsity,
    hessian: Sparsity,
    knot_nnz: usize,
    /// Positions of (θ_O, θ_O), (u_x, u_x), (u_y, u_y) in a knot's Hessian block.
    hess_cost: [usize; 3],
    /// Each knot's sin/cos, shared by the callbacks at one iterate.
    trig: Vec<KnotTrig>,
}

/// What a horizon is made of; [`HorizonNlp::new`] checks that the parts fit together.
pub struct HorizonSpec {
    pub layout: HorizonLayout,
    pub model: KnotModel,
    pub cost: StageCost,
    /// Bounds of one knot's variables (every knot the same; fix single ones afterwards).
    pub knot_bounds: ([f64; NV], [f64; NV]),
    pub kappa_rad: f64,
    pub moment_max_nm: f64,
    pub rate_rad: [f64; 2],
}

impl HorizonNlp {
    /// The NLP of `spec`; `None` if its cost has not one target per knot or the horizon
    /// has fewer than two knots.
    pub fn new(spec: HorizonSpec) -> Option<Self> {
        let HorizonSpec {
            layout,
            model,
            cost,
            knot_bounds,
            kappa_rad,
            moment_max_nm,
            rate_rad,
        } = spec;
        if layout.knots < 2 || cost.targets_rad.len() != layout.knots {
            return None;
        }
        let hess_index = |i| {
            model
                .hessian_index(i, i)
                .expect("cost entries are in the knot pattern")
        };
        let (mut x_l, mut x_u) = (Vec::new(), Vec::new());
        for _ in 0..layout.knots {
            x_l.extend(knot_bounds.0);
            x_u.extend(knot_bounds.1);
        }
        x_l.resize(layout.num_variables(), 0.0);
        x_u.resize(layout.num_variables(), f64::INFINITY);
        let mut nlp = Self {
            jacobian: jacobian_sparsity(&model, layout),
            hessian: hessian_sparsity(&model, layout),
            knot_nnz: model.jacobian_structure().len(),
            hess_cost: [hess_index(TH_O), hess_index(U_X), hess_index(U_Y)],
            layout,
            model,
            cost,
            kappa_rad,
            moment_max_nm,
            rate_rad,
            x_l,
            x_u,
            g_l: vec![0.0; layout.num_rows()],
            g_u: vec![0.0; layout.num_rows()],
            x0: vec![0.0; layout.num_variables()],
            trig: vec![KnotTrig::default(); layout.knots],
        };
        nlp.fill_row_bounds([0.0; 2], 1.0);
        Some(nlp)
    }

    pub fn layout(&self) -> HorizonLayout {
        self.layout
    }
    pub fn model(&self) -> &KnotModel {
        &self.model
    }
    pub fn cost(&self) -> &StageCost {
        &self.cost
    }
    pub fn cost_parts(&self, x: &[f64]) -> CostParts {
        self.cost.parts(x)
    }
    /// Δ_O, Δ_T per interval.
    pub fn rate_bounds_rad(&self) -> [f64; 2] {
        self.rate_rad
    }
    pub fn moment_max_nm(&self) -> f64 {
        self.moment_max_nm
    }
    pub fn row_bounds(&self) -> (&[f64], &[f64]) {
        (&self.g_l, &self.g_u)
    }
    pub fn variable_bounds_ref(&self) -> (&[f64], &[f64]) {
        (&self.x_l, &self.x_u)
    }
    pub fn initial_point_ref(&self) -> &[f64] {
        &self.x0
    }
    pub fn initial_point_mut(&mut self) -> &mut [f64] {
        &mut self.x0
    }
    pub fn targets_mut(&mut self) -> &mut [f64] {
        &mut self.cost.targets_rad
    }
    pub fn row_name(&self, i: usize) -> String {
        self.layout.row_name(i)
    }

    /// Fixes variable `i` to `value` (both bounds), e.g. a boundary condition.
    pub fn fix_variable(&mut self, i: usize, value: f64) {
        self.x_l[i] = value;
        self.x_u[i] = value;
    }

    /// Replaces the knot model (same structure: the constants of a step) and re-centres
    /// the first interval of an elastic start on `start_rad` (θ_O, θ_T) with its Δ scaled
    /// by `first_rate_scale`. Returns false, changing nothing, if the new model's Jacobian
    /// pattern differs.
    pub fn set_model(
        &mut self,
        model: KnotModel,
        start_rad: [f64; 2],
        first_rate_scale: f64,
    ) -> bool {
        if model.jacobian_structure() != self.model.jacobian_structure() {
            return false;
        }
        self.model = model;
        self.fill_row_bounds(start_rad, first_rate_scale);
        true
    }

    /// Sets the E6 rows of knot `k` to [−m_k, m_k] with m_k = `moment_max_nm(k)` (> 0 where
    /// the built bound is > 0, so a ranged row stays ranged), until the next
    /// [`Self::set_model`].
    pub fn set_knot_moment_bounds(&mut self, moment_max_nm: impl Fn(usize) -> f64) {
        if self.moment_max_nm <= 0.0 {
            return;
        }
        for k in 0..self.layout.knots {
            let m = moment_max_nm(k);
            let row = NR * k + ROW_E6;
            self.g_l[row] = -m;
            self.g_u[row] = m;
        }
    }

    /// Knot rows from the model; rate rows ±Δ around 0, the elastic one around `start_rad`.
    fn fill_row_bounds(&mut self, start_rad: [f64; 2], first_rate_scale: f64) {
        let (lo, up) = self.model.row_bounds(self.kappa_rad, self.moment_max_nm);
        let knot_rows = NR * self.layout.knots;
        let (g_l, g_u) = (&mut self.g_l[..knot_rows], &mut self.g_u[..knot_rows]);
        for (l, u) in g_l.chunks_exact_mut(NR).zip(g_u.chunks_exact_mut(NR)) {
            l.copy_from_slice(&lo);
            u.copy_from_slice(&up);
        }
        for interval in 0..self.layout.intervals() {
            let elastic = self.layout.interval_knots(interval).0.is_none();
            let (centres, scale) = if elastic {
                (start_rad, first_rate_scale)
            } else {
                ([0.0; 2], 1.0)
            };
            for (which, (centre, rate)) in centres.iter().zip(self.rate_rad).enumerate() {
                let row = self.layout.rate_row(interval, which);
                self.g_l[row] = centre - rate * scale;
                self.g_u[row] = centre + rate * scale;
            }
        }
    }
}

/// The Jacobian entries of rate row (`interval`, `which`) in value order, with their
/// coefficients, and how many there are: the single source of the rate rows' pattern,
/// values and derivatives (no allocation: it runs in the callbacks).
fn rate_entries(
    layout: HorizonLayout,
    interval: usize,
    which: usize,
) -> ([(usize, f64); 3], usize) {
    let var = RATE_VARS[which];
    match layout.interval_knots(interval) {
        (None, to) => {
            let [plus, minus] = SLACK_PAIRS[which];
            let [a, b, c] = ELASTIC_COEFFICIENTS;
            let entries = [
                (layout.knot_var(to, var), a),
                (layout.slack_var(plus), b),
                (layout.slack_var(minus), c),
            ];
            (entries, 3)
        }
        (Some(from), to) => {
            let [a, b] = INTERVAL_COEFFICIENTS;
            let entries = [
                (layout.knot_var(from, var), a),
                (layout.knot_var(to, var), b),
                (0, 0.0),
            ];
            (entries, 2)
        }
    }
}

fn jacobian_sparsity(model: &KnotModel, layout: HorizonLayout) -> Sparsity {
    let mut entries = Vec::new();
    for k in 0..layout.knots {
        entries.extend(
            model
                .jacobian_structure()
                .iter()
                .map(|&(r, v)| (layout.knot_row(k, r), layout.knot_var(k, v))),
        );
    }
    for interval in 0..layout.intervals() {
        for which in 0..RATE_ROWS {
            let row = layout.rate_row(interval, which);
            let (rate, count) = rate_entries(layout, interval, which);
            entries.extend(rate[..count].iter().map(|&(v, _)| (row, v)));
        }
    }
    Sparsity::new(layout.num_rows(), layout.num_variables(), &entries)
        .expect("horizon Jacobian pattern is valid by construction")
}

fn hessian_sparsity(model: &KnotModel, layout: HorizonLayout) -> Sparsity {
    let per_knot = model.hessian_structure();
    let entries: Vec<_> = (0..layout.knots)
        .flat_map(|k| {
            per_knot
                .iter()
                .map(move |&(i, j)| (layout.knot_var(k, i), layout.knot_var(k, j)))
        })
        .collect();
    Sparsity::lower_triangular(layout.num_variables(), &entries)
        .expect("horizon Hessian pattern is valid by construction")
}

/// Rate rows' values: θ_to − θ_from between knots; θ_0 + σ⁺ − σ⁻ for the elastic one.
fn rate_rows(layout: HorizonLayout, x: &[f64], out: &mut [f64]) {
    for interval in 0..layout.intervals() {
        for which in 0..RATE_ROWS {
            let (rate, count) = rate_entries(layout, interval, which);
            out[RATE_ROWS * interval + which] = rate[..count].iter().map(|&(v, c)| c * x[v]).sum();
        }
    }
}

fn rate_jacobian_values(layout: HorizonLayout, out: &mut [f64]) {
    let mut values = out.iter_mut();
    for interval in 0..layout.intervals() {
        for which in 0..RATE_ROWS {
            let (rate, count) = rate_entries(layout, interval, which);
            // `rate` first: zip stops on it without taking a value it cannot fill.
            for (&(_, c), value) in rate[..count].iter().zip(values.by_ref()) {
                *value = c;
            }
        }
    }
}

impl Nlp for HorizonNlp {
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
    /// Built once in [`HorizonNlp::new`]; a clone per solve, never re-validated.
    fn jacobian_sparsity(&self) -> Sparsity {
        self.jacobian.clone()
    }
    fn hessian_sparsity(&self) -> Option<Sparsity> {
        Some(self.hessian.clone())
    }

    fn objective(&mut self, x: &[f64], _new_x: bool) -> Result<f64, EvalError> {
        Ok(self.cost.parts(x).total())
    }

    fn gradient(&mut self, x: &[f64], _new_x: bool, grad: &mut [f64]) -> Result<(), EvalError> {
        self.cost.gradient(x, grad);
        Ok(())
    }

    fn constraints(&mut self, x: &[f64], _new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        let knots = &x[..NV * self.layout.knots];
        let (knot_rows, rate) = g.split_at_mut(NR * self.layout.knots);
        self.model.chain_rows(knots, &mut self.trig, knot_rows);
        rate_rows(self.layout, x, rate);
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
        self.model
            .chain_jacobian_values(&x[..NV * n], &mut self.trig, knot_vals);
        rate_jacobian_values(self.layout, rate_vals);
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
        let n = self.layout.knots;
        let (cost, positions) = (&self.cost, self.hess_cost);
        let (x, lambda) = (&x[..NV * n], &lambda[..NR * n]);
        // The rate rows are linear and the slacks enter linearly: only the knot blocks.
        self.model
            .chain_hessian_values(x, &mut self.trig, lambda, values, |k, block| {
                for (p, d) in positions.into_iter().zip(cost.hessian_diagonal(k)) {
                    block[p] += obj_factor * d;
                }
            });
        Ok(())
    }
}
