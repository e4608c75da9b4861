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
