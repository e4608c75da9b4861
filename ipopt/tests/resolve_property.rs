//! Property: any sequence of problems, bound changes, warm starts and option
//! switches on one `Solver` gives, bit for bit, what a fresh solver with the same
//! options gives at every step.
//!
//! A small seeded generator (xorshift) instead of `proptest`: no new dependency,
//! every case is reproducible from the seed printed on failure, and the cases
//! need no shrinking to read (a handful of steps each).

mod common;

use common::fingerprint;

use ipopt::test_problems::{Hs007, Hs013, Hs021, Hs071, Rebound};
use ipopt::{Nlp, OptionValue, SolveControl, Solver, WarmStart};

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn chance(&mut self, percent: u64) -> bool {
        self.next() % 100 < percent
    }
    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// A problem of one of the same-structure families (n = 2, m = 1: HS007, HS013,
/// HS021; or HS071), drawn from `seed`; `shift` moves its finite bound edits.
fn problem(seed: u64, family: usize, shift: f64) -> Box<dyn Nlp> {
    let rng = &mut Rng(seed);
    if family == 1 {
        return Box::new(bounds_changed(rng, Hs071::default(), 1.0, 5.0, shift));
    }
    match rng.below(3) {
        0 => Box::new(bounds_changed(rng, Hs007, -3.0, 3.0, shift)),
        1 => Box::new(bounds_changed(rng, Hs013, 0.0, 3.0, shift)),
        _ => Box::new(bounds_changed(rng, Hs021, 2.0, 50.0, shift)),
    }
}

/// Random bound edits: a finite bound moved, made infinite or finite, a variable
/// fixed, a row made an equality or an inequality. Bounds stay ordered.
fn bounds_changed<P: Nlp>(rng: &mut Rng, p: P, lo: f64, hi: f64, shift: f64) -> Rebound<P> {
    let mut r = Rebound::new(p);
    for j in 0..r.x_l.len() {
        let a = lo + (hi - lo) * rng.below(5) as f64 / 8.0 + shift;
        match rng.below(6) {
            0 => r.x_l[j] = Some(a),
            1 => r.x_u[j] = Some(a + (hi - lo) / 2.0),
            2 => r.x_l[j] = Some(f64::NEG_INFINITY),
            3 => (r.x_l[j], r.x_u[j]) = (Some(a), Some(a)),
            _ => {}
        }
    }
    let mut g_l = vec![0.0; r.g_l.len()];
    let mut g_u = vec![0.0; r.g_l.len()];
    r.inner.constraint_bounds(&mut g_l, &mut g_u);
    for i in 0..g_l.len() {
        match rng.below(4) {
            0 if g_l[i].is_finite() => r.g_u[i] = Some(g_l[i]),
            1 if g_l[i] == g_u[i] => r.g_u[i] = Some(f64::INFINITY),
            _ => {}
        }
    }
    r
}

type Values = &'static [fn() -> OptionValue];

const SWITCHES: &[(&str, Values)] = &[
    (
        "hessian_approximation",
        &[|| "exact".into(), || "limited-memory".into()],
    ),
    ("mu_strategy", &[|| "monotone".into(), || "adaptive".into()]),
    ("tol", &[|| 1e-8.into(), || 1e-6.into()]),
    ("max_iter", &[|| 60.into(), || 400.into()]),
    ("mu_init", &[|| 0.1.into(), || 1e-3.into()]),
    (
        "fixed_variable_treatment",
        &[|| "make_parameter".into(), || "make_constraint".into()],
    ),
];

fn fresh(options: &[(String, OptionValue)]) -> Solver {
    let mut s = Solver::new().unwrap();
    for (name, value) in options {
        s.set_option(name, value.clone()).unwrap();
    }
    s
}

/// Counts of (re-optimised, fresh) solves, to show both paths were exercised.
fn one_case(seed: u64) -> (usize, usize) {
    let mut rng = Rng(seed);
    let mut shared = Solver::new().unwrap();
    let mut options: Vec<(String, OptionValue)> = vec![("print_level".into(), 0.into())];
    let family = rng.below(2);
    let mut warm: Option<WarmStart> = None;
    let (mut reused, mut rebuilt) = (0, 0);
    let (mut problem_seed, mut shift) = (rng.next(), 0.0);
    for step in 0..6 {
        if rng.chance(35) {
            let (name, values) = rng.pick(SWITCHES);
            let value = rng.pick(values)();
            shared.set_option(name, value.clone()).unwrap();
            options.retain(|(n, _)| n != name);
            options.push((name.to_string(), value));
        }
        // Often the same problem again, or with its finite bounds moved: the
        // re-optimisation path; otherwise a new draw of the family.
        match rng.below(10) {
            0..=3 => {}
            4..=5 => shift = [0.0, 0.125, 0.25][rng.below(3)],
            _ => (problem_seed, shift) = (rng.next(), 0.0),
        }
        let mut p = problem(problem_seed, family, shift);
        let use_warm = warm.as_ref().filter(|_| rng.chance(50));
        let control = || match use_warm {
            Some(w) => SolveControl::new().warm_start(w),
            None => SolveControl::new(),
        };
        let again = shared.solve_with(&mut *p, control());
        let alone = fresh(&options).solve_with(&mut *p, control());
        assert_eq!(
            fingerprint(&again),
            fingerprint(&alone),
            "seed {seed} step {step}, options {options:?}"
        );
        let stats = match &again {
            Ok(s) => Some(&s.stats),
            Err(e) => e.failed().map(|f| &f.stats),
        };
        match stats {
            Some(s) if s.reoptimized => reused += 1,
            Some(_) => rebuilt += 1,
            None => {}
        }
        warm = match &again {
            Ok(s) => Some(s.warm_start()),
            Err(e) => e.failed().and_then(|f| f.warm_start()).or(warm.take()),
        };
    }
    (reused, rebuilt)
}

#[test]
fn random_sequences_on_one_solver_match_fresh_solvers_bit_for_bit() {
    let (mut reused, mut rebuilt) = (0, 0);
    for case in 0..40u64 {
        let (r, b) =
            one_case(0x9e37_79b9_7f4a_7c15 ^ (case + 1).wrapping_mul(0xbf58_476d_1ce4_e5b9));
        reused += r;
        rebuilt += b;
    }
    eprintln!("re-optimised {reused}, fresh {rebuilt}");
    // Both paths must have run often enough for the property to mean something.
    assert!(
        reused >= 50 && rebuilt >= 50,
        "re-optimised {reused}, fresh {rebuilt}"
    );
}
