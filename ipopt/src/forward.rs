//! Forwarding [`Nlp`](crate::Nlp) methods of a wrapper problem to a field, so each wrapper
//! writes only what it changes: written once, for this crate's wrappers, its tests and the
//! problems built on it.

/// `forward_to_inner!(inner: objective, gradient, ...)` inside an `impl Nlp` block defines
/// each listed method as the same call on `self.inner` (any field name works). Calls are
/// fully qualified, so the field may be a problem or a `&mut` to one.
#[macro_export]
macro_rules! forward_to_inner {
    ($f:ident: $($method:ident),+ $(,)?) => { $( $crate::forward_to_inner!(@one $f $method); )+ };
    (@one $f:ident num_variables) => {
        fn num_variables(&self) -> usize { $crate::Nlp::num_variables(&self.$f) }
    };
    (@one $f:ident num_constraints) => {
        fn num_constraints(&self) -> usize { $crate::Nlp::num_constraints(&self.$f) }
    };
    (@one $f:ident variable_bounds) => {
        fn variable_bounds(&self, l: &mut [f64], u: &mut [f64]) {
            $crate::Nlp::variable_bounds(&self.$f, l, u)
        }
    };
    (@one $f:ident constraint_bounds) => {
        fn constraint_bounds(&self, l: &mut [f64], u: &mut [f64]) {
            $crate::Nlp::constraint_bounds(&self.$f, l, u)
        }
    };
    (@one $f:ident initial_point) => {
        fn initial_point(&self, x: &mut [f64]) { $crate::Nlp::initial_point(&self.$f, x) }
    };
    (@one $f:ident jacobian_sparsity) => {
        fn jacobian_sparsity(&self) -> $crate::Sparsity {
            $crate::Nlp::jacobian_sparsity(&self.$f)
        }
    };
    (@one $f:ident hessian_sparsity) => {
        fn hessian_sparsity(&self) -> Option<$crate::Sparsity> {
            $crate::Nlp::hessian_sparsity(&self.$f)
        }
    };
    (@one $f:ident scaling) => {
        fn scaling(&self) -> Option<$crate::Scaling> { $crate::Nlp::scaling(&self.$f) }
    };
    (@one $f:ident objective) => {
        fn objective(&mut self, x: &[f64], n: bool) -> Result<f64, $crate::EvalError> {
            $crate::Nlp::objective(&mut self.$f, x, n)
        }
    };
    (@one $f:ident gradient) => {
        fn gradient(&mut self, x: &[f64], n: bool, g: &mut [f64]) -> Result<(), $crate::EvalError> {
            $crate::Nlp::gradient(&mut self.$f, x, n, g)
        }
    };
    (@one $f:ident constraints) => {
        fn constraints(&mut self, x: &[f64], n: bool, g: &mut [f64]) -> Result<(), $crate::EvalError> {
            $crate::Nlp::constraints(&mut self.$f, x, n, g)
        }
    };
    (@one $f:ident jacobian_values) => {
        fn jacobian_values(
            &mut self,
            x: &[f64],
            n: bool,
            v: &mut [f64],
        ) -> Result<(), $crate::EvalError> {
            $crate::Nlp::jacobian_values(&mut self.$f, x, n, v)
        }
    };
    (@one $f:ident hessian_values) => {
        fn hessian_values(
            &mut self,
            x: &[f64],
            n: bool,
            s: f64,
            l: &[f64],
            v: &mut [f64],
        ) -> Result<(), $crate::EvalError> {
            $crate::Nlp::hessian_values(&mut self.$f, x, n, s, l, v)
        }
    };
}
