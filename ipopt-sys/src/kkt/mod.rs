//! The native KKT solver: a sparse LDLᵀ with 1×1 pivots in a KKT-aware AMD
//! order, behind the shim's `dmumps_c` interposition (see `shim/` and
//! `docs/kkt-solver.md`). Ipopt keeps talking to "MUMPS"; the shim answers
//! its analysis, factorisation and solve calls with this solver when it is
//! selected, and hands a factorisation it does not trust (a pivot lost to
//! cancellation, a solve whose refinement does not converge, a raised pivot
//! tolerance) to the real MUMPS.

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
