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
            ipopt::forward_to_inner!($field: num_variables, num_constraints, variable_bounds,
                constraint_bounds, initial_point, jacobian_sparsity, hessian_sparsity, scaling,
                objective, gradient, constraints, jacobian_values, hessian_values);
        }
    };
}
