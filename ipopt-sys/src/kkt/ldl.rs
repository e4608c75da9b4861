//! Sparse LDLᵀ with 1×1 pivots in a fixed order (T. Davis's up-looking LDL),
//! split into a symbolic phase (once per structure: ordering, elimination
//! tree, column counts, every buffer) and numeric phases that allocate
//! nothing. No reordering: a pivot that is zero or lost to cancellation is
//! paired with the next row into a 2×2 pivot when the structure allows it;
//! otherwise the factorisation fails, and the caller falls back to MUMPS.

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
    /// The dimension, the entries or L's nonzeros do not fit 32-bit indices.
    TooLarge,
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
    ci: Vec<u32>,
    /// Triplet k → its slot in the compressed values.
    slot: Vec<u32>,
    parent: Vec<usize>,
    /// Column pointers of L and L's row indices (column-wise, rows
    /// ascending): the whole pattern, fixed by the structure.
    lp: Vec<usize>,
    li: Vec<u32>,
    /// Row k of L: (column i, slot of L(k, i) in `lx`) for i in
    /// `row[rp[k]..rp[k + 1]]`, in the topological order the up-looking
    /// factorisation needs (the order Davis's etree reach produces).
    rp: Vec<usize>,
    row: Vec<(u32, u32)>,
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
        // Rows, slots and L's entries are stored as u32.
        if n >= u32::MAX as usize || rows.len() + n >= u32::MAX as usize {
            return Err(AnalysisError::TooLarge);
        }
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
        let mut slot = vec![0u32; entries.len()];
        for j in 0..n {
            let column = &mut bucket[start[j]..start[j + 1]];
            column.sort_unstable();
            let mut last = NONE;
            for &(row, k) in column.iter() {
                if row != last {
                    ci.push(row as u32);
                    last = row;
                }
                if k != NONE {
                    slot[k] = (ci.len() - 1) as u32;
                }
            }
            cp[j + 1] = ci.len();
        }
        let (parent, lp) = elimination_tree(n, &cp, &ci);
        if lp[n] >= u32::MAX as usize {
            return Err(AnalysisError::TooLarge);
        }
        let (li, rp, row) = row_patterns(n, &cp, &ci, &parent, &lp);
        Ok(Symbolic {
            n,
            perm,
            iperm,
            cp,
            ci,
            slot,
            parent,
            lp,
            li,
            rp,
            row,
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
fn elimination_tree(n: usize, cp: &[usize], ci: &[u32]) -> (Vec<usize>, Vec<usize>) {
    let mut parent = vec![NONE; n];
    let mut flag = vec![NONE; n];
    let mut count = vec![0usize; n];
    for k in 0..n {
        flag[k] = k;
        for &row in &ci[cp[k]..cp[k + 1]] {
            let mut i = row as usize;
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

/// L's pattern and every row's reach (Davis's ldl_numeric traversal, done
/// once here instead of in every factorisation): L(k, i) gets the next free
/// slot of column i, so columns come out sorted by row.
fn row_patterns(
    n: usize,
    cp: &[usize],
    ci: &[u32],
    parent: &[usize],
    lp: &[usize],
) -> (Vec<u32>, Vec<usize>, Vec<(u32, u32)>) {
    let mut li = vec![0u32; lp[n]];
    let mut next: Vec<usize> = lp[..n].to_vec();
    let mut rp = vec![0usize; n + 1];
    let mut row = Vec::with_capacity(lp[n]);
    let mut flag = vec![NONE; n];
    let mut pattern = vec![0usize; n];
    for k in 0..n {
        let mut top = n;
        flag[k] = k;
        for &r in &ci[cp[k]..cp[k + 1]] {
            let mut i = r as usize;
            let mut len = 0;
            while flag[i] != k {
                pattern[len] = i;
                len += 1;
                flag[i] = k;
                i = parent[i];
            }
            while len > 0 {
                top -= 1;
                len -= 1;
                pattern[top] = pattern[len];
            }
        }
        for &i in &pattern[top..n] {
            let slot = next[i];
            next[i] += 1;
            li[slot] = k as u32;
            row.push((i as u32, slot as u32));
        }
        rp[k + 1] = row.len();
    }
    debug_assert!((0..n).all(|i| next[i] == lp[i + 1]));
    (li, rp, row)
}

/// Numeric factors and every work array, sized by the symbolic phase.
pub struct Factor {
    /// Values of P A Pᵀ's upper triangle (kept for the residuals).
    cx: Vec<f64>,
    lx: Vec<f64>,
    d: Vec<f64>,
    y: Vec<f64>,
    /// Solve work (permuted): solution, right-hand side, residual/correction.
    x: Vec<f64>,
    b: Vec<f64>,
    r: Vec<f64>,
    /// block[k]: pivots k and k+1 form one 2×2 block [[d_k, off_k], [off_k,
    /// d_k+1]] (L(k+1, k) is then stored as 0); stash holds a row's w_k
    /// (and the slot of its L entry) until w_k+1 is known.
    block: Vec<bool>,
    off: Vec<f64>,
    stash: Vec<(f64, usize)>,
    /// Whether `block` may hold a `true` (the last factorisation took the
    /// 2×2-capable path), so that the next one clears it.
    blocks_dirty: bool,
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

/// Why the 1×1-only loop stopped early.
enum Stop {
    /// Pivot k is zero or lost to cancellation and may open a 2×2 block
    /// with k + 1 (its row of L and d_k are stored); `magnitude` is its
    /// bracket.
    Block {
        k: usize,
        negative: usize,
        magnitude: f64,
    },
    Refused(FactorError),
}

impl Factor {
    pub fn new(sym: &Symbolic) -> Factor {
        let n = sym.n;
        let nl = sym.factor_nonzeros();
        Factor {
            cx: vec![0.0; sym.ci.len()],
            lx: vec![0.0; nl],
            d: vec![0.0; n],
            y: vec![0.0; n],
            x: vec![0.0; n],
            b: vec![0.0; n],
            r: vec![0.0; n],
            block: vec![false; n],
            off: vec![0.0; n],
            stash: vec![(0.0, 0); n],
            blocks_dirty: false,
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
    /// are `values`: a loop for 1×1 pivots only, and on the first untrusted
    /// pivot that can open a 2×2 block, the 2×2-capable loop from
    /// there on (the rows before are the same in both).
    pub fn factor(&mut self, sym: &Symbolic, values: &[f64]) -> Result<(), FactorError> {
        debug_assert_eq!(values.len(), sym.slot.len());
        self.negative = 0;
        self.cx.iter_mut().for_each(|v| *v = 0.0);
        for (&s, &v) in sym.slot.iter().zip(values) {
            self.cx[s as usize] += v;
        }
        // |A|'s row sums are accumulated in `r` as the rows are loaded.
        self.r.iter_mut().for_each(|v| *v = 0.0);
        if self.blocks_dirty {
            self.block.iter_mut().for_each(|b| *b = false);
            self.blocks_dirty = false;
        }
        let outcome = match self.rows_1x1(sym) {
            Ok(negative) => Ok(negative),
            Err(Stop::Refused(e)) => Err(e),
            Err(Stop::Block {
                k,
                negative,
                magnitude,
            }) => {
                self.blocks_dirty = true;
                self.block[k] = true;
                self.rows_with_blocks(sym, k + 1, negative, magnitude)
            }
        };
        // A NaN or ∞ value (which also fails a pivot test, wherever the
        // factorisation stopped) is reported as such.
        if outcome.is_err() && self.cx.iter().any(|v| !v.is_finite()) {
            return Err(FactorError::NotFinite);
        }
        let negative = outcome?;
        let (norm, total) = self
            .r
            .iter()
            .fold((0.0f64, 0.0f64), |(m, t), &v| (m.max(v), t + v));
        if !total.is_finite() {
            return Err(FactorError::NotFinite);
        }
        self.norm_inf = norm;
        self.negative = negative;
        Ok(())
    }

    /// Loads column k of P A Pᵀ's upper triangle (rows < k, then the
    /// diagonal) into y, adds its |values| to |A|'s row sums (`sums`) and
    /// returns the diagonal.
    #[inline(always)]
    fn load_column(sym: &Symbolic, cx: &[f64], y: &mut [f64], sums: &mut [f64], k: usize) -> f64 {
        let diag = sym.cp[k + 1] - 1;
        let column = sym.cp[k]..diag;
        let akk = cx[diag];
        let mut sum = akk.abs();
        for (&i, &v) in sym.ci[column.clone()].iter().zip(&cx[column]) {
            let i = i as usize;
            y[i] = v;
            sums[i] += v.abs();
            sum += v.abs();
        }
        sums[k] += sum;
        akk
    }

    /// Pivot test's relative factor for a pivot of `terms` terms.
    fn rel(&self, terms: usize) -> f64 {
        self.pivot_tol
            .unwrap_or(PIVOT_ROUNDING_FACTOR * terms as f64 * f64::EPSILON)
    }

    /// Up-looking rows with 1×1 pivots, from row 0, over the precomputed
    /// reach of every row; returns the number of negative pivots.
    fn rows_1x1(&mut self, sym: &Symbolic) -> Result<usize, Stop> {
        let n = sym.n;
        let (lp, li) = (&sym.lp[..], &sym.li[..]);
        let (cx, y, lx, d) = (
            &self.cx[..],
            &mut self.y[..],
            &mut self.lx[..],
            &mut self.d[..],
        );
        let sums = &mut self.r[..];
        let mut negative = 0usize;
        for k in 0..n {
            let mut dk = Self::load_column(sym, cx, y, sums, k);
            let mut magnitude = dk.abs();
            let reach = &sym.row[sym.rp[k]..sym.rp[k + 1]];
            for &(i, slot) in reach {
                let (i, slot) = (i as usize, slot as usize);
                let wi = y[i];
                y[i] = 0.0;
                let start = lp[i];
                for (&r, &l) in li[start..slot].iter().zip(&lx[start..slot]) {
                    y[r as usize] -= l * wi;
                }
                let l_ki = wi / d[i];
                dk -= l_ki * wi;
                magnitude += (l_ki * wi).abs();
                lx[slot] = l_ki;
            }
            d[k] = dk;
            let rel = self
                .pivot_tol
                .unwrap_or(PIVOT_ROUNDING_FACTOR * (reach.len() + 1) as f64 * f64::EPSILON);
            if !trusted(dk, rel, magnitude) {
                return Err(untrusted_or_block(sym, k, dk, magnitude, negative));
            }
            if dk < 0.0 {
                negative += 1;
            }
        }
        Ok(negative)
    }

    /// Rows `from..n` once a 2×2 block is open (block[from − 1], whose first
    /// pivot's bracket is `previous_magnitude`); `negative` counts the
    /// negative pivots of the rows before it.
    fn rows_with_blocks(
        &mut self,
        sym: &Symbolic,
        from: usize,
        mut negative: usize,
        mut previous_magnitude: f64,
    ) -> Result<usize, FactorError> {
        let n = sym.n;
        for k in from..n {
            let mut dk = Self::load_column(sym, &self.cx, &mut self.y, &mut self.r, k);
            let mut magnitude = dk.abs();
            let reach = &sym.row[sym.rp[k]..sym.rp[k + 1]];
            let (dd, dm) = self.eliminate_with_blocks(sym, k, reach);
            dk -= dd;
            magnitude += dm;
            let rel = self.rel(reach.len() + 1);
            if !(dk.is_finite() && magnitude.is_finite()) {
                return Err(FactorError::UntrustedPivot {
                    column: k,
                    pivot: dk,
                    magnitude,
                });
            }
            self.d[k] = dk;
            if self.block[k - 1] {
                // The 2×2 block's determinant must keep more than its
                // rounding bound (each entry's error ≲ rel · its magnitude).
                let (a, b) = (self.d[k - 1], self.off[k - 1]);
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
            if !trusted(dk, rel, magnitude) {
                match untrusted_or_block(sym, k, dk, magnitude, negative) {
                    Stop::Block { .. } => {
                        self.block[k] = true;
                        previous_magnitude = magnitude;
                        continue;
                    }
                    Stop::Refused(e) => return Err(e),
                }
            }
            if dk < 0.0 {
                negative += 1;
            }
            previous_magnitude = magnitude;
        }
        Ok(negative)
    }

    /// Row k of L once a 2×2 pivot exists (kept out of the 1×1 loop): returns
    /// the amount to subtract from d_k and to add to its magnitude.
    fn eliminate_with_blocks(
        &mut self,
        sym: &Symbolic,
        k: usize,
        reach: &[(u32, u32)],
    ) -> (f64, f64) {
        let (lp, li) = (&sym.lp[..], &sym.li[..]);
        let (y, lx, d) = (&mut self.y[..], &mut self.lx[..], &self.d[..]);
        let (block, off, stash) = (&self.block[..], &mut self.off[..], &mut self.stash[..]);
        let (mut dd, mut magnitude) = (0.0, 0.0);
        for &(i, slot) in reach {
            let (i, slot) = (i as usize, slot as usize);
            let wi = y[i];
            y[i] = 0.0;
            let start = lp[i];
            for (&r, &l) in li[start..slot].iter().zip(&lx[start..slot]) {
                y[r as usize] -= l * wi;
            }
            if block[i] {
                if i + 1 == k {
                    // Row k closes the block: its coupling to i is the
                    // block's off-diagonal, not an L entry.
                    off[i] = wi;
                    lx[slot] = 0.0;
                } else {
                    // Completed at i + 1, i's parent, which is in this
                    // row's reach after i (the block's columns have the
                    // same pattern: `untrusted_or_block`).
                    stash[i] = (wi, slot);
                }
                continue;
            }
            if i > 0 && block[i - 1] {
                // [l_k,i-1, l_k,i] = [w_i-1, w_i] D_block⁻¹.
                let (a, o, c) = (d[i - 1], off[i - 1], d[i]);
                let det = a * c - o * o;
                let (w0, slot0) = stash[i - 1];
                let l0 = (c * w0 - o * wi) / det;
                let l1 = (a * wi - o * w0) / det;
                lx[slot0] = l0;
                lx[slot] = l1;
                dd += l0 * w0 + l1 * wi;
                magnitude += (l0 * w0).abs() + (l1 * wi).abs();
                continue;
            }
            let l_ki = wi / d[i];
            dd += l_ki * wi;
            magnitude += (l_ki * wi).abs();
            lx[slot] = l_ki;
        }
        (dd, magnitude)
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
        let (lp, li, lx, d) = (&sym.lp[..], &sym.li[..], &self.lx[..], &self.d[..]);
        if !self.blocks_dirty {
            // No 2×2 block: L and D in one pass.
            for j in 0..n {
                let vj = v[j];
                if vj != 0.0 {
                    let column = lp[j]..lp[j + 1];
                    for (&i, &l) in li[column.clone()].iter().zip(&lx[column]) {
                        v[i as usize] -= l * vj;
                    }
                }
                v[j] = vj / d[j];
            }
        } else {
            for j in 0..n {
                let vj = v[j];
                if vj != 0.0 {
                    let column = lp[j]..lp[j + 1];
                    for (&i, &l) in li[column.clone()].iter().zip(&lx[column]) {
                        v[i as usize] -= l * vj;
                    }
                }
            }
            block_diagonal_solve(v, d, &self.block, &self.off);
        }
        for j in (0..n).rev() {
            let column = lp[j]..lp[j + 1];
            let mut s = v[j];
            for (&i, &l) in li[column.clone()].iter().zip(&lx[column]) {
                s -= l * v[i as usize];
            }
            v[j] = s;
        }
    }

    /// r ← b − C x and the backward error of x.
    fn residual(&mut self, sym: &Symbolic, b_norm: f64) -> f64 {
        self.r.copy_from_slice(&self.b);
        let (cp, ci, cx, x, r) = (
            &sym.cp[..],
            &sym.ci[..],
            &self.cx[..],
            &self.x[..],
            &mut self.r[..],
        );
        for j in 0..sym.n {
            // Column j's entries above the diagonal, then the diagonal; row
            // j's share of them is summed apart (no store per entry).
            let xj = x[j];
            let diag = cp[j + 1] - 1;
            let column = cp[j]..diag;
            let mut row_j = cx[diag] * xj;
            for (&i, &v) in ci[column.clone()].iter().zip(&cx[column]) {
                let i = i as usize;
                r[i] -= v * xj;
                row_j += v * x[i];
            }
            r[j] -= row_j;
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

/// The pivot test |d| > rel · magnitude; false for a NaN or ∞ pivot or
/// magnitude.
#[inline(always)]
fn trusted(pivot: f64, rel: f64, magnitude: f64) -> bool {
    pivot.abs() > rel * magnitude
}

/// A pivot that failed the test (zero, or lost to cancellation: then its
/// value is only known to ± its bound) opens a 2×2 block with k + 1 if that
/// is its etree parent and column k of L has column k + 1's pattern plus row
/// k + 1 (a block's two columns share one pattern; the etree makes column
/// k's a subset, so equal counts mean equal sets and the block creates no
/// fill the analysis did not allocate). The block must then pass its own
/// determinant test, whose bound includes d_k's error; in the KKT matrices
/// k + 1 is the constraint row matched to primal row k, so the block is
/// [[≈0, J], [J, −δ_c]], determinant ≈ −J².
#[cold]
#[inline(never)]
fn untrusted_or_block(sym: &Symbolic, k: usize, dk: f64, magnitude: f64, negative: usize) -> Stop {
    let lp = &sym.lp;
    if magnitude.is_finite()
        && k + 1 < sym.n
        && sym.parent[k] == k + 1
        && lp[k + 1] - lp[k] == lp[k + 2] - lp[k + 1] + 1
    {
        return Stop::Block {
            k,
            negative,
            magnitude,
        };
    }
    Stop::Refused(FactorError::UntrustedPivot {
        column: k,
        pivot: dk,
        magnitude,
    })
}

/// v ← D⁻¹ v for D with 1×1 and 2×2 blocks.
fn block_diagonal_solve(v: &mut [f64], d: &[f64], block: &[bool], off: &[f64]) {
    let mut j = 0;
    while j < v.len() {
        if block[j] {
            let (a, b, c) = (d[j], off[j], d[j + 1]);
            let det = a * c - b * b;
            let (v0, v1) = (v[j], v[j + 1]);
            v[j] = (c * v0 - b * v1) / det;
            v[j + 1] = (a * v1 - b * v0) / det;
            j += 2;
        } else {
            v[j] /= d[j];
            j += 1;
        }
    }
}

#[derive(Clone, Copy)]
enum Buffer {
    X,
    R,
}

/// max |v_i|, NaN if some v_i is NaN (so that a NaN residual or solution
/// never passes the backward-error test). Four independent lanes, which
/// the compiler vectorises (`f64::max` in a fold it does not).
fn max_abs(v: &[f64]) -> f64 {
    let mut m = [0.0f64; 4];
    let mut sum = [0.0f64; 4];
    let chunks = v.chunks_exact(4);
    let rest = chunks.remainder();
    for c in chunks {
        for l in 0..4 {
            let a = c[l].abs();
            m[l] = if a > m[l] { a } else { m[l] };
            sum[l] += a;
        }
    }
    for (l, &x) in rest.iter().enumerate() {
        let a = x.abs();
        m[l] = if a > m[l] { a } else { m[l] };
        sum[l] += a;
    }
    if sum.iter().any(|s| s.is_nan()) {
        return f64::NAN;
    }
    m.iter().fold(0.0f64, |a, &b| if b > a { b } else { a })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kkt::dump::KktDump;
    use std::io::Read;

    fn fixture(name: &str) -> KktDump {
        let path = format!(
            "{}/tests/fixtures/{name}.txt.gz",
            env!("CARGO_MANIFEST_DIR")
        );
        let bytes = std::fs::read(&path).unwrap();
        let mut text = String::new();
        flate2::read::GzDecoder::new(&bytes[..])
            .read_to_string(&mut text)
            .unwrap();
        KktDump::parse(&text).unwrap()
    }

    /// Davis's ldl_numeric (the etree reach found per row, as this module
    /// did before the reaches were precomputed), 1×1 pivots, no test:
    /// (L's values column-wise, D).
    #[allow(clippy::needless_range_loop)] // written as Davis's C
    fn reference_factor(sym: &Symbolic, cx: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = sym.n;
        let (mut y, mut pattern, mut flag) = (vec![0.0; n], vec![0usize; n], vec![0usize; n]);
        let (mut lnz, mut li, mut lx) = (
            vec![0usize; n],
            vec![0usize; sym.lp[n]],
            vec![0.0; sym.lp[n]],
        );
        let mut d = vec![0.0; n];
        for k in 0..n {
            y[k] = 0.0;
            let mut top = n;
            flag[k] = k;
            for p in sym.cp[k]..sym.cp[k + 1] {
                let mut i = sym.ci[p] as usize;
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
            let mut dk = y[k];
            y[k] = 0.0;
            for &i in &pattern[top..n] {
                let wi = y[i];
                y[i] = 0.0;
                let start = sym.lp[i];
                let end = start + lnz[i];
                for p in start..end {
                    y[li[p]] -= lx[p] * wi;
                }
                let l_ki = wi / d[i];
                dk -= l_ki * wi;
                li[end] = k;
                lx[end] = l_ki;
                lnz[i] += 1;
            }
            d[k] = dk;
        }
        (lx, d)
    }

    #[test]
    fn factors_are_bitwise_those_of_the_per_row_reach() {
        for name in [
            "p0-n160-iter10",
            "p0-n160-iter17",
            "mpc-n160-step",
            "to-n24-iter00",
        ] {
            let dump = fixture(name);
            let mut diagonal = vec![0.0f64; dump.n];
            for ((&r, &c), &v) in dump.rows.iter().zip(&dump.cols).zip(&dump.values) {
                if r == c {
                    diagonal[r as usize - 1] += v;
                }
            }
            let zero: Vec<bool> = diagonal.iter().map(|&d| d == 0.0).collect();
            let sym = Symbolic::analyse(dump.n, &dump.rows, &dump.cols, &zero).unwrap();
            let mut f = Factor::new(&sym);
            f.factor(&sym, &dump.values).unwrap();
            let (lx, d) = reference_factor(&sym, &f.cx);
            let same =
                |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
            assert!(same(&f.d, &d), "{name}: D differs");
            assert!(same(&f.lx, &lx), "{name}: L differs");
        }
    }
}
