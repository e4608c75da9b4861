//! The native KKT solver on KKT systems that Ipopt gave MUMPS (dumped with
//! `TM_KKT_DUMP`, see docs/kkt-solver.md): the inertia against a dense
//! symmetric eigendecomposition (small systems) or MUMPS's (N = 160), solve
//! residuals, refusal of singular systems, and no allocation after analysis.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::io::Read;

use ipopt_sys::kkt::{dump::KktDump, FactorError, KktSolver, SOLVE_BACKWARD_TOL};
use nalgebra::{DMatrix, SymmetricEigen};

/// Counts this thread's allocations, to check the numeric phases make none.
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

fn fixture(name: &str) -> KktDump {
    let path = format!(
        "{}/tests/fixtures/{name}.txt.gz",
        env!("CARGO_MANIFEST_DIR")
    );
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut text = String::new();
    flate2::read::GzDecoder::new(&bytes[..])
        .read_to_string(&mut text)
        .unwrap();
    KktDump::parse(&text).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Negative eigenvalues and the smallest |λ| of the dense matrix.
fn dense_inertia(d: &KktDump) -> (usize, f64) {
    let mut a = DMatrix::<f64>::zeros(d.n, d.n);
    for ((&r, &c), &v) in d.rows.iter().zip(&d.cols).zip(&d.values) {
        let (i, j) = (r as usize - 1, c as usize - 1);
        a[(i, j)] += v;
        if i != j {
            a[(j, i)] += v;
        }
    }
    let eig = SymmetricEigen::new(a);
    let negative = eig.eigenvalues.iter().filter(|&&l| l < 0.0).count();
    let smallest = eig
        .eigenvalues
        .iter()
        .fold(f64::INFINITY, |m, l| m.min(l.abs()));
    (negative, smallest)
}

fn analyse(d: &KktDump) -> KktSolver {
    KktSolver::analyse(d.n, &d.rows, &d.cols, &d.values).unwrap()
}

/// Solves the dumped right-hand side (or, for a factorisation Ipopt
/// rejected by its inertia before solving, b = A·(1, 2, ..., n)/n); returns
/// the backward error.
fn solve_dumped_rhs(d: &KktDump, solver: &mut KktSolver) -> f64 {
    let b = d.rhs.clone().unwrap_or_else(|| {
        let x: Vec<f64> = (1..=d.n).map(|i| i as f64 / d.n as f64).collect();
        d.multiply(&x)
    });
    let mut x = b.clone();
    let report = solver.solve(&mut x);
    let backward = d.backward_error(&x, &b);
    assert!(report.converged, "{report:?}");
    assert!(
        backward <= SOLVE_BACKWARD_TOL,
        "backward error {backward:e}"
    );
    backward
}

const SMALL: &[&str] = &[
    "to-n12-iter00",
    "to-n12-wrong-inertia",
    "to-n12-wrong-inertia-2",
    "to-n24-iter00",
    "to-n24-iter30",
];

#[test]
fn small_systems_factor_with_the_dense_inertia() {
    for name in SMALL {
        let d = fixture(name);
        let (negative, smallest) = dense_inertia(&d);
        assert_eq!(d.mumps_negative, negative, "{name}: MUMPS vs dense");
        let mut solver = analyse(&d);
        let native = solver
            .factor(&d.values)
            .unwrap_or_else(|e| panic!("{name}: refused ({e:?}), smallest |λ| {smallest:e}"));
        assert_eq!(native, negative, "{name}");
        solve_dumped_rhs(&d, &mut solver);
    }
}

#[test]
fn wrong_inertia_systems_report_the_extra_negative_eigenvalues() {
    // Ipopt's inertia correction needs these counted, not masked: the
    // Jacobian has 206 rows, the matrices one or two more negative eigenvalues.
    for (name, expected) in [
        ("to-n12-wrong-inertia", 207),
        ("to-n12-wrong-inertia-2", 208),
    ] {
        let d = fixture(name);
        assert_eq!(analyse(&d).factor(&d.values), Ok(expected), "{name}");
    }
}

#[test]
fn near_singular_system_is_refused_or_counted_exactly() {
    let d = fixture("to-n12-near-singular");
    let (negative, smallest) = dense_inertia(&d);
    match analyse(&d).factor(&d.values) {
        Ok(native) => assert_eq!(native, negative, "smallest |λ| {smallest:e}"),
        Err(FactorError::UntrustedPivot { .. }) => {}
        Err(e) => panic!("{e:?}"),
    }
}

#[test]
fn singular_system_is_refused() {
    // A constraint row with no entries left: the matrix has a zero row.
    let mut d = fixture("to-n12-iter00");
    let row = d.n as i32; // the last row is a constraint (zero diagonal)
    for k in 0..d.values.len() {
        if d.rows[k] == row || d.cols[k] == row {
            d.values[k] = 0.0;
        }
    }
    let mut solver = analyse(&d);
    assert!(matches!(
        solver.factor(&d.values),
        Err(FactorError::UntrustedPivot { .. })
    ));
    // Two equal constraint rows: singular though no row is empty.
    let mut d = fixture("to-n12-iter00");
    let (a, b) = (d.n as i32 - 1, d.n as i32);
    let entries_of = |d: &KktDump, r: i32| -> Vec<(i32, f64)> {
        (0..d.values.len())
            .filter(|&k| d.rows[k] == r && d.cols[k] != r)
            .map(|k| (d.cols[k], d.values[k]))
            .collect()
    };
    let first = entries_of(&d, a);
    for k in 0..d.values.len() {
        if d.rows[k] == b && d.cols[k] != b {
            d.values[k] = 0.0;
        }
    }
    for (col, v) in first {
        d.rows.push(b);
        d.cols.push(col);
        d.values.push(v);
    }
    let mut solver = analyse(&d);
    let refused = solver.factor(&d.values);
    assert!(
        matches!(refused, Err(FactorError::UntrustedPivot { .. })),
        "{refused:?}"
    );
}

#[test]
fn not_finite_values_are_refused() {
    let mut d = fixture("to-n12-iter00");
    let mut solver = analyse(&d);
    d.values[0] = f64::NAN;
    assert_eq!(solver.factor(&d.values), Err(FactorError::NotFinite));
}

#[test]
fn n160_systems_match_mumps_inertia_and_solve() {
    for name in ["p0-n160-iter00", "p0-n160-iter10", "mpc-n160-step"] {
        let d = fixture(name);
        let mut solver = analyse(&d);
        assert_eq!(solver.factor(&d.values), Ok(d.mumps_negative), "{name}");
        solve_dumped_rhs(&d, &mut solver);
        // The same answer as MUMPS's to the accuracy of the system.
        let x_mumps = d.mumps_solution.as_ref().unwrap();
        let b = d.rhs.as_ref().unwrap();
        assert!(
            d.backward_error(x_mumps, b) < 1e-10,
            "{name}: MUMPS's own residual"
        );
    }
}

#[test]
fn last_p0_system_is_accepted_with_mumps_inertia() {
    // At the last P0 iteration one pivot cancels to 2.3e-13 of its terms;
    // it is still 30 times its rounding bound (10·m·ε), so it is accepted
    // as a 1×1 pivot, with MUMPS's inertia.
    let d = fixture("p0-n160-iter17");
    let mut solver = analyse(&fixture("p0-n160-iter00"));
    assert_eq!(solver.factor(&d.values), Ok(d.mumps_negative));
    solve_dumped_rhs(&d, &mut solver);
    assert_eq!(solver.two_by_two_pivots(), 0);
    // A fixed 1e-12 tolerance refuses that pivot and others: each opens a
    // 2×2 block with its constraint row, and the inertia is still MUMPS's.
    let mut strict = analyse(&fixture("p0-n160-iter00"));
    strict.set_pivot_tolerance(1e-12);
    assert_eq!(strict.factor(&d.values), Ok(d.mumps_negative));
    assert!(strict.two_by_two_pivots() > 0);
    solve_dumped_rhs(&d, &mut strict);
}

#[test]
fn zero_primal_diagonals_after_the_analysis_take_a_2x2_pivot() {
    // P0's first Newton matrix has 321 primal rows whose Hessian and Σ
    // entries are exactly zero; the ordering (made on iteration 0, where they
    // were not) meets one as an exactly zero 1×1 pivot. It is paired with its
    // etree parent into a 2×2 pivot; the inertia is MUMPS's (2574).
    let first = fixture("p0-n160-iter00");
    let d = fixture("p0-n160-iter01");
    let mut solver = analyse(&first);
    assert_eq!((d.mumps_info, d.mumps_negative), (0, 2574));
    assert_eq!(solver.factor(&d.values), Ok(2574));
    assert!(solver.two_by_two_pivots() > 0);
    solve_dumped_rhs(&d, &mut solver);
    // The same solver factorises the next iterations' matrices too.
    let next = fixture("p0-n160-iter10");
    assert_eq!(solver.factor(&next.values), Ok(next.mumps_negative));
    solve_dumped_rhs(&next, &mut solver);
}

#[test]
fn analysis_is_reused_without_allocating() {
    // One analysis, then factorisations of other values of the same
    // structure (P0 iterations 0 and 10) and solves allocate nothing.
    let first = fixture("p0-n160-iter00");
    let later = fixture("p0-n160-iter10");
    assert_eq!(
        (first.rows.clone(), first.cols.clone()),
        (later.rows.clone(), later.cols.clone())
    );
    let mut solver = analyse(&first);
    let mut x = later.rhs.clone().unwrap();
    let before = allocations();
    let neg = solver.factor(&later.values);
    let report = solver.solve(&mut x);
    let after = allocations();
    assert_eq!(after - before, 0, "allocations in factor + solve");
    assert_eq!(neg, Ok(later.mumps_negative));
    assert!(report.converged);
    assert!(later.backward_error(&x, later.rhs.as_ref().unwrap()) <= SOLVE_BACKWARD_TOL);
}

#[test]
fn accurate_factorisation_needs_at_most_one_refinement_step() {
    let d = fixture("to-n24-iter00");
    let mut solver = analyse(&d);
    solver.factor(&d.values).unwrap();
    let mut x = d.rhs.clone().unwrap();
    let report = solver.solve(&mut x);
    assert!(
        report.converged && report.refinement_steps <= 1,
        "{report:?}"
    );
}
