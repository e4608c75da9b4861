//! Tests that touch process-wide state (working directory, SIGINT), kept in
//! their own test binary.

use ipopt::test_problems::Hs071;
use ipopt::Solver;

#[test]
fn stray_ipopt_opt_is_ignored() {
    let dir = std::env::temp_dir().join(format!("stray-opt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Would stop the solve after one iteration if it were read.
    std::fs::write(dir.join("ipopt.opt"), "max_iter 1\n").unwrap();
    std::env::set_current_dir(&dir).unwrap();
    let sol = Solver::new().unwrap().solve(&mut Hs071::default());
    std::fs::remove_dir_all(&dir).unwrap();
    let sol = sol.expect("the options file must be ignored");
    assert!(sol.stats.iterations > 1);
}

#[cfg(unix)]
#[test]
fn ctrl_c_stops_a_running_solve() {
    use ipopt::{Control, SolveControl, StopReason, StopToken};
    extern "C" {
        fn raise(sig: i32) -> i32;
    }
    let token = StopToken::ctrl_c();
    let mut raised = false;
    let mut obs = |it: &ipopt::Iteration<'_>| {
        if it.iteration == 1 && !raised {
            raised = true;
            // SAFETY: sends SIGINT to this process; the installed handler only sets a flag.
            unsafe { raise(2) };
        }
        Control::Continue
    };
    let control = SolveControl::new()
        .stop_token(token.clone())
        .observer(&mut obs);
    let err = Solver::new()
        .unwrap()
        .solve_with(&mut Hs071::default(), control)
        .unwrap_err();
    assert_eq!(err.stop_reason(), Some(StopReason::StopToken));
    token.reset();
}
