//! The trajectory optimisation (5) as an [`Nlp`]: knots z_0..z_N of the
//! per-knot model, rate rows between knots, boundary conditions as variable
//! bounds (MODEL.md §2.7-2.8).
//!
//! Layout: variables knot-major (9 per knot); rows 14 per knot, then the two
//! rate rows (θ_O, θ_T) of each interval. Structure is built once; callbacks
//! write values in place and do not allocate.

use ipopt::{EvalError, Nlp, Sparsity};

use crate::mechanics::chain::{
    chain_rate_jacobian_values, chain_rate_rows, RATE_NNZ, RATE_ROWS, RATE_VARS,
};
use crate::mechanics::{KnotModel, NR, NV, TH_O, TH_T, U_X, U_Y};
use crate::scenario::{Scenario, ScenarioError};

use super::initial_guess::initial_guess;

/// Weights of the objective J = Σ_{k≥1} q_O (θ_O,k − θ_O,g)² + Σ_k r ‖u_k‖².
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrajectoryCost {
    pub goal_theta_o_rad: f64,
    pub q_o: f64,
    pub r: f64,
}

impl TrajectoryCost {
    pub fn tracking(&self, z: &[f64]) -> f64 {
        z.chunks_exact(NV)
            .skip(1)
            .map(|k| self.q_o * (k[TH_O] - self.goal_theta_o_rad).powi(2))
            .sum()
    }

    pub fn force(&self, z: &[f64]) -> f64 {
        z.chunks_exact(NV)
            .map(|k| self.r * (k[U_X] * k[U_X] + k[U_Y] * k[U_Y]))
            .sum()
    }
}

pub struct TrajectoryNlp {
    model: KnotModel,
    knots: usize,
    cost: TrajectoryCost,
    x_l: Vec<f64>,
    x_u: Vec<f64>,
    g_l: Vec<f64>,
    g_u: Vec<f64>,
    x0: Vec<f64>,
    knot_nnz: usize,
    hess_theta_o: usize,
    hess_u_x: usize,
    hess_u_y: usize,
}

/// A starting point whose length is not the problem's number of variables.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InitialPointError {
    pub expected: usize,
    pub got: usize,
}

impl std::fmt::Display for InitialPointError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "initial point has {} values, the problem {} variables",
            self.got, self.expected
        )
    }
}

impl std::error::Error for InitialPointError {}

impl TrajectoryNlp {
    /// Builds the problem for `s`, which is validated first (a horizon of `usize::MAX` knots
    /// is an error, not an allocation failure).
    pub fn new(s: &Scenario) -> Result<Self, ScenarioError> {
        s.validate()?;
        let model = KnotModel::new(&s.model_params());
        let knots = s.task.knots + 1;
        let cost = TrajectoryCost {
            goal_theta_o_rad: s.task.goal_theta_o_rad,
            q_o: s.task.q_o,
            r: s.task.r,
        };
        let (x_l, x_u) = variable_bounds(s, knots);
        let (g_l, g_u) = row_bounds(s, &model, knots);
        let hess_index = |i, j| {
            model
                .hessian_index(i, j)
                .expect("cost entries are in the knot pattern")
        };
        Ok(Self {
            knot_nnz: model.jacobian_structure().len(),
            hess_theta_o: hess_index(TH_O, TH_O),
            hess_u_x: hess_index(U_X, U_X),
            hess_u_y: hess_index(U_Y, U_Y),
            x0: initial_guess(s),
            model,
            knots,
            cost,
            x_l,
            x_u,
            g_l,
            g_u,
        })
    }

    pub fn knots(&self) -> usize {
        self.knots
    }
    pub fn cost(&self) -> &TrajectoryCost {
        &self.cost
    }
    pub fn model(&self) -> &KnotModel {
        &self.model
    }
    /// Lower and upper row bounds, in row order.
    pub fn row_bounds(&self) -> (&[f64], &[f64]) {
        (&self.g_l, &self.g_u)
    }
    /// Lower and upper variable bounds.
    pub fn variable_bounds_ref(&self) -> (&[f64], &[f64]) {
        (&self.x_l, &self.x_u)
    }
    /// Replaces the starting point (e.g. a perturbed guess).
    pub fn set_initial_point(&mut self, x0: Vec<f64>) -> Result<(), InitialPointError> {
        if x0.len() != self.x0.len() {
            return Err(InitialPointError {
                expected: self.x0.len(),
                got: x0.len(),
            });
        }
        self.x0 = x0;
        Ok(())
    }
    pub fn initial_point_ref(&self) -> &[f64] {
        &self.x0
    }
    /// Index of the first rate row.
    pub fn first_rate_row(&self) -> usize {
        NR * self.knots
    }
    /// Names row `i` as "<row name> at knot k".
    pub fn row_name(&self, i: usize) -> String {
        if i < self.first_rate_row() {
            format!("{} at knot {}", crate::mechanics::ROW_NAMES[i % NR], i / NR)
        } else {
            let j = i - self.first_rate_row();
            let angle = if j % RATE_ROWS == 0 {
                "theta_o"
            } else {
                "theta_t"
            };
            format!("rate of {angle} over interval {}", j / RATE_ROWS)
        }
    }
}

fn variable_bounds(s: &Scenario, knots: usize) -> (Vec<f64>, Vec<f64>) {
    let (f_max, u_max) = (s.bounds.f_max_n, s.grasp.u_max_n);
    let goal = s.task.goal_theta_o_rad;
    let margin = s.bounds.theta_o_margin_rad;
    let inf = f64::INFINITY;
    let lower = [
        -margin,
        -inf,
        -inf,
        -f_max,
        0.0,
        -f_max,
        s.bounds.f_n_min_n,
        -u_max,
        -u_max,
    ];
    let upper = [
        goal + margin,
        inf,
        inf,
        f_max,
        f_max,
        f_max,
        f_max,
        u_max,
        u_max,
    ];
    let mut x_l: Vec<f64> = lower.iter().copied().cycle().take(NV * knots).collect();
    let mut x_u: Vec<f64> = upper.iter().copied().cycle().take(NV * knots).collect();
    // Boundary conditions: θ_O,0 = 0, θ_T,0 = θ_T,s, θ_O,N = θ_O,g (R11).
    let last = NV * (knots - 1);
    for (i, v) in [
        (TH_O, 0.0),
        (TH_T, s.task.start_theta_t_rad),
        (last + TH_O, goal),
    ] {
        x_l[i] = v;
        x_u[i] = v;
    }
    (x_l, x_u)
}

fn row_bounds(s: &Scenario, model: &KnotModel, knots: usize) -> (Vec<f64>, Vec<f64>) {
    let (lo, up) = model.row_bounds(s.bounds.kappa_rad, s.grasp.moment_max_nm);
    let mut g_l: Vec<f64> = lo.iter().copied().cycle().take(NR * knots).collect();
    let mut g_u: Vec<f64> = up.iter().copied().cycle().take(NR * knots).collect();
    for _ in 0..knots - 1 {
        for rate in [s.task.rate_theta_o_rad, s.task.rate_theta_t_rad] {
            g_l.push(-rate);
            g_u.push(rate);
        }
    }
    (g_l, g_u)
}

impl Nlp for TrajectoryNlp {
    fn num_variables(&self) -> usize {
        NV * self.knots
    }
    fn num_constraints(&self) -> usize {
        NR * self.knots + RATE_ROWS * (self.knots - 1)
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

    fn jacobian_sparsity(&self) -> Sparsity {
        let mut entries =
            Vec::with_capacity(self.knot_nnz * self.knots + RATE_NNZ * (self.knots - 1));
        for k in 0..self.knots {
            let (r0, c0) = (NR * k, NV * k);
            entries.extend(
                self.model
                    .jacobian_structure()
                    .iter()
                    .map(|&(r, c)| (r0 + r, c0 + c)),
            );
        }
        for k in 0..self.knots - 1 {
            let row = self.first_rate_row() + RATE_ROWS * k;
            for (j, var) in RATE_VARS.into_iter().enumerate() {
                entries.push((row + j, NV * k + var));
                entries.push((row + j, NV * (k + 1) + var));
            }
        }
        Sparsity::new(self.num_constraints(), self.num_variables(), &entries)
            .expect("trajectory Jacobian pattern is valid by construction")
    }

    fn hessian_sparsity(&self) -> Option<Sparsity> {
        let per_knot = self.model.hessian_structure();
        let entries: Vec<_> = (0..self.knots)
            .flat_map(|k| per_knot.iter().map(move |&(i, j)| (NV * k + i, NV * k + j)))
            .collect();
        Some(
            Sparsity::lower_triangular(self.num_variables(), &entries)
                .expect("trajectory Hessian pattern is valid by construction"),
        )
    }

    fn objective(&mut self, x: &[f64], _new_x: bool) -> Result<f64, EvalError> {
        Ok(self.cost.tracking(x) + self.cost.force(x))
    }

    fn gradient(&mut self, x: &[f64], _new_x: bool, grad: &mut [f64]) -> Result<(), EvalError> {
        grad.fill(0.0);
        let c = self.cost;
        for (k, (z, g)) in x
            .chunks_exact(NV)
            .zip(grad.chunks_exact_mut(NV))
            .enumerate()
        {
            if k > 0 {
                g[TH_O] = 2.0 * c.q_o * (z[TH_O] - c.goal_theta_o_rad);
            }
            g[U_X] = 2.0 * c.r * z[U_X];
            g[U_Y] = 2.0 * c.r * z[U_Y];
        }
        Ok(())
    }

    fn constraints(&mut self, x: &[f64], _new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        let (knot_rows, rate_rows) = g.split_at_mut(NR * self.knots);
        self.model.chain_rows(x, knot_rows);
        chain_rate_rows(x, rate_rows);
        Ok(())
    }

    fn jacobian_values(
        &mut self,
        x: &[f64],
        _new_x: bool,
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        let (knot_vals, rate_vals) = values.split_at_mut(self.knot_nnz * self.knots);
        self.model.chain_jacobian_values(x, knot_vals);
        chain_rate_jacobian_values(rate_vals);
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
        let c = self.cost;
        let (theta_o, u_x, u_y) = (self.hess_theta_o, self.hess_u_x, self.hess_u_y);
        self.model
            .chain_hessian_values(x, lambda, values, |k, block| {
                if k > 0 {
                    block[theta_o] += obj_factor * 2.0 * c.q_o;
                }
                block[u_x] += obj_factor * 2.0 * c.r;
                block[u_y] += obj_factor * 2.0 * c.r;
            });
        Ok(())
    }
}
