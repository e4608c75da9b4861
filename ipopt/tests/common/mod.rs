//! Shared by the test binaries: forwarding `Nlp` methods of a wrapper
//! problem to its `inner` problem, so each wrapper writes only what it changes.

/// `forward_to_inner!(inner: objective, gradient, ...)` inside an `impl Nlp`
/// block defines each listed method as a call to `self.inner`.
#[macro_export]
macro_rules! forward_to_inner {
    ($f:ident: $($method:ident),+ $(,)?) => { $( forward_to_inner!(@one $f $method); )+ };
    (@one $f:ident num_variables) => {
        fn num_variables(&self) -> usize { self.$f.num_variables() }
    };
    (@one $f:ident num_constraints) => {
        fn num_constraints(&self) -> usize { self.$f.num_constraints() }
    };
    (@one $f:ident variable_bounds) => {
        fn variable_bounds(&self, l: &mut [f64], u: &mut [f64]) { self.$f.variable_bounds(l, u) }
    };
    (@one $f:ident constraint_bounds) => {
        fn constraint_bounds(&self, l: &mut [f64], u: &mut [f64]) { self.$f.constraint_bounds(l, u) }
    };
    (@one $f:ident initial_point) => {
        fn initial_point(&self, x: &mut [f64]) { self.$f.initial_point(x) }
    };
    (@one $f:ident jacobian_sparsity) => {
        fn jacobian_sparsity(&self) -> ipopt::Sparsity { self.$f.jacobian_sparsity() }
    };
    (@one $f:ident hessian_sparsity) => {
        fn hessian_sparsity(&self) -> Option<ipopt::Sparsity> { self.$f.hessian_sparsity() }
    };
    (@one $f:ident objective) => {
        fn objective(&mut self, x: &[f64], n: bool) -> Result<f64, ipopt::EvalError> {
            self.$f.objective(x, n)
        }
    };
    (@one $f:ident gradient) => {
        fn gradient(&mut self, x: &[f64], n: bool, g: &mut [f64]) -> Result<(), ipopt::EvalError> {
            self.$f.gradient(x, n, g)
        }
    };
    (@one $f:ident constraints) => {
        fn constraints(&mut self, x: &[f64], n: bool, g: &mut [f64]) -> Result<(), ipopt::EvalError> {
            self.$f.constraints(x, n, g)
        }
    };
    (@one $f:ident jacobian_values) => {
        fn jacobian_values(&mut self, x: &[f64], n: bool, v: &mut [f64]) -> Result<(), ipopt::EvalError> {
            self.$f.jacobian_values(x, n, v)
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
        ) -> Result<(), ipopt::EvalError> {
            self.$f.hessian_values(x, n, s, l, v)
        }
    };
}
