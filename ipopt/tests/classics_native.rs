//! The classic problems of tests/classics.rs again, every KKT system
//! answered by the native solver (MUMPS only where it falls back).

const KKT: &str = "native";
include!("common/classics.rs");

#[test]
fn native_solver_does_the_factorisations() {
    let sol = solver().solve(&mut Hs071::default()).unwrap();
    let st = &sol.stats;
    let kkt = &st.kkt;
    assert_eq!(kkt.solver, ipopt::KktSolver::Native);
    assert_eq!(kkt.analyses, 1, "{kkt:?}");
    assert!(
        kkt.factorizations + kkt.fallbacks() > st.iterations,
        "{kkt:?}"
    );
    assert!(
        kkt.factorizations > 0 && kkt.solves >= kkt.factorizations,
        "{kkt:?}"
    );
    // MUMPS factorises exactly the systems handed back to it.
    assert_eq!(st.mumps_factorizations, kkt.fallbacks(), "{st:?}");
    assert_eq!(kkt.inertia_mismatches, 0);
    let inside = kkt.analysis_time + kkt.factorization_time + kkt.solve_time;
    assert!(inside > std::time::Duration::ZERO && inside <= st.wall_time);
}

#[test]
fn same_optimum_and_iterations_as_mumps() {
    let mut mumps = Solver::new().unwrap();
    mumps.set_option("kkt_solver", "mumps").unwrap();
    mumps.set_option("tol", 1e-9).unwrap();
    for (name, make) in ipopt::test_problems::classics() {
        let a = mumps.solve(&mut *make());
        let b = solver().solve(&mut *make());
        match (a, b) {
            (Ok(a), Ok(b)) => {
                assert_close(b.objective(), a.objective(), 1e-9);
                assert_eq!(a.stats.iterations, b.stats.iterations, "{name}");
            }
            (Err(a), Err(b)) => assert_eq!(a.status(), b.status(), "{name}"),
            (a, b) => panic!(
                "{name}: mumps {:?} vs native {:?}",
                a.map(|s| s.status),
                b.map(|s| s.status)
            ),
        }
    }
}

#[test]
fn unknown_kkt_solver_is_refused_with_the_choices() {
    let mut s = Solver::new().unwrap();
    let err = s.set_option("kkt_solver", "ma27").unwrap_err();
    assert!(err.reason.contains("mumps or native"), "{err}");
    assert!(s.set_option("kkt_solver", 1).is_err());
    assert_eq!(s.kkt_solver(), ipopt::KktSolver::process_default());
    s.set_option("kkt_solver", "native").unwrap();
    assert_eq!(s.kkt_solver(), ipopt::KktSolver::Native);
}
