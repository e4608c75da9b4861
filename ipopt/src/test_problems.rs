//! Classic small NLPs with published optima, for examples, tests and
//! benchmarks of this layer (Hock & Schittkowski, 1981, and two constructed
//! ones whose optimum follows by hand).

use crate::error::EvalError;
use crate::nlp::Nlp;
use crate::sparsity::Sparsity;

const INF: f64 = f64::INFINITY;

fn dense_lower(n: usize) -> Sparsity {
    let entries: Vec<_> = (0..n).flat_map(|i| (0..=i).map(move |j| (i, j))).collect();
    Sparsity::lower_triangular(n, &entries).expect("dense lower triangle is valid")
}

fn dense(rows: usize, cols: usize) -> Sparsity {
    let entries: Vec<_> = (0..rows)
        .flat_map(|i| (0..cols).map(move |j| (i, j)))
        .collect();
    Sparsity::new(rows, cols, &entries).expect("dense pattern is valid")
}

/// HS071: min x1 x4 (x1+x2+x3) + x3 s.t. x1x2x3x4 ≥ 25, Σx² = 40, 1 ≤ x ≤ 5.
/// f* = 17.0140173 at x* ≈ (1, 4.743, 3.8211, 1.3794).
#[derive(Clone, Debug)]
pub struct Hs071 {
    /// Fix x1 at this value (the optimum has x1 = 1, so 1.0 keeps f*).
    pub fixed_x1: Option<f64>,
    pub x0: [f64; 4],
}

impl Default for Hs071 {
    fn default() -> Self {
        Self {
            fixed_x1: None,
            x0: [1.0, 5.0, 5.0, 1.0],
        }
    }
}

impl Hs071 {
    pub const OPTIMUM: f64 = 17.014_017_3;
    pub const X_OPT: [f64; 4] = [1.0, 4.743, 3.8211, 1.3794];
}

impl Nlp for Hs071 {
    fn num_variables(&self) -> usize {
        4
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(1.0);
        upper.fill(5.0);
        if let Some(v) = self.fixed_x1 {
            lower[0] = v;
            upper[0] = v;
        }
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.copy_from_slice(&[25.0, 40.0]);
        upper.copy_from_slice(&[INF, 40.0]);
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.x0);
    }
    fn jacobian_sparsity(&self) -> Sparsity {
        dense(2, 4)
    }
    fn hessian_sparsity(&self) -> Option<Sparsity> {
        Some(dense_lower(4))
    }
    fn objective(&mut self, x: &[f64], _new_x: bool) -> Result<f64, EvalError> {
        Ok(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
    }
    fn gradient(&mut self, x: &[f64], _new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = x[3] * (2.0 * x[0] + x[1] + x[2]);
        g[1] = x[0] * x[3];
        g[2] = x[0] * x[3] + 1.0;
        g[3] = x[0] * (x[0] + x[1] + x[2]);
        Ok(())
    }
    fn constraints(&mut self, x: &[f64], _new_x: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = x[0] * x[1] * x[2] * x[3];
        g[1] = x.iter().map(|v| v * v).sum();
        Ok(())
    }
    fn jacobian_values(&mut self, x: &[f64], _new_x: bool, v: &mut [f64]) -> Result<(), EvalError> {
        v[..4].copy_from_slice(&[
            x[1] * x[2] * x[3],
            x[0] * x[2] * x[3],
            x[0] * x[1] * x[3],
            x[0] * x[1] * x[2],
        ]);
        for i in 0..4 {
            v[4 + i] = 2.0 * x[i];
        }
        Ok(())
    }
    fn hessian_values(
        &mut self,
        x: &[f64],
        _new_x: bool,
        sigma: f64,
        l: &[f64],
        v: &mut [f64],
    ) -> Result<(), EvalError> {
        // Dense lower triangle in row order: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0)..(3,3).
        v[0] = sigma * 2.0 * x[3] + 2.0 * l[1];
        v[1] = sigma * x[3] + l[0] * x[2] * x[3];
        v[2] = 2.0 * l[1];
        v[3] = sigma * x[3] + l[0] * x[1] * x[3];
        v[4] = l[0] * x[0] * x[3];
        v[5] = 2.0 * l[1];
        v[6] = sigma * (2.0 * x[0] + x[1] + x[2]) + l[0] * x[1] * x[2];
        v[7] = sigma * x[0] + l[0] * x[0] * x[2];
        v[8] = sigma * x[0] + l[0] * x[0] * x[1];
        v[9] = 2.0 * l[1];
        Ok(())
    }
}

/// HS007 (equality only): min ln(1+x1²) − x2 s.t. (1+x1²)² + x2² = 4.
/// f* = −√3 at (0, √3), from x0 = (2, 2).
#[derive(Clone, Debug, Default)]
pub struct Hs007;

impl Hs007 {
    pub const OPTIMUM: f64 = -1.732_050_807_568_877_2;
}

impl Nlp for Hs007 {
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        1
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(-INF);
        upper.fill(INF);
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower[0] = 4.0;
        upper[0] = 4.0;
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&[2.0, 2.0]);
    }
    fn jacobian_sparsity(&self) -> Sparsity {
        dense(1, 2)
    }
    fn hessian_sparsity(&self) -> Option<Sparsity> {
        Sparsity::lower_triangular(2, &[(0, 0), (1, 1)]).ok()
    }
    fn objective(&mut self, x: &[f64], _: bool) -> Result<f64, EvalError> {
        Ok((1.0 + x[0] * x[0]).ln() - x[1])
    }
    fn gradient(&mut self, x: &[f64], _: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = 2.0 * x[0] / (1.0 + x[0] * x[0]);
        g[1] = -1.0;
        Ok(())
    }
    fn constraints(&mut self, x: &[f64], _: bool, g: &mut [f64]) -> Result<(), EvalError> {
        let a = 1.0 + x[0] * x[0];
        g[0] = a * a + x[1] * x[1];
        Ok(())
    }
    fn jacobian_values(&mut self, x: &[f64], _: bool, v: &mut [f64]) -> Result<(), EvalError> {
        v[0] = 4.0 * x[0] * (1.0 + x[0] * x[0]);
        v[1] = 2.0 * x[1];
        Ok(())
    }
    fn hessian_values(
        &mut self,
        x: &[f64],
        _: bool,
        s: f64,
        l: &[f64],
        v: &mut [f64],
    ) -> Result<(), EvalError> {
        let a = 1.0 + x[0] * x[0];
        v[0] = s * 2.0 * (1.0 - x[0] * x[0]) / (a * a) + l[0] * (4.0 + 12.0 * x[0] * x[0]);
        v[1] = 2.0 * l[0];
        Ok(())
    }
}

/// HS001 with m = 0 (Rosenbrock, x2 ≥ −1.5): f* = 0 at (1, 1), x0 = (−2, 1).
#[derive(Clone, Debug, Default)]
pub struct Hs001;

impl Nlp for Hs001 {
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        0
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.copy_from_slice(&[-INF, -1.5]);
        upper.fill(INF);
    }
    fn constraint_bounds(&self, _: &mut [f64], _: &mut [f64]) {}
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&[-2.0, 1.0]);
    }
    fn jacobian_sparsity(&self) -> Sparsity {
        Sparsity::empty(0, 2)
    }
    fn hessian_sparsity(&self) -> Option<Sparsity> {
        Some(dense_lower(2))
    }
    fn objective(&mut self, x: &[f64], _: bool) -> Result<f64, EvalError> {
        Ok(100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2))
    }
    fn gradient(&mut self, x: &[f64], _: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = -400.0 * x[0] * (x[1] - x[0] * x[0]) - 2.0 * (1.0 - x[0]);
        g[1] = 200.0 * (x[1] - x[0] * x[0]);
        Ok(())
    }
    fn constraints(&mut self, _: &[f64], _: bool, _: &mut [f64]) -> Result<(), EvalError> {
        Ok(())
    }
    fn jacobian_values(&mut self, _: &[f64], _: bool, _: &mut [f64]) -> Result<(), EvalError> {
        Ok(())
    }
    fn hessian_values(
        &mut self,
        x: &[f64],
        _: bool,
        s: f64,
        _: &[f64],
        v: &mut [f64],
    ) -> Result<(), EvalError> {
        v[0] = s * (1200.0 * x[0] * x[0] - 400.0 * x[1] + 2.0);
        v[1] = s * (-400.0 * x[0]);
        v[2] = s * 200.0;
        Ok(())
    }
}

/// Two ranged rows: min (x1−3)² + (x2−½)² s.t. 0 ≤ x1+x2 ≤ 1, −1 ≤ x1−x2 ≤ 1.
/// Both upper ends are strictly active (λ = 2.5, 1.5) at x* = (1, 0), f* = 4.25.
#[derive(Clone, Debug, Default)]
pub struct RangedQp;

impl Nlp for RangedQp {
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(-10.0);
        upper.fill(10.0);
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.copy_from_slice(&[0.0, -1.0]);
        upper.copy_from_slice(&[1.0, 1.0]);
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.fill(0.0);
    }
    fn jacobian_sparsity(&self) -> Sparsity {
        dense(2, 2)
    }
    fn hessian_sparsity(&self) -> Option<Sparsity> {
        Sparsity::lower_triangular(2, &[(0, 0), (1, 1)]).ok()
    }
    fn objective(&mut self, x: &[f64], _: bool) -> Result<f64, EvalError> {
        Ok((x[0] - 3.0).powi(2) + (x[1] - 0.5).powi(2))
    }
    fn gradient(&mut self, x: &[f64], _: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = 2.0 * (x[0] - 3.0);
        g[1] = 2.0 * (x[1] - 0.5);
        Ok(())
    }
    fn constraints(&mut self, x: &[f64], _: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = x[0] + x[1];
        g[1] = x[0] - x[1];
        Ok(())
    }
    fn jacobian_values(&mut self, _: &[f64], _: bool, v: &mut [f64]) -> Result<(), EvalError> {
        v.copy_from_slice(&[1.0, 1.0, 1.0, -1.0]);
        Ok(())
    }
    fn hessian_values(
        &mut self,
        _: &[f64],
        _: bool,
        s: f64,
        _: &[f64],
        v: &mut [f64],
    ) -> Result<(), EvalError> {
        v[0] = 2.0 * s;
        v[1] = 2.0 * s;
        Ok(())
    }
}

/// Locally infeasible: min x² s.t. x² + 1 ≤ 0 (no real x satisfies it).
#[derive(Clone, Debug, Default)]
pub struct Infeasible;

impl Nlp for Infeasible {
    fn num_variables(&self) -> usize {
        1
    }
    fn num_constraints(&self) -> usize {
        1
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower[0] = -INF;
        upper[0] = INF;
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower[0] = -INF;
        upper[0] = 0.0;
    }
    fn initial_point(&self, x: &mut [f64]) {
        x[0] = 1.0;
    }
    fn jacobian_sparsity(&self) -> Sparsity {
        dense(1, 1)
    }
    fn hessian_sparsity(&self) -> Option<Sparsity> {
        Some(dense_lower(1))
    }
    fn objective(&mut self, x: &[f64], _: bool) -> Result<f64, EvalError> {
        Ok(x[0] * x[0])
    }
    fn gradient(&mut self, x: &[f64], _: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = 2.0 * x[0];
        Ok(())
    }
    fn constraints(&mut self, x: &[f64], _: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = x[0] * x[0] + 1.0;
        Ok(())
    }
    fn jacobian_values(&mut self, x: &[f64], _: bool, v: &mut [f64]) -> Result<(), EvalError> {
        v[0] = 2.0 * x[0];
        Ok(())
    }
    fn hessian_values(
        &mut self,
        _: &[f64],
        _: bool,
        s: f64,
        l: &[f64],
        v: &mut [f64],
    ) -> Result<(), EvalError> {
        v[0] = 2.0 * s + 2.0 * l[0];
        Ok(())
    }
}

fn diagonal(n: usize) -> Sparsity {
    let entries: Vec<_> = (0..n).map(|i| (i, i)).collect();
    Sparsity::lower_triangular(n, &entries).expect("diagonal is valid")
}

/// HS013: min (x1−2)² + x2² s.t. (1−x1)³ − x2 ≥ 0, x ≥ 0; f* = 1 at (1, 0), from
/// x0 = (−2, −2). The constraint qualification fails at x*: Ipopt converges slowly.
/// Same n, m and sparsity as [`Hs007`] (dense 1×2 Jacobian, diagonal Hessian).
#[derive(Clone, Debug, Default)]
pub struct Hs013;

impl Hs013 {
    pub const OPTIMUM: f64 = 1.0;
}

impl Nlp for Hs013 {
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        1
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(0.0);
        upper.fill(INF);
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower[0] = 0.0;
        upper[0] = INF;
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&[-2.0, -2.0]);
    }
    fn jacobian_sparsity(&self) -> Sparsity {
        dense(1, 2)
    }
    fn hessian_sparsity(&self) -> Option<Sparsity> {
        Some(diagonal(2))
    }
    fn objective(&mut self, x: &[f64], _: bool) -> Result<f64, EvalError> {
        Ok((x[0] - 2.0).powi(2) + x[1] * x[1])
    }
    fn gradient(&mut self, x: &[f64], _: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = 2.0 * (x[0] - 2.0);
        g[1] = 2.0 * x[1];
        Ok(())
    }
    fn constraints(&mut self, x: &[f64], _: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = (1.0 - x[0]).powi(3) - x[1];
        Ok(())
    }
    fn jacobian_values(&mut self, x: &[f64], _: bool, v: &mut [f64]) -> Result<(), EvalError> {
        v[0] = -3.0 * (1.0 - x[0]).powi(2);
        v[1] = -1.0;
        Ok(())
    }
    fn hessian_values(
        &mut self,
        x: &[f64],
        _: bool,
        s: f64,
        l: &[f64],
        v: &mut [f64],
    ) -> Result<(), EvalError> {
        v[0] = 2.0 * s + l[0] * 6.0 * (1.0 - x[0]);
        v[1] = 2.0 * s;
        Ok(())
    }
}

/// HS021: min x1²/100 + x2² − 100 s.t. 10x1 − x2 ≥ 10, 2 ≤ x1 ≤ 50, −50 ≤ x2 ≤ 50;
/// f* = −99.96 at (2, 0), from x0 = (−1, −1). Same sparsity as [`Hs007`].
#[derive(Clone, Debug, Default)]
pub struct Hs021;

impl Hs021 {
    pub const OPTIMUM: f64 = -99.96;
}

impl Nlp for Hs021 {
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        1
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.copy_from_slice(&[2.0, -50.0]);
        upper.copy_from_slice(&[50.0, 50.0]);
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower[0] = 10.0;
        upper[0] = INF;
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&[-1.0, -1.0]);
    }
    fn jacobian_sparsity(&self) -> Sparsity {
        dense(1, 2)
    }
    fn hessian_sparsity(&self) -> Option<Sparsity> {
        Some(diagonal(2))
    }
    fn objective(&mut self, x: &[f64], _: bool) -> Result<f64, EvalError> {
        Ok(0.01 * x[0] * x[0] + x[1] * x[1] - 100.0)
    }
    fn gradient(&mut self, x: &[f64], _: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = 0.02 * x[0];
        g[1] = 2.0 * x[1];
        Ok(())
    }
    fn constraints(&mut self, x: &[f64], _: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = 10.0 * x[0] - x[1];
        Ok(())
    }
    fn jacobian_values(&mut self, _: &[f64], _: bool, v: &mut [f64]) -> Result<(), EvalError> {
        v.copy_from_slice(&[10.0, -1.0]);
        Ok(())
    }
    fn hessian_values(
        &mut self,
        _: &[f64],
        _: bool,
        s: f64,
        _: &[f64],
        v: &mut [f64],
    ) -> Result<(), EvalError> {
        v[0] = 0.02 * s;
        v[1] = 2.0 * s;
        Ok(())
    }
}

/// Infeasible inside a box: min x1 + x2 s.t. x1 x2 ≥ 2, 0 ≤ x ≤ 1 (x1 x2 ≤ 1 there).
/// Ipopt needs its restoration phase to declare it infeasible.
#[derive(Clone, Debug, Default)]
pub struct InfeasibleBox;

impl Nlp for InfeasibleBox {
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        1
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower.fill(0.0);
        upper.fill(1.0);
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower[0] = 2.0;
        upper[0] = INF;
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&[0.5, 0.5]);
    }
    fn jacobian_sparsity(&self) -> Sparsity {
        dense(1, 2)
    }
    fn hessian_sparsity(&self) -> Option<Sparsity> {
        Some(dense_lower(2))
    }
    fn objective(&mut self, x: &[f64], _: bool) -> Result<f64, EvalError> {
        Ok(x[0] + x[1])
    }
    fn gradient(&mut self, _: &[f64], _: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g.fill(1.0);
        Ok(())
    }
    fn constraints(&mut self, x: &[f64], _: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = x[0] * x[1];
        Ok(())
    }
    fn jacobian_values(&mut self, x: &[f64], _: bool, v: &mut [f64]) -> Result<(), EvalError> {
        v.copy_from_slice(&[x[1], x[0]]);
        Ok(())
    }
    fn hessian_values(
        &mut self,
        _: &[f64],
        _: bool,
        _: f64,
        l: &[f64],
        v: &mut [f64],
    ) -> Result<(), EvalError> {
        v.copy_from_slice(&[0.0, l[0], 0.0]);
        Ok(())
    }
}

/// A problem with its bounds replaced: `x_l`, `x_u`, `g_l`, `g_u` override the inner
/// problem's where `Some` (±∞ allowed). Everything else is the inner problem's.
#[derive(Clone, Debug, Default)]
pub struct Rebound<P> {
    pub inner: P,
    pub x_l: Vec<Option<f64>>,
    pub x_u: Vec<Option<f64>>,
    pub g_l: Vec<Option<f64>>,
    pub g_u: Vec<Option<f64>>,
}

impl<P: Nlp> Rebound<P> {
    /// No override yet.
    pub fn new(inner: P) -> Self {
        let (n, m) = (inner.num_variables(), inner.num_constraints());
        Self {
            inner,
            x_l: vec![None; n],
            x_u: vec![None; n],
            g_l: vec![None; m],
            g_u: vec![None; m],
        }
    }
}

fn overlay(values: &mut [f64], overrides: &[Option<f64>]) {
    for (v, o) in values.iter_mut().zip(overrides) {
        if let Some(o) = o {
            *v = *o;
        }
    }
}

impl<P: Nlp> Nlp for Rebound<P> {
    crate::forward_to_inner!(inner: num_variables, num_constraints, initial_point,
        jacobian_sparsity, hessian_sparsity, scaling, objective, gradient, constraints,
        jacobian_values, hessian_values);
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        self.inner.variable_bounds(lower, upper);
        overlay(lower, &self.x_l);
        overlay(upper, &self.x_u);
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        self.inner.constraint_bounds(lower, upper);
        overlay(lower, &self.g_l);
        overlay(upper, &self.g_u);
    }
}

/// A re-solve sequence on one solver: set `before`, solve `first`, set `between`, solve
/// `second`. A fresh solver with the same options must give the same result for `second`.
pub struct Sequence {
    pub name: String,
    pub before: Vec<(&'static str, &'static str)>,
    pub first: Box<dyn Nlp + Send>,
    pub between: Vec<(&'static str, &'static str)>,
    pub second: Box<dyn Nlp + Send>,
}

fn hs007_x2_at_most(upper: f64) -> Rebound<Hs007> {
    let mut p = Rebound::new(Hs007);
    p.x_u[1] = Some(upper);
    p
}

fn hs071_fixed() -> Hs071 {
    Hs071 {
        fixed_x1: Some(1.0),
        ..Hs071::default()
    }
}

fn sequence(
    name: &str,
    first: impl Nlp + Send + 'static,
    between: Vec<(&'static str, &'static str)>,
    second: impl Nlp + Send + 'static,
) -> Sequence {
    Sequence {
        name: name.to_owned(),
        before: vec![],
        first: Box::new(first),
        between,
        second: Box::new(second),
    }
}

/// The six same-structure sequences that once returned wrong answers (issue 13).
pub fn same_structure_sequences() -> Vec<Sequence> {
    vec![
        sequence("HS007→HS013", Hs007, vec![], Hs013),
        sequence("HS007→HS021", Hs007, vec![], Hs021),
        sequence("HS021→HS007", Hs021, vec![], Hs007),
        sequence("HS013→HS007", Hs013, vec![], Hs007),
        sequence("HS071 fixed→HS071", hs071_fixed(), vec![], Hs071::default()),
        sequence("HS007→HS007 x2≤1.5", Hs007, vec![], hs007_x2_at_most(1.5)),
    ]
}

type Factory = fn() -> Box<dyn Nlp + Send>;

/// Every classic problem here, by name (for sequence tests and tables).
pub fn classics() -> Vec<(&'static str, Factory)> {
    vec![
        ("HS071", || Box::new(Hs071::default())),
        ("HS071 fixed", || Box::new(hs071_fixed())),
        ("HS007", || Box::new(Hs007)),
        ("HS007 x2≤1.5", || Box::new(hs007_x2_at_most(1.5))),
        ("HS001", || Box::new(Hs001)),
        ("HS013", || Box::new(Hs013)),
        ("HS021", || Box::new(Hs021)),
        ("RangedQP", || Box::new(RangedQp)),
        ("Infeasible", || Box::new(Infeasible)),
        ("InfeasibleBox", || Box::new(InfeasibleBox)),
    ]
}

/// Each classic solved, then re-solved after switching the Hessian mode (both ways).
pub fn hessian_switch_sequences() -> Vec<Sequence> {
    let mut out = Vec::new();
    for (name, make) in classics() {
        for (from, to) in [("exact", "limited-memory"), ("limited-memory", "exact")] {
            out.push(Sequence {
                name: format!("{name} {from}→{to}"),
                before: vec![("hessian_approximation", from)],
                first: make(),
                between: vec![("hessian_approximation", to)],
                second: make(),
            });
        }
    }
    out
}
