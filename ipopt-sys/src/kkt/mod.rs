//! The native KKT solver: a sparse LDLᵀ with 1×1 pivots in a KKT-aware AMD
//! order, behind the shim's `dmumps_c` interposition (see `shim/` and
//! `docs/kkt-solver.md`). Ipopt keeps talking to "MUMPS"; the shim answers
//! its analysis, factorisation and solve calls with this solver when it is
//! selected, and hands a factorisation it does not trust (a zero or
//! cancelled pivot that cannot open a 2×2 block, a solve whose refinement
//! does not converge, a raised pivot tolerance) to the real MUMPS.

pub mod dump;
mod ffi;
mod ldl;
mod ordering;

pub use ffi::native_backend;
pub use ldl::{
    AnalysisError, Factor, FactorError, SolveReport, Symbolic, MAX_REFINEMENT_STEPS,
    PIVOT_ROUNDING_FACTOR, SOLVE_BACKWARD_TOL,
};

/// Symbolic analysis plus numeric factors of one structure.
pub struct KktSolver {
    symbolic: Symbolic,
    factor: Factor,
}

impl KktSolver {
    /// Analyses the structure of 1-based triangle triplets (duplicates are
    /// summed). `values` are the matrix at analysis time: nodes whose summed
    /// diagonal is zero there are ordered after a neighbour.
    pub fn analyse(
        n: usize,
        rows: &[i32],
        cols: &[i32],
        values: &[f64],
    ) -> Result<KktSolver, AnalysisError> {
        let mut diagonal = vec![0.0f64; n];
        for ((&r, &c), &v) in rows.iter().zip(cols).zip(values) {
            if r == c && r >= 1 && (r as usize) <= n {
                diagonal[r as usize - 1] += v;
            }
        }
        let zero: Vec<bool> = diagonal.iter().map(|&d| d == 0.0).collect();
        let symbolic = Symbolic::analyse(n, rows, cols, &zero)?;
        let factor = Factor::new(&symbolic);
        Ok(KktSolver { symbolic, factor })
    }

    /// Numeric factorisation of `values` (same triplet order as analysed);
    /// returns the number of negative eigenvalues.
    pub fn factor(&mut self, values: &[f64]) -> Result<usize, FactorError> {
        self.factor.factor(&self.symbolic, values)?;
        Ok(self.factor.negative_pivots())
    }

    /// Solves in place with the last successful factorisation.
    pub fn solve(&mut self, rhs: &mut [f64]) -> SolveReport {
        self.factor.solve(&self.symbolic, rhs)
    }

    /// A fixed relative pivot tolerance instead of the rounding bound of
    /// `PIVOT_ROUNDING_FACTOR` (for measurements and tests).
    pub fn set_pivot_tolerance(&mut self, tol: f64) {
        self.factor.set_pivot_tolerance(tol);
    }

    /// 2×2 pivots taken in the last factorisation.
    pub fn two_by_two_pivots(&self) -> usize {
        self.factor.two_by_two_pivots()
    }

    pub fn dim(&self) -> usize {
        self.symbolic.dim()
    }

    pub fn triplets(&self) -> usize {
        self.symbolic.triplets()
    }

    /// Nonzeros of L below the diagonal.
    pub fn factor_nonzeros(&self) -> usize {
        self.symbolic.factor_nonzeros()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lower-triangle triplets (1-based) of a dense symmetric matrix.
    fn triplets(a: &[&[f64]]) -> (Vec<i32>, Vec<i32>, Vec<f64>) {
        let (mut r, mut c, mut v) = (Vec::new(), Vec::new(), Vec::new());
        for (i, row) in a.iter().enumerate() {
            for (j, &x) in row.iter().enumerate().take(i + 1) {
                r.push(i as i32 + 1);
                c.push(j as i32 + 1);
                v.push(x);
            }
        }
        (r, c, v)
    }

    #[test]
    fn zero_pivot_with_its_parent_becomes_a_2x2_pivot() {
        // [[0, 2], [2, 0]]: eigenvalues ±2; no 1×1 pivot order exists.
        let (r, c, v) = triplets(&[&[0.0, 2.0], &[2.0, 0.0]]);
        let mut s = KktSolver::analyse(2, &r, &c, &v).unwrap();
        assert_eq!(s.factor(&v), Ok(1));
        assert_eq!(s.two_by_two_pivots(), 1);
        let mut x = [4.0, 2.0];
        assert!(s.solve(&mut x).converged);
        assert!(
            (x[0] - 1.0).abs() < 1e-15 && (x[1] - 2.0).abs() < 1e-15,
            "{x:?}"
        );
        // [[-3, 1], [1, -1]] (both eigenvalues negative) needs no block.
        let (r, c, v) = triplets(&[&[-3.0, 1.0], &[1.0, -1.0]]);
        let mut s = KktSolver::analyse(2, &r, &c, &v).unwrap();
        assert_eq!(s.factor(&v), Ok(2));
        assert_eq!(s.two_by_two_pivots(), 0);
    }

    #[test]
    fn cancelled_pivot_with_its_parent_becomes_a_2x2_pivot() {
        // [[0.1, 0.3, 0], [0.3, 0.9, 1], [0, 1, 0]]: the second pivot
        // 0.9 − 0.3·(0.3/0.1) is 0 in exact arithmetic and 1.1e-16 (rounding
        // noise) in floating point; paired with row 3 it is the block
        // [[≈0, 1], [1, 0]]. det A = −0.1 and trace 1: one negative eigenvalue.
        let a: [&[f64]; 3] = [&[0.1, 0.3, 0.0], &[0.3, 0.9, 1.0], &[0.0, 1.0, 0.0]];
        let (r, c, v) = triplets(&a);
        let mut s = KktSolver::analyse(3, &r, &c, &v).unwrap();
        // A fixed 1e-10 tolerance (the rounding bound also refuses it).
        s.set_pivot_tolerance(1e-10);
        assert_eq!(s.factor(&v), Ok(1));
        assert_eq!(s.two_by_two_pivots(), 1);
        let want = [1.0, 2.0, 3.0];
        let mut x: Vec<f64> = a
            .iter()
            .map(|row| row.iter().zip(&want).map(|(p, q)| p * q).sum())
            .collect();
        assert!(s.solve(&mut x).converged);
        for (got, want) in x.iter().zip(want) {
            assert!((got - want).abs() < 1e-12, "{x:?}");
        }
    }

    #[test]
    fn nan_right_hand_side_does_not_converge() {
        let (r, c, v) = triplets(&[&[4.0, 1.0], &[1.0, -3.0]]);
        let mut s = KktSolver::analyse(2, &r, &c, &v).unwrap();
        assert_eq!(s.factor(&v), Ok(1));
        let mut x = [f64::NAN, 1.0];
        assert!(!s.solve(&mut x).converged);
    }

    #[test]
    fn singular_2x2_block_is_refused() {
        // [[0, 0], [0, 0]] plus structure: no trustworthy block.
        let (r, c, _) = triplets(&[&[0.0, 1.0], &[1.0, 0.0]]);
        let zeros = vec![0.0; r.len()];
        let mut s = KktSolver::analyse(2, &r, &c, &zeros).unwrap();
        assert!(matches!(
            s.factor(&zeros),
            Err(FactorError::UntrustedPivot { .. })
        ));
        // Rank one: [[1, 1], [1, 1]] (1×1 pivot 1, then 0 refused; no
        // parent after the last pivot).
        let (r, c, v) = triplets(&[&[1.0, 1.0], &[1.0, 1.0]]);
        let mut s = KktSolver::analyse(2, &r, &c, &v).unwrap();
        assert!(s.factor(&v).is_err());
    }
}
