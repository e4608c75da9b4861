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
