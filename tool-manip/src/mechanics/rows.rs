//! The one declaration of a knot's rows (MODEL.md §2.5-2.7, §2.10, §2.13, Appendix B).
//!
//! Each row is declared once in the `declare_rows!` table below: its index constant, its
//! diagnostic name, its bound kind, the variables its Jacobian row depends on and the
//! lower-triangle entries its Hessian may have. Everything else is derived from that table at
//! compile time: [`NR`], [`ROW_NAMES`], the full Jacobian pattern [`JAC_FULL`] and
//! [`NNZ_JAC_MAX`], the Hessian pattern [`HESSIAN_STRUCTURE`] (the union over the rows and the
//! stage cost) and [`NNZ_HESS`], and the position of every entry ([`jac_full_position`],
//! [`hessian_position`]), which `knot.rs` uses to write each value by name: an entry a row does
//! not declare is a build error. A new row or a new dependency is one edit here plus its
//! formula in `knot.rs`; the FD and pattern tests then check both.

use super::{F_AX, F_AY, F_N, F_T, NV, TH_G, TH_O, TH_T, U_X, U_Y};

/// How a row is bounded (the same for every knot).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RowBound {
    /// g = 0.
    Equality,
    /// −m ≤ g ≤ m with m = m_G,max, the bounded grasp moment (MODEL.md §2.13); an equality
    /// when m = 0 (the paper's zero-moment grasp).
    GraspMoment,
    /// g ≤ 0.
    NonPositive,
    /// π/2 + κ ≤ g ≤ π − κ: the supporting-line angle δ keeps a margin κ from both ends.
    DeltaWindow,
}

impl RowBound {
    /// (lower, upper) of a row of this kind for margin `kappa_rad` and grasp-moment bound
    /// `moment_max_nm`.
    pub fn interval(self, kappa_rad: f64, moment_max_nm: f64) -> (f64, f64) {
        use std::f64::consts::{FRAC_PI_2, PI};
        match self {
            Self::Equality => (0.0, 0.0),
            Self::GraspMoment => (-moment_max_nm, moment_max_nm),
            Self::NonPositive => (f64::NEG_INFINITY, 0.0),
            Self::DeltaWindow => (FRAC_PI_2 + kappa_rad, PI - kappa_rad),
        }
    }
}

/// One row of a knot as declared in [`ROWS`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RowDecl {
    /// Human-readable name for diagnostics ("E6 tool moment about S").
    pub name: &'static str,
    pub bound: RowBound,
    /// Variables with a structural Jacobian entry in this row, strictly ascending.
    pub jacobian: &'static [usize],
    /// Lower-triangle entries (i, j), i ≥ j, that the row's Hessian may have, strictly
    /// ascending by (i, j).
    pub hessian: &'static [(usize, usize)],
}

/// Declares the rows: `ROW_X: "name", BoundKind, jac [vars], hess [(i, j), ..];` per row,
/// in row order. Generates the `ROW_*` index constants, [`NR`] and [`ROWS`].
macro_rules! declare_rows {
    ($(
        $(#[$doc:meta])*
        $id:ident: $name:literal, $bound:ident,
            jac [$($var:ident),* $(,)?],
            hess [$(($hi:ident, $hj:ident)),* $(,)?];
    )+) => {
        // The discriminants number the rows in declaration order.
        #[allow(non_camel_case_types, clippy::upper_case_acronyms, dead_code)]
        enum RowId { $($id),+ }
        $(
            $(#[$doc])*
            pub const $id: usize = RowId::$id as usize;
        )+
        /// Rows per knot.
        pub const NR: usize = [$(RowId::$id),+].len();
        /// Every row of a knot, indexed by the `ROW_*` constants.
        pub const ROWS: [RowDecl; NR] = [$(
            RowDecl {
                name: $name,
                bound: RowBound::$bound,
                jacobian: &[$($var),*],
                hessian: &[$(($hi, $hj)),*],
            }
        ),+];
    };
}

// Row order: equalities, then one-sided inequalities (≤ 0), then the ranged G1. F_B = R(θ_T)
// (f_t, f_n) is the tool force on the object, F_G = R(θ_G)(u_x, u_y) the gripper force on the
// tool; δ = θ_T − θ_O.
declare_rows! {
    /// F_A,x + F_B,x = 0.
    ROW_E1: "E1 object force x", Equality,
        jac [TH_T, F_AX, F_T, F_N], hess [(TH_T, TH_T), (F_T, TH_T), (F_N, TH_T)];
    /// F_A,y + F_B,y − m_O g = 0.
    ROW_E2: "E2 object force y", Equality,
        jac [TH_T, F_AY, F_T, F_N], hess [(TH_T, TH_T), (F_T, TH_T), (F_N, TH_T)];
    /// f_t a(δ) + f_n b(δ) − γ(θ_O) = 0: moments a, b depend on δ, gravity on θ_O.
    ROW_E3: "E3 object moment about A", Equality,
        jac [TH_O, TH_T, F_T, F_N],
        hess [(TH_O, TH_O), (TH_T, TH_O), (TH_T, TH_T), (F_T, TH_O), (F_T, TH_T), (F_N, TH_O),
              (F_N, TH_T)];
    /// F_G,x − F_B,x = 0.
    ROW_E4: "E4 tool force x", Equality,
        jac [TH_T, TH_G, F_T, F_N, U_X, U_Y],
        hess [(TH_T, TH_T), (TH_G, TH_G), (F_T, TH_T), (F_N, TH_T), (U_X, TH_G), (U_Y, TH_G)];
    /// F_G,y − F_B,y − m_T g = 0.
    ROW_E5: "E5 tool force y", Equality,
        jac [TH_T, TH_G, F_T, F_N, U_X, U_Y],
        hess [(TH_T, TH_T), (TH_G, TH_G), (F_T, TH_T), (F_N, TH_T), (U_X, TH_G), (U_Y, TH_G)];
    /// s_x f_n − s_y f_t − m_T g (v rotated by θ_T)_x: an equality, or ranged with the
    /// bounded grasp moment (MODEL.md §2.13). Its f_n entry (value s_x) is dropped from the
    /// pattern when s_x == 0 exactly, unless the model keeps the full pattern.
    ROW_E6: "E6 tool moment about S", GraspMoment,
        jac [TH_T, F_T, F_N], hess [(TH_T, TH_T)];
    /// θ_T − θ_G − θ_S − γ_T = 0.
    ROW_E7: "E7 grasp coupling", Equality,
        jac [TH_T, TH_G], hess [];
    /// F_A,x − μ_A F_A,y ≤ 0.
    ROW_I1: "I1 floor friction +x at A", NonPositive,
        jac [F_AX, F_AY], hess [];
    /// −F_A,x − μ_A F_A,y ≤ 0.
    ROW_I2: "I2 floor friction -x at A", NonPositive,
        jac [F_AX, F_AY], hess [];
    /// f_t − μ_B f_n ≤ 0.
    ROW_I3: "I3 tool friction +x_T at B", NonPositive,
        jac [F_T, F_N], hess [];
    /// −f_t − μ_B f_n ≤ 0.
    ROW_I4: "I4 tool friction -x_T at B", NonPositive,
        jac [F_T, F_N], hess [];
    /// f_V,x − ρ f_V,y ≤ 0 with the tool force in the vertex frame Σ_V (angle δ − 3π/4).
    ROW_I5: "I5 vertex cone +x_V at B", NonPositive,
        jac [TH_O, TH_T, F_T, F_N],
        hess [(TH_O, TH_O), (TH_T, TH_O), (TH_T, TH_T), (F_T, TH_O), (F_T, TH_T), (F_N, TH_O),
              (F_N, TH_T)];
    /// −f_V,x − ρ f_V,y ≤ 0.
    ROW_I6: "I6 vertex cone -x_V at B", NonPositive,
        jac [TH_O, TH_T, F_T, F_N],
        hess [(TH_O, TH_O), (TH_T, TH_O), (TH_T, TH_T), (F_T, TH_O), (F_T, TH_T), (F_N, TH_O),
              (F_N, TH_T)];
    /// δ = θ_T − θ_O in [π/2 + κ, π − κ].
    ROW_G1: "G1 supporting-line angle delta", DeltaWindow,
        jac [TH_O, TH_T], hess [];
}

/// Hessian entries the stage cost needs (its diagonal on θ_O, u_x, u_y; see
/// `crate::horizon`); (u_x, u_x) and (u_y, u_y) are zero in every row.
pub const COST_HESSIAN: [(usize, usize); 3] = [(TH_O, TH_O), (U_X, U_X), (U_Y, U_Y)];

/// Human-readable row names for diagnostics, indexed by the `ROW_*` constants.
pub const ROW_NAMES: [&str; NR] = row_names();

/// Jacobian entries per knot for a general tool (one fewer when E6's f_n entry is dropped).
pub const NNZ_JAC_MAX: usize = jacobian_count();

/// All potential Jacobian entries (row, var), sorted by row then var.
pub const JAC_FULL: [(usize, usize); NNZ_JAC_MAX] = jacobian_full();

/// Lagrangian-Hessian entries per knot (lower triangle, the rows' and the cost's).
pub const NNZ_HESS: usize = hessian_count();

/// Lower-triangle Hessian entries (i, j), i ≥ j, sorted by i then j: every entry some row
/// or the cost declares, once.
pub const HESSIAN_STRUCTURE: [(usize, usize); NNZ_HESS] = hessian_structure();

// The declarations are checked when the crate compiles (a bad edit is a build error); the
// unit test below checks the derived tables again at run time.
const _: () = check_declarations();

/// Position of Jacobian entry (row, var) in the full pattern (all [`NNZ_JAC_MAX`] entries, E6's
/// f_n included). Panics, at compile time when used in a constant, if the row does not
/// declare `var`:
///
/// ```
/// use tool_manip::mechanics::rows::jac_full_position;
/// use tool_manip::mechanics::{F_N, ROW_E6};
/// const E6_FN: usize = jac_full_position(ROW_E6, F_N);
/// assert_eq!(E6_FN, 26);
/// ```
///
/// ```compile_fail
/// use tool_manip::mechanics::rows::jac_full_position;
/// use tool_manip::mechanics::{F_N, ROW_E7};
/// const E7_FN: usize = jac_full_position(ROW_E7, F_N); // E7 does not depend on f_n
/// ```
pub const fn jac_full_position(row: usize, var: usize) -> usize {
    let mut k = 0;
    let mut r = 0;
    while r < NR {
        let vars = ROWS[r].jacobian;
        let mut i = 0;
        while i < vars.len() {
            if r == row && vars[i] == var {
                return k;
            }
            k += 1;
            i += 1;
        }
        r += 1;
    }
    panic!("Jacobian entry not declared in ROWS");
}

/// Position of Hessian entry (i, j), i ≥ j, in [`HESSIAN_STRUCTURE`]. Panics, at compile time
/// when used in a constant, if neither a row nor the cost declares it.
pub const fn hessian_position(i: usize, j: usize) -> usize {
    let mut k = 0;
    while k < NNZ_HESS {
        if HESSIAN_STRUCTURE[k].0 == i && HESSIAN_STRUCTURE[k].1 == j {
            return k;
        }
        k += 1;
    }
    panic!("Hessian entry not declared in ROWS or COST_HESSIAN");
}

const fn row_names() -> [&'static str; NR] {
    let mut names = [""; NR];
    let mut r = 0;
    while r < NR {
        names[r] = ROWS[r].name;
        r += 1;
    }
    names
}

const fn jacobian_count() -> usize {
    let mut n = 0;
    let mut r = 0;
    while r < NR {
        n += ROWS[r].jacobian.len();
        r += 1;
    }
    n
}

const fn jacobian_full() -> [(usize, usize); NNZ_JAC_MAX] {
    let mut out = [(0, 0); NNZ_JAC_MAX];
    let mut k = 0;
    let mut r = 0;
    while r < NR {
        let vars = ROWS[r].jacobian;
        let mut i = 0;
        while i < vars.len() {
            out[k] = (r, vars[i]);
            k += 1;
            i += 1;
        }
        r += 1;
    }
    out
}

/// Whether some row or the cost declares Hessian entry (i, j).
const fn hessian_declared(i: usize, j: usize) -> bool {
    let mut c = 0;
    while c < COST_HESSIAN.len() {
        if COST_HESSIAN[c].0 == i && COST_HESSIAN[c].1 == j {
            return true;
        }
        c += 1;
    }
    let mut r = 0;
    while r < NR {
        let entries = ROWS[r].hessian;
        let mut e = 0;
        while e < entries.len() {
            if entries[e].0 == i && entries[e].1 == j {
                return true;
            }
            e += 1;
        }
        r += 1;
    }
    false
}

const fn hessian_count() -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < NV {
        let mut j = 0;
        while j <= i {
            if hessian_declared(i, j) {
                n += 1;
            }
            j += 1;
        }
        i += 1;
    }
    n
}

/// The declared entries in (i, j) order: scanning the lower triangle row by row sorts and
/// deduplicates the union.
const fn hessian_structure() -> [(usize, usize); NNZ_HESS] {
    let mut out = [(0, 0); NNZ_HESS];
    let mut k = 0;
    let mut i = 0;
    while i < NV {
        let mut j = 0;
        while j <= i {
            if hessian_declared(i, j) {
                out[k] = (i, j);
                k += 1;
            }
            j += 1;
        }
        i += 1;
    }
    out
}

const fn str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

const fn lex_less(a: (usize, usize), b: (usize, usize)) -> bool {
    a.0 < b.0 || (a.0 == b.0 && a.1 < b.1)
}

/// Every row: a unique non-empty name, Jacobian variables in range and strictly ascending,
/// Hessian entries in the lower triangle, in range and strictly ascending; cost entries on
/// the diagonal.
const fn check_declarations() {
    let mut r = 0;
    while r < NR {
        let row = &ROWS[r];
        assert!(!row.name.is_empty(), "a row has an empty name");
        let mut other = r + 1;
        while other < NR {
            assert!(!str_eq(row.name, ROWS[other].name), "two rows share a name");
            other += 1;
        }
        let vars = row.jacobian;
        let mut i = 0;
        while i < vars.len() {
            assert!(vars[i] < NV, "Jacobian variable out of range");
            assert!(
                i == 0 || vars[i - 1] < vars[i],
                "Jacobian variables not ascending"
            );
            i += 1;
        }
        let entries = row.hessian;
        let mut e = 0;
        while e < entries.len() {
            let (a, b) = entries[e];
            assert!(a < NV && b <= a, "Hessian entry not in the lower triangle");
            assert!(
                e == 0 || lex_less(entries[e - 1], entries[e]),
                "Hessian not ascending"
            );
            e += 1;
        }
        r += 1;
    }
    let mut c = 0;
    while c < COST_HESSIAN.len() {
        assert!(COST_HESSIAN[c].0 == COST_HESSIAN[c].1 && COST_HESSIAN[c].0 < NV);
        c += 1;
    }
}

#[cfg(test)]
mod tests {
    use std::collections::HashSet;

    use super::*;

    #[test]
    fn declared_tables_are_consistent() {
        assert_eq!(NR, 14);
        assert_eq!((NNZ_JAC_MAX, NNZ_HESS), (47, 12));
        let names: HashSet<_> = ROW_NAMES.iter().collect();
        assert_eq!(names.len(), NR, "row names are unique");
        for (r, row) in ROWS.iter().enumerate() {
            assert_eq!(ROW_NAMES[r], row.name);
            assert!(row.jacobian.windows(2).all(|w| w[0] < w[1]), "{}", row.name);
            assert!(row.jacobian.iter().all(|&v| v < NV), "{}", row.name);
            assert!(row.hessian.windows(2).all(|w| w[0] < w[1]), "{}", row.name);
            assert!(row.hessian.iter().all(|&(i, j)| j <= i && i < NV));
            // A row with second derivatives depends on every variable they involve.
            for &(i, j) in row.hessian {
                assert!(
                    row.jacobian.contains(&i) && row.jacobian.contains(&j),
                    "{}",
                    row.name
                );
                assert!(HESSIAN_STRUCTURE.contains(&(i, j)), "{}", row.name);
            }
        }
        // The full pattern: sorted by (row, var) without duplicates, each position found back.
        assert!(JAC_FULL.windows(2).all(|w| w[0] < w[1]));
        for (k, &(r, v)) in JAC_FULL.iter().enumerate() {
            assert!(ROWS[r].jacobian.contains(&v));
            assert_eq!(jac_full_position(r, v), k);
        }
        assert_eq!(
            JAC_FULL.len(),
            ROWS.iter().map(|r| r.jacobian.len()).sum::<usize>()
        );
        // The Hessian: sorted, lower, no duplicates, exactly the union of rows and cost.
        assert!(HESSIAN_STRUCTURE.windows(2).all(|w| w[0] < w[1]));
        let union: HashSet<(usize, usize)> = ROWS
            .iter()
            .flat_map(|r| r.hessian.iter().copied())
            .chain(COST_HESSIAN)
            .collect();
        assert_eq!(union, HESSIAN_STRUCTURE.iter().copied().collect());
        for (k, &(i, j)) in HESSIAN_STRUCTURE.iter().enumerate() {
            assert!(j <= i);
            assert_eq!(hessian_position(i, j), k);
        }
        // Row order: equalities, E6, the one-sided rows, G1 last (the layout docs rely on it).
        let kinds: Vec<RowBound> = ROWS.iter().map(|r| r.bound).collect();
        assert_eq!(kinds[ROW_E6], RowBound::GraspMoment);
        assert!(kinds[ROW_I1..=ROW_I6]
            .iter()
            .all(|&k| k == RowBound::NonPositive));
        assert_eq!(kinds[NR - 1], RowBound::DeltaWindow);
    }
}
