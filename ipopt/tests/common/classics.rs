// Classic problems solved to their published optima; included by
// tests/classics.rs (MUMPS) and tests/classics_native.rs (the native KKT
// solver), each defining `KKT`.

use ipopt::test_problems::{Hs001, Hs007, Hs071, Infeasible, RangedQp};
use ipopt::{SolveControl, Solver, Status};

fn solver() -> Solver {
    let mut s = Solver::new().unwrap();
    s.set_option("kkt_solver", KKT).unwrap();
    s.set_option("tol", 1e-9).unwrap();
    s
}

fn assert_close(a: f64, b: f64, rel: f64) {
    assert!((a - b).abs() <= rel * b.abs().max(1.0), "{a} vs {b}");
}

#[test]
fn hs071_exact_hessian_reaches_published_optimum() {
    let sol = solver().solve(&mut Hs071::default()).unwrap();
    assert_eq!(sol.status, Status::SolveSucceeded);
    assert_close(sol.objective(), Hs071::OPTIMUM, 1e-7);
    for (x, x_opt) in sol.x().iter().zip(Hs071::X_OPT) {
        assert!((x - x_opt).abs() < 1e-3, "{x} vs {x_opt}");
    }
    // Constraints at the solution: product ≥ 25 active, Σx² = 40.
    assert!(
        (sol.iterate.g[0] - 25.0).abs() < 1e-6,
        "{}",
        sol.iterate.g[0]
    );
    assert!(
        (sol.iterate.g[1] - 40.0).abs() < 1e-8,
        "{}",
        sol.iterate.g[1]
    );
    assert!(sol.stats.iterations > 3 && sol.stats.iterations < 30);
}

#[test]
fn hs071_lbfgs_reaches_same_optimum() {
    let mut s = solver();
    s.set_option("hessian_approximation", "limited-memory")
        .unwrap();
    let sol = s.solve(&mut Hs071::default()).unwrap();
    assert_close(sol.objective(), Hs071::OPTIMUM, 1e-7);
}

#[test]
fn hs071_warm_resolve_takes_fewer_iterations_and_reoptimizes() {
    let mut s = solver();
    let mut p = Hs071::default();
    let cold = s.solve(&mut p).unwrap();
    assert!(!cold.stats.reoptimized);
    s.set_option("mu_init", 1e-6).unwrap();
    s.set_option("warm_start_bound_push", 1e-9).unwrap();
    s.set_option("warm_start_mult_bound_push", 1e-9).unwrap();
    let ws = cold.warm_start();
    let warm = s
        .solve_with(&mut p, SolveControl::new().warm_start(&ws))
        .unwrap();
    assert!(warm.stats.reoptimized);
    assert!(
        warm.stats.iterations < cold.stats.iterations,
        "{} vs {}",
        warm.stats.iterations,
        cold.stats.iterations
    );
    assert_close(warm.objective(), cold.objective(), 1e-9);
}

#[test]
fn changed_structure_is_solved_from_scratch() {
    let mut s = solver();
    s.solve(&mut Hs071::default()).unwrap();
    let sol = s.solve(&mut Hs007).unwrap();
    assert!(!sol.stats.reoptimized);
    assert_close(sol.objective(), Hs007::OPTIMUM, 1e-8);
}

#[test]
fn hs007_equality_only() {
    let sol = solver().solve(&mut Hs007).unwrap();
    assert_close(sol.objective(), Hs007::OPTIMUM, 1e-8);
    assert!(sol.x()[0].abs() < 1e-6);
    assert_close(sol.x()[1], 3f64.sqrt(), 1e-7);
}

#[test]
fn hs001_without_constraints() {
    let sol = solver().solve(&mut Hs001).unwrap();
    assert!(sol.objective() < 1e-12, "{}", sol.objective());
    assert_close(sol.x()[0], 1.0, 1e-6);
    assert_close(sol.x()[1], 1.0, 1e-6);
    assert!(sol.iterate.g.is_empty() && sol.iterate.lambda.is_empty());
}

#[test]
fn ranged_rows_active_at_upper_ends() {
    let sol = solver().solve(&mut RangedQp).unwrap();
    assert_close(sol.objective(), 4.25, 1e-8);
    assert_close(sol.x()[0], 1.0, 1e-7);
    assert!(sol.x()[1].abs() < 1e-7);
    // Upper ends active: Ipopt's multipliers are the KKT values (2.5, 1.5).
    assert_close(sol.iterate.lambda[0], 2.5, 1e-6);
    assert_close(sol.iterate.lambda[1], 1.5, 1e-6);
}

#[test]
fn fixed_variable_keeps_its_value_and_the_optimum() {
    let mut p = Hs071 {
        fixed_x1: Some(1.0),
        ..Hs071::default()
    };
    let sol = solver().solve(&mut p).unwrap();
    assert_eq!(sol.x()[0], 1.0);
    assert_close(sol.objective(), Hs071::OPTIMUM, 1e-7);
}

#[test]
fn locally_infeasible_problem_is_an_error_not_a_solution() {
    let err = solver().solve(&mut Infeasible).unwrap_err();
    assert_eq!(
        err.status(),
        Some(Status::InfeasibleProblemDetected),
        "{err}"
    );
    let failed = err.failed().unwrap();
    assert!(failed.last_iterate.is_some());
    // The solver is still usable.
    let sol = solver().solve(&mut Hs007).unwrap();
    assert_close(sol.objective(), Hs007::OPTIMUM, 1e-8);
}

#[test]
fn a_failed_runs_last_iterate_warm_starts_the_next_attempt() {
    let mut s = solver();
    s.set_option("max_iter", 4).unwrap();
    let err = s.solve(&mut Hs071::default()).unwrap_err();
    assert_eq!(err.status(), Some(Status::MaximumIterationsExceeded));
    let ws = err
        .failed()
        .unwrap()
        .warm_start()
        .expect("Ipopt got that far");
    assert_eq!(err.last_iterate().unwrap().x, ws.x);
    s.set_option("max_iter", 100).unwrap();
    let sol = s
        .solve_with(&mut Hs071::default(), SolveControl::new().warm_start(&ws))
        .unwrap();
    assert_close(sol.objective(), Hs071::OPTIMUM, 1e-7);
    // The multipliers are on the solution: x1 = 1 sits on its lower bound.
    assert!(sol.z_l()[0] > 1.0 && sol.z_u().iter().all(|&z| z < 1e-6));
    assert_eq!(sol.lambda().len(), 2);
    assert_eq!(Status::from_code(sol.status.code()), sol.status);
}
