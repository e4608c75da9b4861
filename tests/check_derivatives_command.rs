//! `tool-manip check-derivatives` on P0: every finite-difference check and Ipopt's checker pass.

mod common;

use common::{assert_exit, run_in, stdout, Scratch};

#[test]
fn p0_derivatives_pass_and_ipopt_gives_its_verdict() {
    let dir = Scratch::new("check-derivatives");
    let out = run_in(dir.path(), &["check-derivatives", "--points", "1"]);
    assert_exit(&out, 0);
    let text = stdout(&out);
    assert!(text.contains("point 1 (perturbed guess)"), "{text}");
    assert_eq!(
        text.matches("  ok").count(),
        6,
        "gradient, Jacobian, Hessian at 2 points: {text}"
    );
    assert!(text.contains("outside pattern 0"));
    assert!(
        text.contains("Ipopt derivative_test") && text.contains("no errors detected"),
        "{text}"
    );
}

#[test]
fn oversized_horizon_is_refused_before_allocating() {
    let dir = Scratch::new("check-derivatives-big");
    let out = run_in(
        dir.path(),
        &["check-derivatives", "--set", "task.knots=100000"],
    );
    assert_exit(&out, 2);
    assert!(String::from_utf8_lossy(&out.stderr).contains("task.knots"));
}

/// Ipopt's checker grows faster than cubically with the horizon: past 60 knots (or 100
/// perturbed points) the command is refused up front instead of running for hours.
#[test]
fn checker_sizes_beyond_their_limits_are_refused() {
    let dir = Scratch::new("check-derivatives-limits");
    for (flag, value) in [("--ipopt-knots", "100000"), ("--points", "1000000")] {
        let out = run_in(dir.path(), &["check-derivatives", flag, value]);
        assert_exit(&out, 2);
        assert!(String::from_utf8_lossy(&out.stderr).contains(flag));
    }
}
