//! The trajectory optimisation (5) as an [`ipopt::Nlp`]: the horizon of knots z_0..z_N with a
//! fixed start (MODEL.md §2.7-2.8). The boundary conditions θ_O,0 = 0, θ_T,0 = θ_T,s and
//! θ_O,N = θ_O,g are fixed variables; the cost is J = Σ_{k≥1} q_O (θ_O,k − θ_O,g)² + Σ_k r ‖u_k‖².

use crate::horizon::{
    knot_variable_bounds, CostParts, HorizonLayout, HorizonNlp, HorizonSpec, StageCost,
};
use crate::mechanics::{KnotModel, TH_O, TH_T};
use crate::scenario::{Scenario, ScenarioError};

use super::initial_guess::initial_guess;

pub struct TrajectoryNlp {
    horizon: HorizonNlp,
}

crate::forward_horizon_nlp!(TrajectoryNlp, horizon);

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
        let knots = s.task.knots + 1;
        let layout = HorizonLayout::fixed(knots);
        let goal = s.task.goal_theta_o_rad;
        let mut horizon = HorizonNlp::new(HorizonSpec {
            layout,
            model: KnotModel::new(&s.model_params()),
            cost: StageCost {
                q_theta_o: s.task.q_o,
                r: s.task.r,
                slack_weight: 0.0,
                tracked_from: 1,
                targets_rad: vec![goal; knots],
            },
            knot_bounds: knot_variable_bounds(s),
            kappa_rad: s.bounds.kappa_rad,
            moment_max_nm: s.grasp.moment_max_nm,
            rate_rad: [s.task.rate_theta_o_rad, s.task.rate_theta_t_rad],
        })
        .ok_or_else(|| ScenarioError::invalid("task.knots", "needs at least one interval"))?;
        // Boundary conditions (R11).
        horizon.fix_variable(layout.knot_var(0, TH_O), 0.0);
        horizon.fix_variable(layout.knot_var(0, TH_T), s.task.start_theta_t_rad);
        horizon.fix_variable(layout.knot_var(knots - 1, TH_O), goal);
        horizon
            .initial_point_mut()
            .copy_from_slice(&initial_guess(s));
        Ok(Self { horizon })
    }

    pub fn horizon(&self) -> &HorizonNlp {
        &self.horizon
    }
    pub fn horizon_mut(&mut self) -> &mut HorizonNlp {
        &mut self.horizon
    }
    pub fn knots(&self) -> usize {
        self.horizon.layout().knots
    }
    /// Tracking and force parts of J at `x` (no slacks).
    pub fn cost_parts(&self, x: &[f64]) -> CostParts {
        self.horizon.cost_parts(x)
    }
    pub fn model(&self) -> &KnotModel {
        self.horizon.model()
    }
    /// Lower and upper row bounds, in row order.
    pub fn row_bounds(&self) -> (&[f64], &[f64]) {
        self.horizon.row_bounds()
    }
    /// Lower and upper variable bounds.
    pub fn variable_bounds_ref(&self) -> (&[f64], &[f64]) {
        self.horizon.variable_bounds_ref()
    }
    /// Replaces the starting point (e.g. a perturbed guess).
    pub fn set_initial_point(&mut self, x0: Vec<f64>) -> Result<(), InitialPointError> {
        let start = self.horizon.initial_point_mut();
        if x0.len() != start.len() {
            return Err(InitialPointError {
                expected: start.len(),
                got: x0.len(),
            });
        }
        start.copy_from_slice(&x0);
        Ok(())
    }
    pub fn initial_point_ref(&self) -> &[f64] {
        self.horizon.initial_point_ref()
    }
    /// Index of the first rate row.
    pub fn first_rate_row(&self) -> usize {
        self.horizon.layout().first_rate_row()
    }
    /// Names row `i` as `"<row name> at knot k"`.
    pub fn row_name(&self, i: usize) -> String {
        self.horizon.row_name(i)
    }
}
