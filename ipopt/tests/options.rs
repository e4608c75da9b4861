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
