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
    symbolic_ms: f64,
    pd_ms: f64,
    callbacks_ms: f64,
    objective: f64,
}

fn cold_once(s: &Scenario, opts: &PlannerOptions) -> Sample {
    let mut solver = Solver::new().unwrap();
    opts.apply(&mut solver).unwrap();
    let mut nlp = TrajectoryNlp::new(s);
    let t0 = Instant::now();
    let plan = solve(&mut solver, &mut nlp, s.task.knot_period_s).unwrap();
    let t = &plan.stats.timings;
    Sample {
        wall_ms: ms(t0.elapsed()),
        iterations: plan.iterations,
        symbolic_ms: ms(t.symbolic_factorization),
        pd_ms: ms(t.pd_system),
        callbacks_ms: ms(t.callbacks),
        objective: plan.objective,
    }
}

fn report(label: &str, samples: &[Sample]) {
    let med = |f: fn(&Sample) -> f64| median(samples.iter().map(f).collect());
    println!(
        "{label:<34} wall {:7.1} ms  iters {:3}  symbolic {:6.2} ms  pd-system {:7.1} ms  callbacks {:5.1} ms  J {:.9}",
        med(|s| s.wall_ms),
        samples[0].iterations,
        med(|s| s.symbolic_ms),
        med(|s| s.pd_ms),
        med(|s| s.callbacks_ms),
        samples[0].objective
    );
}

fn main() {
    let repeats: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(5);
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    println!("P0 TO, N = 160, median of {repeats} cold solves, {cores} cores");
    let s = Scenario::p0();
    let base = PlannerOptions {
        mu_strategy: "monotone",
        mumps_pivot_order: 0,
        ..PlannerOptions::default()
    };
    let variants: Vec<(&str, PlannerOptions)> = vec![
        ("monotone, AMD, no MUMPS scaling", base.clone()),
        (
            "mu adaptive",
            PlannerOptions {
                mu_strategy: "adaptive",
                ..base.clone()
            },
        ),
        (
            "AMF ordering",
            PlannerOptions {
                mumps_pivot_order: 2,
                ..base.clone()
            },
        ),
        (
            "SCOTCH ordering",
            PlannerOptions {
                mumps_pivot_order: 3,
                ..base.clone()
            },
        ),
        (
            "METIS ordering",
            PlannerOptions {
                mumps_pivot_order: 5,
                ..base.clone()
            },
        ),
        (
            "QAMD ordering",
            PlannerOptions {
                mumps_pivot_order: 6,
                ..base.clone()
            },
        ),
        (
            "MUMPS scaling on",
            PlannerOptions {
                mumps_scaling: true,
                ..base.clone()
            },
        ),
    ];
    // The default's μ strategy with every ordering (the default itself is SCOTCH).
    let adaptive = |order: i32| PlannerOptions {
        mumps_pivot_order: order,
        ..PlannerOptions::default()
    };
    let variants: Vec<(&str, PlannerOptions)> = variants
        .into_iter()
        .chain([
            ("adaptive + AMD", adaptive(0)),
            ("adaptive + AMF", adaptive(2)),
            ("adaptive + PORD", adaptive(4)),
            ("adaptive + METIS", adaptive(5)),
            ("adaptive + QAMD", adaptive(6)),
        ])
        .collect();
    for (label, opts) in &variants {
        let samples: Vec<Sample> = (0..repeats).map(|_| cold_once(&s, opts)).collect();
        report(label, &samples);
    }
    let best = PlannerOptions::default();
    let samples: Vec<Sample> = (0..repeats).map(|_| cold_once(&s, &best)).collect();
    report("planner default (adaptive, SCOTCH)", &samples);
    println!(
        "BENCH name=to_cold median_ms={:.3} p95_ms={:.3} max_ms={:.3} iterations_median={} n={}",
        median(samples.iter().map(|s| s.wall_ms).collect()),
        quantile(samples.iter().map(|s| s.wall_ms).collect(), 0.95),
        quantile(samples.iter().map(|s| s.wall_ms).collect(), 1.0),
        samples[0].iterations,
        samples.len()
    );
    for (label, opts) in [("AMD", &base), ("SCOTCH", &best)] {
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
        let mut nlp = TrajectoryNlp::new(s);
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
