//! P0 trajectory optimisation: cold solve time (median of repeats) and
//! iterations per Ipopt option set, and what `ReOptimizeTNLP` saves.
//!
//! `cargo bench -p tool-manip --bench planner [-- REPEATS]`

use std::time::{Duration, Instant};

use ipopt::Solver;
use tool_manip::planner::{solve, PlannerOptions, TrajectoryNlp};
use tool_manip::scenario::Scenario;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn quantile(mut v: Vec<f64>, q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

struct Sample {
    wall_ms: f64,
    iterations: usize,
    analysis_ms: f64,
    factorizations: usize,
    factorization_ms: f64,
    solves: usize,
    solve_ms: f64,
    callbacks_ms: f64,
    objective: f64,
}

fn cold_once(s: &Scenario, opts: &PlannerOptions) -> Sample {
    let mut solver = Solver::new().unwrap();
    opts.apply(&mut solver).unwrap();
    let mut nlp = TrajectoryNlp::new(s).expect("valid scenario");
    let t0 = Instant::now();
    let plan = solve(&mut solver, &mut nlp, s.task.knot_period_s).unwrap();
    let st = &plan.stats;
    let t = &st.timings;
    Sample {
        wall_ms: ms(t0.elapsed()),
        iterations: plan.iterations,
        analysis_ms: ms(t.mumps_analysis),
        factorizations: st.mumps_factorizations,
        factorization_ms: ms(t.mumps_factorization),
        solves: st.mumps_solves,
        solve_ms: ms(t.mumps_solve),
        callbacks_ms: ms(t.callbacks),
        objective: plan.objective,
    }
}

fn report(label: &str, samples: &[Sample]) {
    let med = |f: fn(&Sample) -> f64| median(samples.iter().map(f).collect());
    let first = &samples[0];
    println!(
        "{label:<44} wall {:7.1} ms  iters {:3}  analysis {:5.1} ms  factorisations {:3} {:6.1} ms  solves {:3} {:5.1} ms  callbacks {:4.1} ms  J {:.9}",
        med(|s| s.wall_ms),
        first.iterations,
        med(|s| s.analysis_ms),
        first.factorizations,
        med(|s| s.factorization_ms),
        first.solves,
        med(|s| s.solve_ms),
        med(|s| s.callbacks_ms),
        first.objective
    );
}

/// Ipopt's own defaults for everything our planner sets (tolerance and limits aside).
fn ipopt_defaults() -> PlannerOptions {
    PlannerOptions {
        mu_strategy: "monotone",
        mumps_pivot_order: 7,
        mumps_scaling: true,
        bound_mult_init_method: "constant",
        min_refinement_steps: 1,
        ..PlannerOptions::default()
    }
}

fn main() {
    let repeats: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(5);
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    println!("P0 TO, N = 160, median of {repeats} cold solves, {cores} cores");
    let s = Scenario::p0();
    let best = PlannerOptions::default();
    // From Ipopt's defaults to ours, one option at a time, then every ordering with the rest
    // of ours.
    let mut steps = vec![(
        "Ipopt defaults (monotone, auto order, scaling)".to_string(),
        ipopt_defaults(),
    )];
    let mut o = ipopt_defaults();
    o.mu_strategy = best.mu_strategy;
    steps.push(("+ mu_strategy adaptive".to_string(), o.clone()));
    o.mumps_pivot_order = best.mumps_pivot_order;
    steps.push(("+ SCOTCH ordering".to_string(), o.clone()));
    o.mumps_scaling = best.mumps_scaling;
    steps.push(("+ no MUMPS scaling".to_string(), o.clone()));
    o.bound_mult_init_method = best.bound_mult_init_method;
    steps.push(("+ bound_mult_init_method mu-based".to_string(), o.clone()));
    o.min_refinement_steps = best.min_refinement_steps;
    assert_eq!(o, best, "the steps must end at PlannerOptions::default()");
    for (order, name) in [
        (0, "AMD"),
        (2, "AMF"),
        (4, "PORD"),
        (5, "METIS"),
        (6, "QAMD"),
    ] {
        let variant = PlannerOptions {
            mumps_pivot_order: order,
            ..best.clone()
        };
        steps.push((format!("ours with {name} ordering"), variant));
    }
    for (label, opts) in &steps {
        let samples: Vec<Sample> = (0..repeats).map(|_| cold_once(&s, opts)).collect();
        report(label, &samples);
    }
    let samples: Vec<Sample> = (0..repeats).map(|_| cold_once(&s, &best)).collect();
    report("+ min_refinement_steps 0 = planner default", &samples);
    println!(
        "BENCH name=to_cold median_ms={:.3} p95_ms={:.3} max_ms={:.3} iterations_median={} n={}",
        median(samples.iter().map(|s| s.wall_ms).collect()),
        quantile(samples.iter().map(|s| s.wall_ms).collect(), 0.95),
        quantile(samples.iter().map(|s| s.wall_ms).collect(), 1.0),
        samples[0].iterations,
        samples.len()
    );
    let amd = PlannerOptions {
        mumps_pivot_order: 0,
        ..best.clone()
    };
    for (label, opts) in [("AMD", &amd), ("SCOTCH", &best)] {
        println!("re-solve of the same structure, {label}:");
        resolve_savings(&s, opts, repeats);
    }
}

/// Same solver, same structure: OptimizeTNLP first, then ReOptimizeTNLP.
fn resolve_savings(s: &Scenario, opts: &PlannerOptions, repeats: usize) {
    let (mut first, mut again) = (Vec::new(), Vec::new());
    for _ in 0..repeats {
        let mut solver = Solver::new().unwrap();
        opts.apply(&mut solver).unwrap();
        let mut nlp = TrajectoryNlp::new(s).expect("valid scenario");
        for out in [&mut first, &mut again] {
            let t0 = Instant::now();
            let plan = solve(&mut solver, &mut nlp, s.task.knot_period_s).unwrap();
            out.push((
                ms(t0.elapsed()),
                ms(plan.stats.timings.symbolic_factorization),
                plan.stats.reoptimized,
                plan.stats.mumps_analyses_reused,
            ));
        }
    }
    for (label, v) in [
        ("OptimizeTNLP (cold)", &first),
        ("ReOptimizeTNLP (same structure)", &again),
    ] {
        println!(
            "{label:<34} wall {:7.1} ms  symbolic factorisation {:6.2} ms  re-optimised {}  MUMPS analyses skipped {}",
            median(v.iter().map(|s| s.0).collect()),
            median(v.iter().map(|s| s.1).collect()),
            v[0].2,
            v[0].3
        );
    }
}
