//! Issue 13's re-solve sequences: one `Solver` solving A then B gives, bit for bit,
//! what a fresh solver gives for B, and says why it did not re-optimise. Before the
//! re-solve rule six of these returned wrong answers as `Ok` and five crashed.

mod common;

use common::fingerprint;

use ipopt::test_problems::{
    hessian_switch_sequences, same_structure_sequences, Hs007, Hs071, Rebound, Sequence,
};
use ipopt::{FreshReason, Nlp, Scaling, Solution, SolveControl, SolveError, Solver};

fn solver(options: &[(&str, &str)]) -> Solver {
    let mut s = Solver::new().unwrap();
    s.set_option("tol", 1e-9).unwrap();
    for (name, value) in options {
        s.set_option(name, *value).unwrap();
    }
    s
}

fn stats(r: &Result<Solution, SolveError>) -> &ipopt::SolveStats {
    match r {
        Ok(s) => &s.stats,
        Err(e) => &e.failed().expect("a solve that ran").stats,
    }
}

/// Runs `seq` on one solver and on a fresh one; returns both results for `second`.
fn run(seq: &mut Sequence) -> (Result<Solution, SolveError>, Result<Solution, SolveError>) {
    let mut shared = solver(&seq.before);
    let _ = shared.solve(&mut *seq.first);
    for (name, value) in &seq.between {
        shared.set_option(name, *value).unwrap();
    }
    let again = shared.solve(&mut *seq.second);
    let mut options = seq.before.clone();
    options.extend(seq.between.iter().copied());
    let fresh = solver(&options).solve(&mut *seq.second);
    (again, fresh)
}

#[test]
fn same_structure_sequences_match_a_fresh_solver() {
    let expected = [
        FreshReason::VariableBound { index: 0 }, // HS007 → HS013: x ≥ 0 appears
        FreshReason::VariableBound { index: 0 }, // HS007 → HS021: 2 ≤ x1 ≤ 50 appears
        FreshReason::VariableBound { index: 0 }, // HS021 → HS007: the box disappears
        FreshReason::VariableBound { index: 0 }, // HS013 → HS007
        FreshReason::VariableBound { index: 0 }, // HS071: x1 no longer fixed
        FreshReason::VariableBound { index: 1 }, // HS007: x2 ≤ 1.5 appears
    ];
    let sequences = same_structure_sequences();
    assert_eq!(sequences.len(), expected.len());
    for (mut seq, reason) in sequences.into_iter().zip(expected) {
        let (again, fresh) = run(&mut seq);
        assert_eq!(fingerprint(&again), fingerprint(&fresh), "{}", seq.name);
        let st = stats(&again);
        assert!(!st.reoptimized, "{}", seq.name);
        assert_eq!(st.fresh_reason, Some(reason), "{}", seq.name);
    }
}

#[test]
fn same_structure_sequences_give_the_published_answers() {
    let mut seqs = same_structure_sequences();
    let answers: Vec<_> = seqs.iter_mut().map(|s| run(s).0.unwrap()).collect();
    // HS013 (degenerate at x*: Ipopt stops near it) keeps x ≥ 0 and g ≥ 0.
    let hs013 = &answers[0];
    assert!(hs013.x().iter().all(|&x| x >= -1e-8), "{:?}", hs013.x());
    assert!(
        (hs013.objective() - 1.0).abs() < 1e-2,
        "{}",
        hs013.objective()
    );
    let hs021 = &answers[1];
    assert!(hs021.x()[0] >= 2.0 - 1e-8, "{:?}", hs021.x());
    assert!((hs021.objective() + 99.96).abs() < 1e-6);
    for hs007 in [&answers[2], &answers[3]] {
        assert!((hs007.objective() - Hs007::OPTIMUM).abs() < 1e-8);
        assert!((hs007.constraints()[0] - 4.0).abs() < 1e-8);
    }
    let hs071 = &answers[4];
    assert!((hs071.z_l()[0] - 1.08787).abs() < 1e-4, "{:?}", hs071.z_l());
    assert!((hs071.objective() - Hs071::OPTIMUM).abs() < 1e-6);
    let bounded = &answers[5];
    assert!(
        (bounded.x()[0] - 0.568221).abs() < 1e-6,
        "{:?}",
        bounded.x()
    );
    assert!((bounded.x()[1] - 1.5).abs() < 1e-8, "{:?}", bounded.x());
    assert!((bounded.objective() + 1.2201921).abs() < 1e-6);
}

/// Exact ↔ limited-memory on every classic; five of these used to crash in the
/// restoration phase and the others ignored or half-applied the switch.
#[test]
fn hessian_mode_switches_match_a_fresh_solver() {
    for mut seq in hessian_switch_sequences() {
        let (again, fresh) = run(&mut seq);
        assert_eq!(fingerprint(&again), fingerprint(&fresh), "{}", seq.name);
        let reason = FreshReason::Option {
            name: "hessian_approximation".into(),
        };
        assert_eq!(stats(&again).fresh_reason, Some(reason), "{}", seq.name);
    }
}

#[test]
fn moving_a_finite_bound_still_reoptimizes_and_matches_a_fresh_solver() {
    let mut s = solver(&[]);
    let mut p = Rebound::new(Hs007);
    p.x_u[1] = Some(1.5);
    let first = s.solve(&mut p).unwrap();
    assert_eq!(first.stats.fresh_reason, Some(FreshReason::NoPrevious));
    p.x_u[1] = Some(1.6);
    let again = s.solve(&mut p);
    assert!(stats(&again).reoptimized);
    assert_eq!(stats(&again).fresh_reason, None);
    assert_eq!(fingerprint(&again), fingerprint(&solver(&[]).solve(&mut p)));
    assert!((again.unwrap().x()[1] - 1.6).abs() < 1e-8);
}

#[test]
fn a_safe_option_change_reoptimizes_a_structural_one_does_not() {
    let mut s = solver(&[]);
    let mut p = Hs071::default();
    s.solve(&mut p).unwrap();
    s.set_option("tol", 1e-7).unwrap();
    s.set_option("mu_init", 0.01).unwrap();
    let again = s.solve(&mut p);
    assert!(stats(&again).reoptimized);
    let mut fresh = solver(&[]);
    fresh.set_option("tol", 1e-7).unwrap();
    fresh.set_option("mu_init", 0.01).unwrap();
    assert_eq!(fingerprint(&again), fingerprint(&fresh.solve(&mut p)));

    s.set_option("mu_strategy", "adaptive").unwrap();
    let structural = s.solve(&mut p);
    let reason = FreshReason::Option {
        name: "mu_strategy".into(),
    };
    assert_eq!(stats(&structural).fresh_reason, Some(reason));
    // Setting an option to the value it already has changes nothing.
    s.set_option("mu_strategy", "adaptive").unwrap();
    assert!(stats(&s.solve(&mut p)).reoptimized);
}

#[test]
fn a_fixed_structure_can_still_be_forced() {
    let mut s = solver(&[]);
    s.solve(&mut Hs071::default()).unwrap();
    let forced = s
        .solve_with(&mut Hs071::default(), SolveControl::new().fresh_structure())
        .unwrap();
    assert_eq!(forced.stats.fresh_reason, Some(FreshReason::Requested));
}

/// HS071 with a constant objective factor: big enough that Ipopt's gradient-based
/// scaling is active, so the scaling depends on the start point.
struct Steep {
    inner: Hs071,
    factor: f64,
    user_scaling: Option<f64>,
}

impl Nlp for Steep {
    fn num_variables(&self) -> usize {
        4
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn variable_bounds(&self, l: &mut [f64], u: &mut [f64]) {
        self.inner.variable_bounds(l, u)
    }
    fn constraint_bounds(&self, l: &mut [f64], u: &mut [f64]) {
        self.inner.constraint_bounds(l, u)
    }
    fn initial_point(&self, x: &mut [f64]) {
        self.inner.initial_point(x)
    }
    fn jacobian_sparsity(&self) -> ipopt::Sparsity {
        self.inner.jacobian_sparsity()
    }
    fn hessian_sparsity(&self) -> Option<ipopt::Sparsity> {
        self.inner.hessian_sparsity()
    }
    fn scaling(&self) -> Option<Scaling> {
        self.user_scaling.map(|objective| Scaling {
            objective,
            variables: None,
            constraints: None,
        })
    }
    fn objective(&mut self, x: &[f64], n: bool) -> Result<f64, ipopt::EvalError> {
        Ok(self.factor * self.inner.objective(x, n)?)
    }
    fn gradient(&mut self, x: &[f64], n: bool, g: &mut [f64]) -> Result<(), ipopt::EvalError> {
        self.inner.gradient(x, n, g)?;
        g.iter_mut().for_each(|v| *v *= self.factor);
        Ok(())
    }
    fn constraints(&mut self, x: &[f64], n: bool, g: &mut [f64]) -> Result<(), ipopt::EvalError> {
        self.inner.constraints(x, n, g)
    }
    fn jacobian_values(
        &mut self,
        x: &[f64],
        n: bool,
        v: &mut [f64],
    ) -> Result<(), ipopt::EvalError> {
        self.inner.jacobian_values(x, n, v)
    }
    fn hessian_values(
        &mut self,
        x: &[f64],
        n: bool,
        s: f64,
        l: &[f64],
        v: &mut [f64],
    ) -> Result<(), ipopt::EvalError> {
        self.inner.hessian_values(x, n, s * self.factor, l, v)
    }
}

#[test]
fn a_changed_scaling_is_a_fresh_structure() {
    let steep = |factor, user_scaling| Steep {
        inner: Hs071::default(),
        factor,
        user_scaling,
    };
    // Gradient-based scaling (Ipopt's default) at another start point.
    let mut s = solver(&[]);
    let mut p = steep(100.0, None);
    let cold = s.solve(&mut p).unwrap();
    let ws = cold.warm_start();
    let warm = s.solve_with(&mut p, SolveControl::new().warm_start(&ws));
    assert_eq!(stats(&warm).fresh_reason, Some(FreshReason::Scaling));
    let fresh = solver(&[]).solve_with(&mut p, SolveControl::new().warm_start(&ws));
    assert_eq!(fingerprint(&warm), fingerprint(&fresh));
    // Back to the cold start: its scaling again differs; once more, it is the same.
    assert_eq!(
        stats(&s.solve(&mut p)).fresh_reason,
        Some(FreshReason::Scaling)
    );
    assert!(stats(&s.solve(&mut p)).reoptimized);
    // Small gradients everywhere: scaling stays 1 and a warm start re-optimises.
    let mut flat = steep(1.0, None);
    let cold = s.solve(&mut flat).unwrap();
    let ws = cold.warm_start();
    assert!(stats(&s.solve_with(&mut flat, SolveControl::new().warm_start(&ws))).reoptimized);

    // User scaling: a changed objective factor.
    let mut s = solver(&[("nlp_scaling_method", "user-scaling")]);
    s.solve(&mut steep(1.0, Some(2.0))).unwrap();
    assert!(stats(&s.solve(&mut steep(1.0, Some(2.0)))).reoptimized);
    let changed = s.solve(&mut steep(1.0, Some(0.5)));
    assert_eq!(stats(&changed).fresh_reason, Some(FreshReason::Scaling));
}

/// Every variable fixed: Ipopt 3.11 answers without building an algorithm, so a
/// re-optimisation afterwards threw (found by `resolve_property.rs`).
#[test]
fn after_an_all_fixed_problem_the_next_solve_is_fresh() {
    use ipopt::test_problems::Hs021;
    let mut all_fixed = Rebound::new(Hs021);
    all_fixed.x_l = vec![Some(2.0), Some(0.0)];
    all_fixed.x_u = vec![Some(2.0), Some(0.0)];
    let mut s = solver(&[]);
    let first = s.solve(&mut all_fixed).unwrap();
    assert_eq!(first.x(), &[2.0, 0.0]);
    for _ in 0..2 {
        let again = s.solve(&mut all_fixed);
        assert_eq!(stats(&again).fresh_reason, Some(FreshReason::NoPrevious));
        assert_eq!(
            fingerprint(&again),
            fingerprint(&solver(&[]).solve(&mut all_fixed))
        );
    }
    let free = s.solve(&mut Hs021);
    assert_eq!(
        fingerprint(&free),
        fingerprint(&solver(&[]).solve(&mut Hs021))
    );
}
