//! The problem interface implemented by every model.

use crate::error::EvalError;
use crate::sparsity::Sparsity;

/// Optional user scaling (used when `nlp_scaling_method` is `user-scaling`).
#[derive(Clone, Debug, PartialEq)]
pub struct Scaling {
    pub objective: f64,
    pub variables: Option<Vec<f64>>,
    pub constraints: Option<Vec<f64>>,
}

/// A nonlinear program: min f(x) s.t. g_l ≤ g(x) ≤ g_u, x_l ≤ x ≤ x_u.
///
/// Structure methods are called once per solve; evaluation methods are
/// called many times and should not allocate. `new_x` is Ipopt's flag: false
/// means `x` is the same as in the previous evaluation call, so cached
/// intermediate values may be reused.
pub trait Nlp {
    fn num_variables(&self) -> usize;
    fn num_constraints(&self) -> usize;
    /// Infinite values mean "unbounded" (−∞ lower, +∞ upper).
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]);
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]);
    fn initial_point(&self, x: &mut [f64]);
    fn jacobian_sparsity(&self) -> Sparsity;
    /// Lower triangle of the Hessian of the Lagrangian; `None` means "no
    /// exact Hessian": the solver uses L-BFGS.
    fn hessian_sparsity(&self) -> Option<Sparsity>;
    fn scaling(&self) -> Option<Scaling> {
        None
    }

    fn objective(&mut self, x: &[f64], new_x: bool) -> Result<f64, EvalError>;
    fn gradient(&mut self, x: &[f64], new_x: bool, grad: &mut [f64]) -> Result<(), EvalError>;
    fn constraints(&mut self, x: &[f64], new_x: bool, g: &mut [f64]) -> Result<(), EvalError>;
    /// Values in the order of [`Nlp::jacobian_sparsity`].
    fn jacobian_values(
        &mut self,
        x: &[f64],
        new_x: bool,
        values: &mut [f64],
    ) -> Result<(), EvalError>;
    /// σ ∇²f + Σ λ_i ∇²g_i in the order of [`Nlp::hessian_sparsity`].
    fn hessian_values(
        &mut self,
        x: &[f64],
        new_x: bool,
        obj_factor: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        let _ = (x, new_x, obj_factor, lambda, values);
        Err(EvalError("no exact Hessian".into()))
    }
}

impl<P: Nlp + ?Sized> Nlp for &mut P {
    fn num_variables(&self) -> usize {
        (**self).num_variables()
    }
    fn num_constraints(&self) -> usize {
        (**self).num_constraints()
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        (**self).variable_bounds(lower, upper)
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        (**self).constraint_bounds(lower, upper)
    }
    fn initial_point(&self, x: &mut [f64]) {
        (**self).initial_point(x)
    }
    fn jacobian_sparsity(&self) -> Sparsity {
        (**self).jacobian_sparsity()
    }
    fn hessian_sparsity(&self) -> Option<Sparsity> {
        (**self).hessian_sparsity()
    }
    fn scaling(&self) -> Option<Scaling> {
        (**self).scaling()
    }
    fn objective(&mut self, x: &[f64], new_x: bool) -> Result<f64, EvalError> {
        (**self).objective(x, new_x)
    }
    fn gradient(&mut self, x: &[f64], new_x: bool, grad: &mut [f64]) -> Result<(), EvalError> {
        (**self).gradient(x, new_x, grad)
    }
    fn constraints(&mut self, x: &[f64], new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        (**self).constraints(x, new_x, g)
    }
    fn jacobian_values(
        &mut self,
        x: &[f64],
        new_x: bool,
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        (**self).jacobian_values(x, new_x, values)
    }
    fn hessian_values(
        &mut self,
        x: &[f64],
        new_x: bool,
        obj_factor: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        (**self).hessian_values(x, new_x, obj_factor, lambda, values)
    }
}
