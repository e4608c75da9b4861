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
    PIVOT_CANCELLATION_TOL, SOLVE_BACKWARD_TOL,
};

/// A pivot that cancels is retried this many times per factorisation, each
/// time with the failing node moved past its neighbours (a new symbolic
/// factorisation, kept for later factorisations), before MUMPS takes over.
pub const MAX_DELAYS_PER_FACTORIZATION: usize = 4;

/// A delay is refused if it would make L this many times denser than the
/// first analysis did.
pub const MAX_FILL_GROWTH: usize = 3;

/// Symbolic analysis plus numeric factors of one structure.
pub struct KktSolver {
    symbolic: Symbolic,
    factor: Factor,
    entries: Vec<(usize, usize)>,
    graph: ordering::Graph,
    partner: Vec<usize>,
    first_fill: usize,
    delays: usize,
}

impl KktSolver {
    /// Analyses the structure of 1-based triangle triplets (duplicates are
    /// summed). `values` are the matrix at analysis time: nodes whose summed
    /// diagonal is zero there are ordered after a matched neighbour.
    pub fn analyse(
        n: usize,
        rows: &[i32],
        cols: &[i32],
        values: &[f64],
    ) -> Result<KktSolver, AnalysisError> {
        let entries = ldl::zero_based_entries(n, rows, cols)?;
        let mut diagonal = vec![0.0f64; n];
        for (&(r, c), &v) in entries.iter().zip(values) {
            if r == c {
                diagonal[r] += v;
            }
        }
        let zero: Vec<bool> = diagonal.iter().map(|&d| d == 0.0).collect();
        let graph = ordering::Graph::from_entries(n, &entries);
        let (order, partner) = ordering::kkt_order(&graph, &zero).ok_or(AnalysisError::Ordering)?;
        let symbolic = Symbolic::with_order(n, &entries, order);
        let factor = Factor::new(&symbolic);
        let first_fill = symbolic.factor_nonzeros();
        Ok(KktSolver {
            symbolic,
            factor,
            entries,
            graph,
            partner,
            first_fill,
            delays: 0,
        })
    }

    /// Numeric factorisation of `values` (same triplet order as analysed);
    /// returns the number of negative eigenvalues. A cancelled pivot is
    /// retried in a delayed order (see `MAX_DELAYS_PER_FACTORIZATION`); the
    /// error is the last refusal.
    pub fn factor(&mut self, values: &[f64]) -> Result<usize, FactorError> {
        let mut attempt = 0;
        loop {
            match self.factor.factor(&self.symbolic, values) {
                Ok(()) => return Ok(self.factor.negative_pivots()),
                Err(FactorError::UntrustedPivot { column, .. })
                    if attempt < MAX_DELAYS_PER_FACTORIZATION && self.delay(column) =>
                {
                    attempt += 1;
                }
                Err(e) => return Err(e),
            }
        }
    }

    /// Re-analyses with the node at elimination position `column` delayed;
    /// false if that is impossible or would fill L too much.
    fn delay(&mut self, column: usize) -> bool {
        let v = self.symbolic.order()[column];
        let Some(order) = ordering::delayed(&self.graph, self.symbolic.order(), &self.partner, v)
        else {
            return false;
        };
        let symbolic = Symbolic::with_order(self.symbolic.dim(), &self.entries, order);
        if symbolic.factor_nonzeros() > MAX_FILL_GROWTH * self.first_fill.max(1) {
            return false;
        }
        let tol = self.factor.pivot_tolerance();
        self.factor = Factor::new(&symbolic);
        self.factor.set_pivot_tolerance(tol);
        self.symbolic = symbolic;
        self.delays += 1;
        true
    }

    /// Re-analyses made by delayed pivots since the structure was analysed.
    pub fn delays(&self) -> usize {
        self.delays
    }

    /// Solves in place with the last successful factorisation.
    pub fn solve(&mut self, rhs: &mut [f64]) -> SolveReport {
        self.factor.solve(&self.symbolic, rhs)
    }

    /// Replaces `PIVOT_CANCELLATION_TOL` (for measurements and tests).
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
