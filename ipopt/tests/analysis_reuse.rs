//! The shim's MUMPS analysis reuse: a re-solve of an unchanged structure
//! skips MUMPS's analysis and returns the same solution; switched off, the
//! analysis runs again. Own test binary: the switch is process-wide. On MUMPS
//! explicitly (the native solver, the default, has its own analysis).

use ipopt::test_problems::Hs071;
use ipopt::{set_mumps_analysis_reuse, Solver};

#[test]
fn reoptimize_skips_the_analysis_and_keeps_the_solution() {
    let mut solver = Solver::new().unwrap();
    solver.set_option("kkt_solver", "mumps").unwrap();
    solver.set_option("tol", 1e-10).unwrap();
    // Reuse needs an analysis that reads no values: no MC64 permutation.
    solver.set_option("mumps_permuting_scaling", 0).unwrap();
    let mut p = Hs071::default();
    let cold = solver.solve(&mut p).unwrap();
    assert!(cold.stats.mumps_analyses >= 1);
    assert_eq!(cold.stats.mumps_analyses_reused, 0);

    let again = solver.solve(&mut p).unwrap();
    assert!(again.stats.reoptimized);
    assert_eq!(again.stats.mumps_analyses, 0, "{:?}", again.stats);
    assert!(again.stats.mumps_analyses_reused >= 1);
    assert_eq!(again.stats.iterations, cold.stats.iterations);
    assert_eq!(
        again.x(),
        cold.x(),
        "same start, same structure: same iterates"
    );

    set_mumps_analysis_reuse(false);
    let plain = solver.solve(&mut p).unwrap();
    set_mumps_analysis_reuse(true);
    assert!(plain.stats.mumps_analyses >= 1);
    assert_eq!(plain.stats.mumps_analyses_reused, 0);
    assert_eq!(plain.x(), cold.x());

    // A fresh application never reuses another one's analysis.
    let mut other = Solver::new().unwrap();
    other.set_option("kkt_solver", "mumps").unwrap();
    other.set_option("mumps_permuting_scaling", 0).unwrap();
    let fresh = other.solve(&mut p).unwrap();
    assert_eq!(fresh.stats.mumps_analyses_reused, 0);
    assert!(fresh.stats.mumps_analyses >= 1);
    // With MC64 on (Ipopt's default), the analysis reads values: never skipped.
    let mut mc64 = Solver::new().unwrap();
    mc64.set_option("kkt_solver", "mumps").unwrap();
    mc64.solve(&mut p).unwrap();
    let again = mc64.solve(&mut p).unwrap();
    assert!(again.stats.reoptimized && again.stats.mumps_analyses >= 1);
    assert_eq!(again.stats.mumps_analyses_reused, 0);
}
