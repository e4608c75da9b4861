//! Sparse LDLᵀ with 1×1 pivots in a fixed order (T. Davis's up-looking LDL),
//! split into a symbolic phase (once per structure: ordering, elimination
//! tree, column counts, every buffer) and numeric phases that allocate
//! nothing. No pivoting: a pivot whose value is lost to cancellation makes
//! the factorisation fail, and the caller falls back to MUMPS.

use super::ordering::{kkt_order, Graph};

const NONE: usize = usize::MAX;

/// A pivot d_k = a_kk − Σ_j l_kj² d_j (m_k terms) is trusted only if
/// |d_k| > PIVOT_ROUNDING_FACTOR · m_k · ε · (|a_kk| + Σ_j l_kj²|d_j|): the
/// bracket is the diagonal of |L||D||Lᵀ| (the growth of the factorisation),
/// m_k·ε times it bounds d_k's own rounding error, so a trusted pivot is at
/// least ten times its error bound and its sign is not an artefact of the
/// arithmetic. Sylvester's law then gives the exact inertia of the computed
/// L D Lᵀ = A + E, |E| ≲ m·ε·(|A| + |L||D||Lᵀ|); like MUMPS's threshold
/// pivoting this bounds E, it does not prove A's inertia equal to A + E's.
/// (A fixed 1e-10 relative tolerance sent 15-20 % of P0/MPC factorisations
/// to MUMPS, 1e-12 6 %; see docs/kkt-solver.md.)
pub const PIVOT_ROUNDING_FACTOR: f64 = 10.0;

/// Backward error a solve must reach, ‖b − Ax‖∞ / (‖A‖∞‖x‖∞ + ‖b‖∞).
pub const SOLVE_BACKWARD_TOL: f64 = 1e-12;

/// Refinement steps a solve may take to reach `SOLVE_BACKWARD_TOL`.
pub const MAX_REFINEMENT_STEPS: usize = 3;

/// Why the structure cannot be analysed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum AnalysisError {
    /// An index is outside 1..=n.
    IndexOutOfRange { entry: usize },
    /// The ordering failed (AMD rejected the pattern).
    Ordering,
}

/// Why a numeric factorisation was refused (the caller uses MUMPS instead).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FactorError {
    /// Pivot `column` (in elimination order) is zero or lost to cancellation.
    UntrustedPivot {
        column: usize,
        pivot: f64,
        magnitude: f64,
    },
    /// A value is NaN or infinite.
    NotFinite,
}

/// Structure of one KKT matrix given as 1-based lower- or upper-triangle
/// triplets with duplicates (Ipopt's format for MUMPS), analysed once.
pub struct Symbolic {
    n: usize,
    /// Elimination position → original index, and the inverse.
    perm: Vec<usize>,
    iperm: Vec<usize>,
    /// Upper triangle of P A Pᵀ in compressed columns (duplicates merged).
    cp: Vec<usize>,
    ci: Vec<usize>,
    /// Triplet k → its slot in the compressed values.
    slot: Vec<usize>,
    parent: Vec<usize>,
    lp: Vec<usize>,
}

impl Symbolic {
    /// `zero_diagonal[v]`: node v's diagonal is zero in the matrix at hand
    /// (constraint rows with δ_c = 0); such nodes are ordered after a
    /// neighbour (see `ordering`).
    pub fn analyse(
        n: usize,
        rows: &[i32],
        cols: &[i32],
        zero_diagonal: &[bool],
    ) -> Result<Symbolic, AnalysisError> {
        let mut entries = Vec::with_capacity(rows.len());
        for (k, (&r, &c)) in rows.iter().zip(cols).enumerate() {
            let ok = |x: i32| x >= 1 && (x as usize) <= n;
            if !ok(r) || !ok(c) {
                return Err(AnalysisError::IndexOutOfRange { entry: k });
            }
            entries.push((r as usize - 1, c as usize - 1));
        }
        let graph = Graph::from_entries(n, &entries);
        let perm = kkt_order(&graph, zero_diagonal).ok_or(AnalysisError::Ordering)?;
        let mut iperm = vec![0usize; n];
        for (new, &old) in perm.iter().enumerate() {
            iperm[old] = new;
        }
        // Permuted upper-triangle positions (column = the later of the two),
        // bucketed by column, each column sorted by row and merged; every
        // diagonal gets a slot so that the numeric phase can rely on one.
        let upper: Vec<(usize, usize)> = entries
            .iter()
            .map(|&(r, c)| {
                let (a, b) = (iperm[r], iperm[c]);
                (a.max(b), a.min(b))
            })
            .collect();
        let mut start = vec![0usize; n + 1];
        for &(col, _) in &upper {
            start[col + 1] += 1;
        }
        for j in 0..n {
            start[j + 1] += start[j] + 1; // + the diagonal
        }
        let mut bucket = vec![(0usize, usize::MAX); start[n]];
        let mut next: Vec<usize> = start[..n].to_vec();
        for j in 0..n {
            bucket[next[j]] = (j, NONE);
            next[j] += 1;
        }
        for (k, &(col, row)) in upper.iter().enumerate() {
            bucket[next[col]] = (row, k);
            next[col] += 1;
        }
        let mut cp = vec![0usize; n + 1];
        let mut ci = Vec::with_capacity(bucket.len());
        let mut slot = vec![0usize; entries.len()];
        for j in 0..n {
            let column = &mut bucket[start[j]..start[j + 1]];
            column.sort_unstable();
            let mut last = NONE;
            for &(row, k) in column.iter() {
                if row != last {
                    ci.push(row);
                    last = row;
                }
                if k != NONE {
                    slot[k] = ci.len() - 1;
                }
            }
            cp[j + 1] = ci.len();
        }
        let (parent, lp) = elimination_tree(n, &cp, &ci);
        Ok(Symbolic {
            n,
            perm,
            iperm,
            cp,
            ci,
            slot,
            parent,
            lp,
        })
    }

    pub fn dim(&self) -> usize {
        self.n
    }

    pub fn triplets(&self) -> usize {
        self.slot.len()
    }

    /// Nonzeros of L below the diagonal.
    pub fn factor_nonzeros(&self) -> usize {
        self.lp[self.n]
    }

    /// Elimination position of original (0-based) index `v`.
    pub fn position(&self, v: usize) -> usize {
        self.iperm[v]
    }
}

/// Elimination tree and column pointers of L (Davis's ldl_symbolic).
fn elimination_tree(n: usize, cp: &[usize], ci: &[usize]) -> (Vec<usize>, Vec<usize>) {
    let mut parent = vec![NONE; n];
    let mut flag = vec![NONE; n];
    let mut count = vec![0usize; n];
    for k in 0..n {
        flag[k] = k;
        for &row in &ci[cp[k]..cp[k + 1]] {
            let mut i = row;
            while i < k && flag[i] != k {
                if parent[i] == NONE {
                    parent[i] = k;
                }
                count[i] += 1;
                flag[i] = k;
                i = parent[i];
            }
        }
    }
    let mut lp = vec![0usize; n + 1];
    for k in 0..n {
        lp[k + 1] = lp[k] + count[k];
    }
    (parent, lp)
}

/// Numeric factors and every work array, sized by the symbolic phase.
pub struct Factor {
    /// Values of P A Pᵀ's upper triangle (kept for the residuals).
    cx: Vec<f64>,
    li: Vec<usize>,
    lx: Vec<f64>,
    d: Vec<f64>,
    lnz: Vec<usize>,
    y: Vec<f64>,
    pattern: Vec<usize>,
    flag: Vec<usize>,
    /// Solve work (permuted): solution, right-hand side, residual/correction.
    x: Vec<f64>,
    b: Vec<f64>,
    r: Vec<f64>,
    /// block[k]: pivots k and k+1 form one 2×2 block [[d_k, off_k], [off_k,
    /// d_k+1]] (L(k+1, k) is then stored as 0); stash holds a row's w_k
    /// until w_k+1 is known.
    block: Vec<bool>,
    off: Vec<f64>,
    stash: Vec<f64>,
    negative: usize,
    norm_inf: f64,
    /// Fixed relative tolerance replacing the rounding bound (measurements).
    pivot_tol: Option<f64>,
}

/// Outcome of one solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveReport {
    pub refinement_steps: usize,
    pub backward_error: f64,
    /// Whether the backward error reached `SOLVE_BACKWARD_TOL`.
    pub converged: bool,
}

impl Factor {
    pub fn new(sym: &Symbolic) -> Factor {
        let n = sym.n;
        let nl = sym.factor_nonzeros();
        Factor {
            cx: vec![0.0; sym.ci.len()],
            li: vec![0; nl],
            lx: vec![0.0; nl],
            d: vec![0.0; n],
            lnz: vec![0; n],
            y: vec![0.0; n],
            pattern: vec![0; n],
            flag: vec![0; n],
            x: vec![0.0; n],
            b: vec![0.0; n],
            r: vec![0.0; n],
            block: vec![false; n],
            off: vec![0.0; n],
            stash: vec![0.0; n],
            negative: 0,
            norm_inf: 0.0,
            pivot_tol: None,
        }
    }

    /// Replaces the rounding-bound test by |d_k| > tol · magnitude (for
    /// measurements and tests).
    pub fn set_pivot_tolerance(&mut self, tol: f64) {
        self.pivot_tol = Some(tol);
    }

    /// 2×2 pivots in the last factorisation.
    pub fn two_by_two_pivots(&self) -> usize {
        self.block.iter().filter(|&&b| b).count()
    }

    /// Number of negative pivots (= negative eigenvalues, by Sylvester's law,
    /// when the factorisation succeeded).
    pub fn negative_pivots(&self) -> usize {
        self.negative
    }

    /// Factorises the matrix whose triplet values (in the analysed order)
    /// are `values`.
    pub fn factor(&mut self, sym: &Symbolic, values: &[f64]) -> Result<(), FactorError> {
        debug_assert_eq!(values.len(), sym.slot.len());
        self.cx.iter_mut().for_each(|v| *v = 0.0);
        for (&s, &v) in sym.slot.iter().zip(values) {
            self.cx[s] += v;
        }
        if self.cx.iter().any(|v| !v.is_finite()) {
            return Err(FactorError::NotFinite);
        }
        self.norm_inf = symmetric_norm_inf(sym, &self.cx, &mut self.r);
        self.negative = 0;
        let tol = self.pivot_tol;
        let (cp, ci, cx) = (&sym.cp, &sym.ci, &self.cx);
        let (y, pattern, flag, lnz) = (
            &mut self.y,
            &mut self.pattern,
            &mut self.flag,
            &mut self.lnz,
        );
        let (li, lx, d) = (&mut self.li, &mut self.lx, &mut self.d);
        let (block, off, stash) = (&mut self.block, &mut self.off, &mut self.stash);
        block.iter_mut().for_each(|b| *b = false);
        let mut any_block = false;
        let mut negative = 0usize;
        let mut previous_magnitude = 0.0f64;
        for k in 0..sym.n {
            y[k] = 0.0;
            let mut top = sym.n;
            flag[k] = k;
            lnz[k] = 0;
            for p in cp[k]..cp[k + 1] {
                let mut i = ci[p];
                y[i] += cx[p];
                let mut len = 0;
                while flag[i] != k {
                    pattern[len] = i;
                    len += 1;
                    flag[i] = k;
                    i = sym.parent[i];
                }
                while len > 0 {
                    top -= 1;
                    len -= 1;
                    pattern[top] = pattern[len];
                }
            }
            let second_of_block = any_block && block[k - 1];
            let mut dk = y[k];
            let mut magnitude = dk.abs();
            y[k] = 0.0;
            // Until the first 2×2 pivot (usually: never) the plain 1×1 loop.
            if !any_block {
                for &i in &pattern[top..sym.n] {
                    let wi = y[i];
                    y[i] = 0.0;
                    let start = sym.lp[i];
                    let end = start + lnz[i];
                    for p in start..end {
                        y[li[p]] -= lx[p] * wi;
                    }
                    let l_ki = wi / d[i];
                    dk -= l_ki * wi;
                    magnitude += (l_ki * wi).abs();
                    li[end] = k;
                    lx[end] = l_ki;
                    lnz[i] += 1;
                }
            } else {
                let rows = Rows { li, lx, lnz, y };
                let blocks = Blocks {
                    block,
                    off,
                    stash,
                    d,
                };
                let (dd, dm) = eliminate_with_blocks(sym, k, &pattern[top..sym.n], rows, blocks);
                dk -= dd;
                magnitude += dm;
            }
            let terms = (sym.n - top + 1) as f64;
            let rel = tol.unwrap_or(PIVOT_ROUNDING_FACTOR * terms * f64::EPSILON);
            if !(dk.is_finite() && magnitude.is_finite()) {
                return Err(FactorError::UntrustedPivot {
                    column: k,
                    pivot: dk,
                    magnitude,
                });
            }
            d[k] = dk;
            if second_of_block {
                // The 2×2 block's determinant must keep more than its
                // rounding bound (each entry's error ≲ rel · its magnitude).
                let (a, b) = (d[k - 1], off[k - 1]);
                let det = a * dk - b * b;
                let bound = rel
                    * (a.abs() * magnitude + previous_magnitude * dk.abs() + 2.0 * b * b)
                    + rel * rel * previous_magnitude * magnitude;
                if !(det.is_finite() && det.abs() > bound) {
                    return Err(FactorError::UntrustedPivot {
                        column: k,
                        pivot: det,
                        magnitude: bound,
                    });
                }
                // Eigenvalue signs of [[a, b], [b, dk]].
                negative += if det < 0.0 {
                    1
                } else if a + dk < 0.0 {
                    2
                } else {
                    0
                };
                previous_magnitude = magnitude;
                continue;
            }
            let trusted = dk.abs() > rel * magnitude;
            if !trusted {
                // An exactly zero pivot (a row with nothing eliminated
                // before it, e.g. a primal row whose Hessian and Σ entries
                // vanished) takes a 2×2 block with its etree parent, if
                // that is the next pivot (so row k+1 couples to k). A pivot
                // lost to cancellation is refused: taking those as blocks
                // too changed Ipopt's path (catalogue iterations +6 %,
                // +27 % with grasp.moment_max_nm=0.045).
                if dk == 0.0 && k + 1 < sym.n && sym.parent[k] == k + 1 {
                    block[k] = true;
                    any_block = true;
                    previous_magnitude = magnitude;
                    continue;
                }
                return Err(FactorError::UntrustedPivot {
                    column: k,
                    pivot: dk,
                    magnitude,
                });
            }
            if dk < 0.0 {
                negative += 1;
            }
            previous_magnitude = magnitude;
        }
        self.negative = negative;
        Ok(())
    }

    /// Solves A x = rhs in place (original ordering) with iterative
    /// refinement against A; the report says whether it converged.
    pub fn solve(&mut self, sym: &Symbolic, rhs: &mut [f64]) -> SolveReport {
        let n = sym.n;
        for k in 0..n {
            self.b[k] = rhs[sym.perm[k]];
            self.x[k] = self.b[k];
        }
        self.apply_inverse(sym, Buffer::X);
        let b_norm = max_abs(&self.b);
        let mut steps = 0;
        let mut backward;
        loop {
            backward = self.residual(sym, b_norm);
            if backward <= SOLVE_BACKWARD_TOL || steps == MAX_REFINEMENT_STEPS {
                break;
            }
            self.apply_inverse(sym, Buffer::R);
            for k in 0..n {
                self.x[k] += self.r[k];
            }
            steps += 1;
        }
        for k in 0..n {
            rhs[sym.perm[k]] = self.x[k];
        }
        SolveReport {
            refinement_steps: steps,
            backward_error: backward,
            converged: backward <= SOLVE_BACKWARD_TOL,
        }
    }

    /// v ← (L D Lᵀ)⁻¹ v in the permuted ordering, for v = x or r.
    fn apply_inverse(&mut self, sym: &Symbolic, which: Buffer) {
        let v = match which {
            Buffer::X => &mut self.x,
            Buffer::R => &mut self.r,
        };
        let n = sym.n;
        for j in 0..n {
            let vj = v[j];
            if vj != 0.0 {
                let start = sym.lp[j];
                for p in start..start + self.lnz[j] {
                    v[self.li[p]] -= self.lx[p] * vj;
                }
            }
        }
        let mut j = 0;
        while j < n {
            if self.block[j] {
                let (a, b, c) = (self.d[j], self.off[j], self.d[j + 1]);
                let det = a * c - b * b;
                let (v0, v1) = (v[j], v[j + 1]);
                v[j] = (c * v0 - b * v1) / det;
                v[j + 1] = (a * v1 - b * v0) / det;
                j += 2;
            } else {
                v[j] /= self.d[j];
                j += 1;
            }
        }
        for j in (0..n).rev() {
            let start = sym.lp[j];
            let mut s = v[j];
            for p in start..start + self.lnz[j] {
                s -= self.lx[p] * v[self.li[p]];
            }
            v[j] = s;
        }
    }

    /// r ← b − C x and the backward error of x.
    fn residual(&mut self, sym: &Symbolic, b_norm: f64) -> f64 {
        self.r.copy_from_slice(&self.b);
        for j in 0..sym.n {
            let xj = self.x[j];
            for p in sym.cp[j]..sym.cp[j + 1] {
                let i = sym.ci[p];
                let v = self.cx[p];
                self.r[i] -= v * xj;
                if i != j {
                    self.r[j] -= v * self.x[i];
                }
            }
        }
        let r_norm = max_abs(&self.r);
        let x_norm = max_abs(&self.x);
        let scale = self.norm_inf * x_norm + b_norm;
        if scale == 0.0 {
            0.0
        } else {
            r_norm / scale
        }
    }
}

/// The factor's row arrays, for `eliminate_with_blocks`.
struct Rows<'a> {
    li: &'a mut [usize],
    lx: &'a mut [f64],
    lnz: &'a mut [usize],
    y: &'a mut [f64],
}

/// The pivots and the 2×2 block state, for `eliminate_with_blocks`.
struct Blocks<'a> {
    block: &'a mut [bool],
    off: &'a mut [f64],
    stash: &'a mut [f64],
    d: &'a mut [f64],
}

/// Row k of L once a 2×2 pivot exists (kept out of the plain 1×1 loop,
/// which it would slow down by a sixth): returns the amount to subtract
/// from d_k and to add to its magnitude.
#[cold]
#[inline(never)]
fn eliminate_with_blocks(
    sym: &Symbolic,
    k: usize,
    pattern: &[usize],
    r: Rows<'_>,
    b: Blocks<'_>,
) -> (f64, f64) {
    let (mut dd, mut magnitude) = (0.0, 0.0);
    for &i in pattern {
        let wi = r.y[i];
        r.y[i] = 0.0;
        let start = sym.lp[i];
        let end = start + r.lnz[i];
        for p in start..end {
            r.y[r.li[p]] -= r.lx[p] * wi;
        }
        if b.block[i] {
            if i + 1 == k {
                // Row k closes the block: its coupling to i is the block's
                // off-diagonal, not an L entry.
                b.off[i] = wi;
                r.li[end] = k;
                r.lx[end] = 0.0;
                r.lnz[i] += 1;
            } else {
                b.stash[i] = wi; // completed at i + 1, i's parent
            }
            continue;
        }
        if i > 0 && b.block[i - 1] {
            // [l_k,i-1, l_k,i] = [w_i-1, w_i] D_block⁻¹.
            let (a, o, c) = (b.d[i - 1], b.off[i - 1], b.d[i]);
            let det = a * c - o * o;
            let w0 = b.stash[i - 1];
            let l0 = (c * w0 - o * wi) / det;
            let l1 = (a * wi - o * w0) / det;
            let end0 = sym.lp[i - 1] + r.lnz[i - 1];
            r.li[end0] = k;
            r.lx[end0] = l0;
            r.lnz[i - 1] += 1;
            r.li[end] = k;
            r.lx[end] = l1;
            r.lnz[i] += 1;
            dd += l0 * w0 + l1 * wi;
            magnitude += (l0 * w0).abs() + (l1 * wi).abs();
            continue;
        }
        let l_ki = wi / b.d[i];
        dd += l_ki * wi;
        magnitude += (l_ki * wi).abs();
        r.li[end] = k;
        r.lx[end] = l_ki;
        r.lnz[i] += 1;
    }
    (dd, magnitude)
}

#[derive(Clone, Copy)]
enum Buffer {
    X,
    R,
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// ‖A‖∞ of the symmetric matrix stored as its upper triangle; `work` is n long.
fn symmetric_norm_inf(sym: &Symbolic, cx: &[f64], work: &mut [f64]) -> f64 {
    work.iter_mut().for_each(|v| *v = 0.0);
    for j in 0..sym.n {
        let column = sym.cp[j]..sym.cp[j + 1];
        for (&i, &v) in sym.ci[column.clone()].iter().zip(&cx[column]) {
            work[j] += v.abs();
            if i != j {
                work[i] += v.abs();
            }
        }
    }
    work.iter().fold(0.0f64, |m, v| m.max(*v))
}
