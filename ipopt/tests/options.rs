//! Options: typos and wrong types are errors naming the option; deadlines
//! and stop tokens end a solve.

use std::time::Duration;

use ipopt::test_problems::Hs071;
use ipopt::{Control, SolveControl, Solver, Status, StopReason, StopToken};

#[test]
fn rejected_options_name_themselves() {
    let mut s = Solver::new().unwrap();
    let e = s.set_option("tolerance", 1e-8).unwrap_err();
    assert_eq!(e.name, "tolerance");
    assert!(e.to_string().contains("tolerance"));
    // Wrong type: max_iter is an integer option.
    assert!(s.set_option("max_iter", 10.5).is_err());
    assert!(s.set_option("max_iter", "ten").is_err());
    // Out of range, bad enum value, NaN.
    assert!(s.set_option("tol", -1.0).is_err());
    assert!(s.set_option("mu_strategy", "sometimes").is_err());
    assert!(s.set_option("tol", f64::NAN).is_err());
    // Absent in 3.11.
    let e = s.set_option("max_wall_time", 1.0).unwrap_err();
    assert!(e.reason.contains("3.11"), "{e}");
    // None of it changed the solver.
    s.set_option("max_iter", 100).unwrap();
    let sol = s.solve(&mut Hs071::default()).unwrap();
    assert!((sol.objective() - Hs071::OPTIMUM).abs() < 1e-6);
}

#[test]
fn max_iter_is_honoured() {
    let mut s = Solver::new().unwrap();
    s.set_option("max_iter", 2).unwrap();
    let err = s.solve(&mut Hs071::default()).unwrap_err();
    assert_eq!(err.status(), Some(Status::MaximumIterationsExceeded));
    assert_eq!(err.failed().unwrap().stats.iterations, 2);
}

#[test]
fn deadline_stops_the_solve() {
    let mut s = Solver::new().unwrap();
    let mut slow = |_: &ipopt::Iteration<'_>| {
        std::thread::sleep(Duration::from_millis(20));
        Control::Continue
    };
    let control = SolveControl::new()
        .deadline(Duration::from_millis(50))
        .observer(&mut slow);
    let err = s.solve_with(&mut Hs071::default(), control).unwrap_err();
    assert_eq!(err.stop_reason(), Some(StopReason::Deadline));
    assert_eq!(err.status(), Some(Status::UserRequestedStop));
    assert!(err.failed().unwrap().stats.iterations < 8);
}

#[test]
fn stop_token_stops_the_solve_from_another_thread() {
    let mut s = Solver::new().unwrap();
    let token = StopToken::new();
    let remote = token.clone();
    let mut count = 0;
    let mut obs = |_: &ipopt::Iteration<'_>| {
        count += 1;
        if count == 2 {
            // Stands in for a Ctrl-C handler on another thread.
            std::thread::spawn({
                let remote = remote.clone();
                move || remote.stop()
            })
            .join()
            .unwrap();
        }
        Control::Continue
    };
    let control = SolveControl::new()
        .stop_token(token.clone())
        .observer(&mut obs);
    let err = s.solve_with(&mut Hs071::default(), control).unwrap_err();
    assert_eq!(err.stop_reason(), Some(StopReason::StopToken));
    token.reset();
    assert!(s
        .solve_with(&mut Hs071::default(), SolveControl::new().stop_token(token))
        .is_ok());
}

#[test]
fn option_errors_carry_ipopts_reason() {
    let mut s = Solver::new().unwrap();
    let generic = "unknown name, wrong type or value out of range";
    for (name, value) in [
        ("tol", ipopt::OptionValue::from(-1.0)),
        ("mu_strategy", "sometimes".into()),
        ("max_iter", 10.5.into()),
        ("max_iter", "ten".into()),
    ] {
        let e = s.set_option(name, value).unwrap_err();
        assert!(!e.reason.contains(generic), "{e}");
        assert!(!e.reason.is_empty(), "{e}");
        println!("{e}");
    }
    let e = s.set_option("tolerance", 1e-8).unwrap_err();
    assert!(e.reason.contains("unknown option"), "{e}");
}

#[test]
fn lossless_numbers_are_converted_to_the_options_type() {
    use ipopt::OptionValue;
    let mut s = Solver::new().unwrap();
    s.set_option("tol", 1).unwrap();
    s.set_option("max_iter", 100.0).unwrap();
    let get = |s: &Solver, name: &str| {
        s.options()
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.clone())
    };
    assert_eq!(get(&s, "tol"), Some(OptionValue::Num(1.0)));
    assert_eq!(get(&s, "max_iter"), Some(OptionValue::Int(100)));
    assert!(s.set_option("max_iter", 1e12).is_err(), "beyond i32");
    let sol = s.solve(&mut Hs071::default()).unwrap();
    assert!((sol.objective() - Hs071::OPTIMUM).abs() < 1e-3);
}

#[test]
fn unavailable_linear_solver_is_refused_at_set_option() {
    let mut s = Solver::new().unwrap();
    let e = s.set_option("linear_solver", "ma27").unwrap_err();
    assert_eq!(e.name, "linear_solver");
    assert!(e.reason.contains("not available"), "{e}");
    assert!(s.options().iter().all(|(n, _)| n != "linear_solver"));
    // The built-in one is accepted, and the solver still works.
    s.set_option("linear_solver", "mumps").unwrap();
    assert!(s.solve(&mut Hs071::default()).is_ok());
}

#[test]
fn options_the_solver_manages_are_refused_and_overrides_are_reported() {
    let mut s = Solver::new().unwrap();
    let e = s.set_option("warm_start_init_point", "yes").unwrap_err();
    assert!(e.reason.contains("SolveControl::warm_start"), "{e}");
    assert!(s.set_option("warm_start_same_structure", "yes").is_err());
    assert!(s
        .options()
        .iter()
        .all(|(n, _)| !n.starts_with("warm_start")));

    // An exact Hessian asked for a problem that has none.
    struct NoHessian(Hs071);
    impl ipopt::Nlp for NoHessian {
        fn num_variables(&self) -> usize {
            4
        }
        fn num_constraints(&self) -> usize {
            2
        }
        fn variable_bounds(&self, l: &mut [f64], u: &mut [f64]) {
            self.0.variable_bounds(l, u)
        }
        fn constraint_bounds(&self, l: &mut [f64], u: &mut [f64]) {
            self.0.constraint_bounds(l, u)
        }
        fn initial_point(&self, x: &mut [f64]) {
            self.0.initial_point(x)
        }
        fn jacobian_sparsity(&self) -> ipopt::Sparsity {
            self.0.jacobian_sparsity()
        }
        fn hessian_sparsity(&self) -> Option<ipopt::Sparsity> {
            None
        }
        fn objective(&mut self, x: &[f64], n: bool) -> Result<f64, ipopt::EvalError> {
            self.0.objective(x, n)
        }
        fn gradient(&mut self, x: &[f64], n: bool, g: &mut [f64]) -> Result<(), ipopt::EvalError> {
            self.0.gradient(x, n, g)
        }
        fn constraints(
            &mut self,
            x: &[f64],
            n: bool,
            g: &mut [f64],
        ) -> Result<(), ipopt::EvalError> {
            self.0.constraints(x, n, g)
        }
        fn jacobian_values(
            &mut self,
            x: &[f64],
            n: bool,
            v: &mut [f64],
        ) -> Result<(), ipopt::EvalError> {
            self.0.jacobian_values(x, n, v)
        }
    }
    s.set_option("hessian_approximation", "exact").unwrap();
    let sol = s.solve(&mut NoHessian(Hs071::default())).unwrap();
    let o = &sol.stats.overridden_options;
    assert_eq!(o.len(), 1, "{o:?}");
    assert_eq!(o[0].name, "hessian_approximation");
    assert_eq!(o[0].used, ipopt::OptionValue::from("limited-memory"));
    // With a Hessian, nothing is overridden.
    let sol = s.solve(&mut Hs071::default()).unwrap();
    assert!(sol.stats.overridden_options.is_empty());
}

/// Two options Ipopt accepts one by one but refuses together end the solve before its
/// first iteration: the statistics say 0 iterations, not the count Ipopt's data still
/// holds from the solve before (or its uninitialised counter), and the next solve with a
/// valid combination still works.
#[test]
fn a_solve_refused_before_it_starts_counts_no_iterations() {
    let mut s = Solver::new().unwrap();
    s.set_option("mu_strategy", "monotone").unwrap();
    let first = s.solve(&mut Hs071::default()).unwrap();
    assert!(first.stats.iterations > 0);
    s.set_option("mehrotra_algorithm", "yes").unwrap();
    for _ in 0..2 {
        let err = s.solve(&mut Hs071::default()).unwrap_err();
        assert_eq!(err.status(), Some(Status::InvalidOption), "{err}");
        let stats = &err.failed().unwrap().stats;
        assert_eq!(stats.iterations, 0, "{stats:?}");
        assert!(stats.dual_infeasibility.is_nan(), "{stats:?}");
    }
    s.set_option("mehrotra_algorithm", "no").unwrap();
    let again = s.solve(&mut Hs071::default()).unwrap();
    assert_eq!(again.stats.iterations, first.stats.iterations);
}
