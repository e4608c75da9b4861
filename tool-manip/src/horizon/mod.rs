//! A horizon of knots of the per-knot model back to back, as one NLP: the layout (knots,
//! slacks, index functions, row names), the bounds, the Jacobian and Hessian patterns and
//! their values, and a quadratic stage cost. The trajectory optimisation (5) and the MPC (9)
//! are two configurations of it (MODEL.md §2.7-2.8, §2.12):
//!
//! * the TO: knots z_0..z_N, all variables; boundary conditions as fixed variables
//!   ([`HorizonNlp::fix_variable`]); rate rows between consecutive knots ([`Start::Fixed`]);
//! * the MPC: knots z_{t+1}..z_{t+N} after the measured x_t, which is not a variable; the
//!   first interval's rate rows are elastic, θ_{t+1} + σ⁺ − σ⁻ ∈ θ_t ± Δ ([`Start::Elastic`]),
//!   so the measurement moves bounds only and the structure never changes.
//!
//! Callbacks write in place and do not allocate.

mod bounds;
mod cost;
mod diagnostics;
mod layout;
mod nlp;

pub use bounds::knot_variable_bounds;
pub use cost::{CostParts, StageCost};
pub use diagnostics::{residuals, row_violations, worst_rows, RowViolation};
pub use layout::{
    HorizonLayout, Start, RATE_ROWS, RATE_VARS, SLACKS, SLACK_O_MINUS, SLACK_O_PLUS, SLACK_T_MINUS,
    SLACK_T_PLUS,
};
pub use nlp::{HorizonNlp, HorizonSpec};

#[cfg(test)]
mod tests;

/// Implements [`ipopt::Nlp`] for a type that wraps a [`HorizonNlp`] in field `$field`.
#[macro_export]
macro_rules! forward_horizon_nlp {
    ($ty:ty, $field:ident) => {
        impl ipopt::Nlp for $ty {
            fn num_variables(&self) -> usize {
                self.$field.num_variables()
            }
            fn num_constraints(&self) -> usize {
                self.$field.num_constraints()
            }
            fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
                self.$field.variable_bounds(lower, upper)
            }
            fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
                self.$field.constraint_bounds(lower, upper)
            }
            fn initial_point(&self, x: &mut [f64]) {
                self.$field.initial_point(x)
            }
            fn jacobian_sparsity(&self) -> ipopt::Sparsity {
                self.$field.jacobian_sparsity()
            }
            fn hessian_sparsity(&self) -> Option<ipopt::Sparsity> {
                self.$field.hessian_sparsity()
            }
            fn objective(&mut self, x: &[f64], new_x: bool) -> Result<f64, ipopt::EvalError> {
                self.$field.objective(x, new_x)
            }
            fn gradient(
                &mut self,
                x: &[f64],
                new_x: bool,
                grad: &mut [f64],
            ) -> Result<(), ipopt::EvalError> {
                self.$field.gradient(x, new_x, grad)
            }
            fn constraints(
                &mut self,
                x: &[f64],
                new_x: bool,
                g: &mut [f64],
            ) -> Result<(), ipopt::EvalError> {
                self.$field.constraints(x, new_x, g)
            }
            fn jacobian_values(
                &mut self,
                x: &[f64],
                new_x: bool,
                values: &mut [f64],
            ) -> Result<(), ipopt::EvalError> {
                self.$field.jacobian_values(x, new_x, values)
            }
            fn hessian_values(
                &mut self,
                x: &[f64],
                new_x: bool,
                obj_factor: f64,
                lambda: &[f64],
                values: &mut [f64],
            ) -> Result<(), ipopt::EvalError> {
                self.$field
                    .hessian_values(x, new_x, obj_factor, lambda, values)
            }
        }
    };
}
