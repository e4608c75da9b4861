//! Classic problems solved to their published optima, with MUMPS.

const KKT: &str = "mumps";
include!("common/classics.rs");

#[test]
fn statistics_are_reported() {
    let sol = solver().solve(&mut Hs071::default()).unwrap();
    let st = &sol.stats;
    assert!(st.evaluations.objective > 0 && st.evaluations.hessian > 0);
    assert!(st.constraint_violation < 1e-8 && st.dual_infeasibility < 1e-8);
    assert!(st.timings.total > std::time::Duration::ZERO);
    assert!(st.timings.callbacks > std::time::Duration::ZERO);
    // One factorisation per iteration at least (plus the initial multiplier estimate), one
    // solve per factorisation at least; MUMPS's phases fit inside the whole solve.
    assert!(st.mumps_analyses == 1, "{st:?}");
    assert!(st.mumps_factorizations > st.iterations, "{st:?}");
    assert!(st.mumps_solves >= st.mumps_factorizations, "{st:?}");
    let t = &st.timings;
    let inside = t.mumps_analysis + t.mumps_factorization + t.mumps_solve;
    assert!(t.mumps_factorization > std::time::Duration::ZERO, "{t:?}");
    assert!(inside <= st.wall_time, "{t:?} vs {:?}", st.wall_time);
}
