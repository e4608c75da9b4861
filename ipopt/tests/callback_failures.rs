//! Callbacks that fail, return NaN or panic: Ipopt stops cleanly, a panic
//! resumes in the caller, and the next solve works.

mod common;

use common::forward_to_inner;

use std::panic::{catch_unwind, AssertUnwindSafe};

use ipopt::test_problems::Hs071;
use ipopt::{Control, EvalError, Nlp, SolveControl, SolveError, Solver, StopReason};

#[derive(Clone, Copy, Debug, PartialEq)]
enum Where {
    F,
    GradF,
    G,
    Jac,
    Hess,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum How {
    Error,
    Nan,
    Panic,
}

/// HS071 that misbehaves in one callback from its `after`-th call on.
struct Faulty {
    inner: Hs071,
    at: Where,
    how: How,
    after: usize,
    calls: usize,
}

impl Faulty {
    fn new(at: Where, how: How, after: usize) -> Self {
        Self {
            inner: Hs071::default(),
            at,
            how,
            after,
            calls: 0,
        }
    }

    fn fault(&mut self, here: Where, out: &mut [f64]) -> Result<(), EvalError> {
        if here != self.at {
            return Ok(());
        }
        self.calls += 1;
        if self.calls <= self.after {
            return Ok(());
        }
        match self.how {
            How::Error => Err(EvalError(format!("{here:?} refused"))),
            How::Nan => {
                out.fill(f64::NAN);
                Ok(())
            }
            How::Panic => panic!("boom in {here:?}"),
        }
    }
}

impl Nlp for Faulty {
    forward_to_inner!(inner: variable_bounds, constraint_bounds, initial_point, jacobian_sparsity, hessian_sparsity);
    fn num_variables(&self) -> usize {
        4
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn objective(&mut self, x: &[f64], n: bool) -> Result<f64, EvalError> {
        let mut v = [self.inner.objective(x, n)?];
        self.fault(Where::F, &mut v)?;
        Ok(v[0])
    }
    fn gradient(&mut self, x: &[f64], n: bool, g: &mut [f64]) -> Result<(), EvalError> {
        self.inner.gradient(x, n, g)?;
        self.fault(Where::GradF, g)
    }
    fn constraints(&mut self, x: &[f64], n: bool, g: &mut [f64]) -> Result<(), EvalError> {
        self.inner.constraints(x, n, g)?;
        self.fault(Where::G, g)
    }
    fn jacobian_values(&mut self, x: &[f64], n: bool, v: &mut [f64]) -> Result<(), EvalError> {
        self.inner.jacobian_values(x, n, v)?;
        self.fault(Where::Jac, v)
    }
    fn hessian_values(
        &mut self,
        x: &[f64],
        n: bool,
        s: f64,
        l: &[f64],
        v: &mut [f64],
    ) -> Result<(), EvalError> {
        self.inner.hessian_values(x, n, s, l, v)?;
        self.fault(Where::Hess, v)
    }
}

const ALL: [Where; 5] = [Where::F, Where::GradF, Where::G, Where::Jac, Where::Hess];

fn assert_next_solve_works(solver: &mut Solver) {
    let sol = solver.solve(&mut Hs071::default()).unwrap();
    assert!((sol.objective() - Hs071::OPTIMUM).abs() < 1e-6);
}

#[test]
fn errors_and_nans_end_in_a_typed_failure() {
    for how in [How::Error, How::Nan] {
        for at in ALL {
            for after in [0, 3] {
                let mut solver = Solver::new().unwrap();
                let result = solver.solve(&mut Faulty::new(at, how, after));
                let err = result.expect_err(&format!("{at:?} {how:?} {after} should fail"));
                assert!(matches!(err, SolveError::Failed(_)), "{err}");
                assert!(!err.status().unwrap().is_success());
                // NaN output is reported as an evaluation error too.
                let eval = err.failed().unwrap().eval_error.clone();
                assert!(eval.is_some(), "{at:?} {how:?}: {err}");
                assert_next_solve_works(&mut solver);
            }
        }
    }
}

#[test]
fn panics_resume_in_the_caller_and_the_solver_survives() {
    for at in ALL {
        for after in [0, 3] {
            let mut solver = Solver::new().unwrap();
            let mut p = Faulty::new(at, How::Panic, after);
            let caught = catch_unwind(AssertUnwindSafe(|| solver.solve(&mut p)));
            let payload = caught.expect_err("the panic must reach the caller");
            let msg = payload
                .downcast_ref::<String>()
                .cloned()
                .unwrap_or_default();
            assert!(msg.contains("boom"), "{msg}");
            // Panicked exactly once: no callback ran after the panic.
            assert_eq!(p.calls, after + 1, "{at:?}");
            assert_next_solve_works(&mut solver);
        }
    }
}

#[test]
fn observer_panic_and_stop() {
    let mut solver = Solver::new().unwrap();
    let mut obs = |it: &ipopt::Iteration<'_>| {
        if it.iteration == 2 {
            panic!("observer boom");
        }
        Control::Continue
    };
    let caught = catch_unwind(AssertUnwindSafe(|| {
        solver.solve_with(
            &mut Hs071::default(),
            SolveControl::new().observer(&mut obs),
        )
    }));
    assert!(caught.is_err());
    assert_next_solve_works(&mut solver);

    let mut seen = Vec::new();
    let mut stop_at_3 = |it: &ipopt::Iteration<'_>| {
        seen.push(it.current_x().expect("regular iterations expose x"));
        if it.iteration == 3 {
            Control::Stop
        } else {
            Control::Continue
        }
    };
    let err = solver
        .solve_with(
            &mut Hs071::default(),
            SolveControl::new().observer(&mut stop_at_3),
        )
        .unwrap_err();
    assert_eq!(err.stop_reason(), Some(StopReason::Observer));
    assert_eq!(err.status(), Some(ipopt::Status::UserRequestedStop));
    assert_eq!(seen.len(), 4);
    // Iteration 0 is the start point (1, 5, 5, 1) pushed 1e-2 into the bounds.
    let start = [1.01, 4.96, 4.96, 1.01];
    for (x, s) in seen[0].iter().zip(start) {
        assert!((x - s).abs() < 1e-6, "{:?}", seen[0]);
    }
    assert_ne!(seen[1], seen[0]);
    assert_next_solve_works(&mut solver);
}

/// Ipopt keeps no statistics after an evaluation exception; the count comes
/// from its iterate data and matches what the observer saw.
#[test]
fn iterations_are_counted_after_an_invalid_number() {
    let mut seen = Vec::new();
    let mut obs = |it: &ipopt::Iteration<'_>| {
        seen.push(it.iteration);
        Control::Continue
    };
    let mut p = Faulty::new(Where::Hess, How::Nan, 4);
    let err = Solver::new()
        .unwrap()
        .solve_with(&mut p, SolveControl::new().observer(&mut obs))
        .unwrap_err();
    assert_eq!(
        err.status(),
        Some(ipopt::Status::InvalidNumberDetected),
        "{err}"
    );
    let failed = err.failed().unwrap();
    let last = *seen.last().unwrap();
    assert!(last >= 2, "{seen:?}");
    assert_eq!(failed.stats.iterations, last, "{seen:?}");
    assert!(failed.stats.evaluations.hessian >= 4, "{:?}", failed.stats);
    assert!(failed.eval_error.is_some(), "{err}");
    assert!(
        err.to_string()
            .contains(&format!("after {last} iterations")),
        "{err}"
    );
}

/// One objective evaluation fails (Ipopt backtracks) and the problem later
/// proves infeasible: the failure is not reported as the cause.
#[test]
fn an_error_ipopt_recovered_from_is_not_attached_to_a_later_failure() {
    use ipopt::test_problems::Infeasible;
    struct OnceBad {
        inner: Infeasible,
        calls: usize,
    }
    impl Nlp for OnceBad {
        forward_to_inner!(inner: num_variables, num_constraints, variable_bounds,
            constraint_bounds, initial_point, jacobian_sparsity, hessian_sparsity,
            gradient, constraints, jacobian_values, hessian_values);
        fn objective(&mut self, x: &[f64], n: bool) -> Result<f64, EvalError> {
            self.calls += 1;
            if self.calls == 3 {
                return Ok(f64::NAN);
            }
            self.inner.objective(x, n)
        }
    }
    let mut p = OnceBad {
        inner: Infeasible,
        calls: 0,
    };
    let err = Solver::new().unwrap().solve(&mut p).unwrap_err();
    assert!(p.calls > 3, "the bad evaluation happened");
    assert_eq!(
        err.status(),
        Some(ipopt::Status::InfeasibleProblemDetected),
        "{err}"
    );
    assert_eq!(err.failed().unwrap().eval_error, None, "{err}");
    assert!(!err.to_string().contains("evaluation failed"), "{err}");
}
