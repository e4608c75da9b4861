//! The assembled trajectory NLP: pattern sizes of MODEL.md §2.10, every
//! derivative against finite differences for all catalogue tools and an
//! off-centre COM (no wrong values, nothing outside the pattern), and Ipopt's
//! own second-order derivative test.

use ipopt::derivative_test::{self, Order};
use ipopt::fd::{check_gradient, check_hessian, check_jacobian, FdOptions};
use ipopt::Nlp;
use tool_manip::planner::TrajectoryNlp;
use tool_manip::scenario::Scenario;

fn scenario(sets: &[&str]) -> Scenario {
    let mut s = Scenario::p0();
    for set in sets {
        s.apply_override(set).unwrap();
    }
    s.validate().unwrap();
    s
}

/// Deterministic perturbation of the initial point: angles ±0.05 rad, forces ±0.5 N.
fn perturbed(x0: &[f64], seed: u64) -> Vec<f64> {
    let mut rng = tool_manip::rng::Rng::new(seed);
    x0.iter()
        .enumerate()
        .map(|(i, &v)| v + rng.uniform(-0.5, 0.5) * if i % 9 < 3 { 0.1 } else { 1.0 })
        .collect()
}

#[test]
fn pattern_sizes_match_model_md() {
    let t1 = TrajectoryNlp::new(&Scenario::p0());
    assert_eq!(t1.num_variables(), 1449);
    assert_eq!(t1.num_constraints(), 2574);
    assert_eq!(t1.jacobian_sparsity().nnz(), 8046);
    assert_eq!(t1.hessian_sparsity().unwrap().nnz(), 1932);
    let t2 = TrajectoryNlp::new(&scenario(&["tool=\"T2\""]));
    assert_eq!(t2.jacobian_sparsity().nnz(), 8207);
}

#[test]
fn derivatives_match_finite_differences_for_every_tool() {
    let opts = FdOptions {
        step: 1e-6,
        rel_tol: 1e-6,
        abs_tol: 1e-6,
    };
    let cases: [&[&str]; 5] = [
        &["task.knots=12", "task.rate_theta_o_rad=0.1"],
        &["task.knots=12", "task.rate_theta_o_rad=0.1", "tool=\"T2\""],
        &["task.knots=12", "task.rate_theta_o_rad=0.1", "tool=\"T3\""],
        &["task.knots=12", "task.rate_theta_o_rad=0.1", "tool=\"T4\""],
        &[
            "task.knots=12",
            "task.rate_theta_o_rad=0.1",
            "object.com_m=[0.035, 0.06]",
            "grasp.theta_s_rad=0.1",
        ],
    ];
    for (c, sets) in cases.iter().enumerate() {
        let mut nlp = TrajectoryNlp::new(&scenario(sets));
        let m = nlp.num_constraints();
        for point in 0..3 {
            let x = perturbed(nlp.initial_point_ref(), 10 * c as u64 + point);
            let lambda: Vec<f64> = perturbed(&vec![0.0; m], 99 + point)
                .iter()
                .map(|v| 4.0 * v)
                .collect();
            let g = check_gradient(&mut nlp, &x, &opts).unwrap();
            let j = check_jacobian(&mut nlp, &x, &opts).unwrap();
            let h = check_hessian(&mut nlp, &x, 0.7, &lambda, &opts).unwrap();
            for (what, r) in [("gradient", &g), ("jacobian", &j), ("hessian", &h)] {
                assert!(r.passed(), "case {sets:?} point {point} {what}: {r:?}");
                assert!(r.max_abs_error < 1e-6, "{what}: {}", r.max_abs_error);
            }
        }
    }
}

#[test]
fn ipopt_second_order_derivative_test_reports_no_error() {
    for sets in [
        &["task.knots=20", "task.rate_theta_o_rad=0.06"][..],
        &[
            "task.knots=20",
            "task.rate_theta_o_rad=0.06",
            "tool=\"T2\"",
            "grasp.moment_max_nm=0.03",
        ],
    ] {
        let mut nlp = TrajectoryNlp::new(&scenario(sets));
        let report = derivative_test::run(&mut nlp, Order::Second, 1e-5).unwrap();
        assert!(report.passed(), "{sets:?}: {report:?}");
    }
}
