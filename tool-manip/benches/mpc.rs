//! P0 MPC (N = 160) along the plan, closed-loop-like: each step is measured at the previous
//! step's first knot plus sensor-sized noise. Per option set: solve time (median, p95, max)
//! and iterations of the cold first step and of the warm steps, and where the time goes.
//!
//! `cargo bench -p tool-manip --bench mpc [-- STEPS]` (default 60 steps).

// Until the `[[bench]] harness = false` entry exists, Cargo builds this file as a libtest
// bench, where `main` is unused.
#![cfg_attr(test, allow(dead_code))]

use std::time::Duration;

use ipopt::set_mumps_analysis_reuse;
use tool_manip::mechanics::{TH_G, TH_O};
use tool_manip::mpc::{MpcController, MpcMeasurement, MpcOptions, MpcSolverOptions, MpcStep};
use tool_manip::planner::Reference;
use tool_manip::planner::{plan, Plan, PlannerOptions};
use tool_manip::rng::Rng;
use tool_manip::scenario::Scenario;

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// The value at quantile `q` (nearest rank) of `v`.
fn quantile(v: &[f64], q: f64) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    let rank = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[rank - 1]
}

struct Sample {
    warm: bool,
    solved: bool,
    solve_ms: f64,
    iterations: f64,
    pd_ms: f64,
    symbolic_ms: f64,
    callbacks_ms: f64,
    analyses: usize,
    reused: usize,
    factorizations: usize,
    solves: usize,
}

impl Sample {
    fn of(step: &MpcStep) -> Self {
        let stats = step.stats.clone().unwrap_or_default();
        let t = &stats.timings;
        Self {
            warm: step.warm_started,
            solved: !step.fallback,
            solve_ms: step.solve_time_s * 1e3,
            iterations: step.iterations as f64,
            pd_ms: ms(t.pd_system),
            symbolic_ms: ms(t.symbolic_factorization),
            callbacks_ms: ms(t.callbacks),
            analyses: stats.mumps_analyses,
            reused: stats.mumps_analyses_reused,
            factorizations: stats.mumps_factorizations,
            solves: stats.mumps_solves,
        }
    }
}

/// A change of the measured state that the MPC must recover from.
#[derive(Clone, Copy, Debug)]
enum Disturbance {
    None,
    /// At `step` the measured θ_O drops by `theta_o_rad` (the object pushed back).
    Push {
        step: usize,
        theta_o_rad: f64,
    },
    /// From `step` on the tool is turned by `theta_s_rad` in the grasp (GelSlim θ_S).
    Slip {
        step: usize,
        theta_s_rad: f64,
    },
}

impl Disturbance {
    /// (θ_O offset, θ_S offset) of the measurement at step `k`.
    fn at(self, k: usize) -> (f64, f64) {
        match self {
            Disturbance::Push { step, theta_o_rad } if step == k => (-theta_o_rad, 0.0),
            Disturbance::Slip { step, theta_s_rad } if k >= step => (0.0, theta_s_rad),
            _ => (0.0, 0.0),
        }
    }
}

/// `steps` MPC steps from the plan's start, each measured at the previous first knot plus
/// noise (1 mrad on θ_O and θ_G, 2 mrad on θ_S, 1 mm on the size, 0.5 mm on the pivot).
fn run(
    s: &Scenario,
    p: &Plan,
    options: MpcOptions,
    steps: usize,
    disturbance: Disturbance,
) -> Vec<Sample> {
    let period_s = options.period_s;
    let mut mpc = MpcController::new(s, Reference::new(p), options).expect("MPC builds");
    let mut rng = Rng::new(7);
    let size = [s.object.width_m, s.object.height_m];
    let mut z = p.knots[0];
    let mut samples = Vec::with_capacity(steps);
    for k in 0..steps {
        let (d_theta_o, d_theta_s) = disturbance.at(k);
        let measured = MpcMeasurement::from_sensors(
            z[TH_O] + rng.gaussian(1e-3) + d_theta_o,
            z[TH_G] + rng.gaussian(1e-3),
            rng.gaussian(2e-3) + d_theta_s,
            s.tool.gamma_rad,
            [size[0] + rng.gaussian(1e-3), size[1] + rng.gaussian(1e-3)],
            [rng.gaussian(5e-4), s.object.pivot_m[1]],
        );
        let step = mpc.step(k as f64 * period_s, measured);
        if let Some(knot) = step.knot {
            z = knot;
        }
        samples.push(Sample::of(&step));
    }
    samples
}

fn report(label: &str, samples: &[Sample]) {
    let failed = samples.iter().filter(|s| !s.solved).count();
    println!(
        "{label}{}",
        if failed > 0 {
            format!("  ({failed} fallbacks)")
        } else {
            String::new()
        }
    );
    for (kind, warm) in [("cold", false), ("warm", true)] {
        let part: Vec<&Sample> = samples.iter().filter(|s| s.warm == warm).collect();
        if part.is_empty() {
            continue;
        }
        let col = |f: fn(&Sample) -> f64| part.iter().map(|s| f(s)).collect::<Vec<f64>>();
        let (t, it) = (col(|s| s.solve_ms), col(|s| s.iterations));
        let analyses: usize = part.iter().map(|s| s.analyses).sum();
        let reused: usize = part.iter().map(|s| s.reused).sum();
        let per_step = |f: fn(&Sample) -> usize| {
            part.iter().map(|s| f(s)).sum::<usize>() as f64 / part.len() as f64
        };
        println!(
            "  {kind} ×{:<3} solve ms median {:6.1} p95 {:6.1} max {:6.1} | iters median {:3} p95 {:3} max {:3} | median pd-system {:6.1} symbolic {:5.2} callbacks {:5.1} ms | MUMPS analyses {analyses} skipped {reused}, per step {:.1} factorisations {:.1} solves",
            part.len(),
            quantile(&t, 0.5),
            quantile(&t, 0.95),
            quantile(&t, 1.0),
            quantile(&it, 0.5),
            quantile(&it, 0.95),
            quantile(&it, 1.0),
            quantile(&col(|s| s.pd_ms), 0.5),
            quantile(&col(|s| s.symbolic_ms), 0.5),
            quantile(&col(|s| s.callbacks_ms), 0.5),
            per_step(|s| s.factorizations),
            per_step(|s| s.solves),
        );
    }
}

/// Machine-readable lines for scripts/bench-vs-casadi (default options).
fn bench_lines(samples: &[Sample]) {
    for (name, warm) in [("mpc_cold", false), ("mpc_warm", true)] {
        let part: Vec<&Sample> = samples.iter().filter(|s| s.warm == warm).collect();
        if part.is_empty() {
            continue;
        }
        let t: Vec<f64> = part.iter().map(|s| s.solve_ms).collect();
        let it: Vec<f64> = part.iter().map(|s| s.iterations).collect();
        println!(
            "BENCH name={name} median_ms={:.3} p95_ms={:.3} max_ms={:.3} iterations_median={} n={}",
            quantile(&t, 0.5),
            quantile(&t, 0.95),
            quantile(&t, 1.0),
            quantile(&it, 0.5),
            part.len()
        );
    }
}

fn with_solver(f: impl FnOnce(&mut MpcSolverOptions)) -> MpcOptions {
    let mut o = MpcOptions::default();
    f(&mut o.solver);
    o
}

fn main() {
    let steps: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(60);
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    println!("P0 MPC, N = 160 (1444 variables, 2560 rows), {steps} steps at 0.5 s, {cores} cores");
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).expect("P0 plans");
    let disturbances = [
        ("", Disturbance::None),
        (
            ", θ_O pushed back 0.05 rad at step 30",
            Disturbance::Push {
                step: 30,
                theta_o_rad: 0.05,
            },
        ),
        (
            ", θ_S −10° from step 30",
            Disturbance::Slip {
                step: 30,
                theta_s_rad: -10f64.to_radians(),
            },
        ),
    ];
    bench_lines(&run(
        &s,
        &p,
        MpcOptions::default(),
        steps,
        Disturbance::None,
    ));
    let candidates: Vec<(&str, MpcOptions)> = vec![
        (
            "default (monotone μ, warm μ_init 1e-8, SCOTCH, tol 1e-6)",
            MpcOptions::default(),
        ),
        (
            "mu_strategy adaptive",
            with_solver(|o| o.mu_strategy = "adaptive"),
        ),
        ("warm mu_init 1e-6", with_solver(|o| o.warm_mu_init = 1e-6)),
        (
            "min_refinement_steps 1 (Ipopt's default)",
            with_solver(|o| o.min_refinement_steps = 1),
        ),
    ];
    for (label, options) in &candidates {
        for (what, d) in disturbances {
            report(
                &format!("{label}{what}"),
                &run(&s, &p, options.clone(), steps, d),
            );
        }
    }
    let variants: Vec<(&str, MpcOptions)> = vec![
        ("AMD ordering", with_solver(|o| o.mumps_pivot_order = 0)),
        ("AMF ordering", with_solver(|o| o.mumps_pivot_order = 2)),
        ("METIS ordering", with_solver(|o| o.mumps_pivot_order = 5)),
        ("tol 1e-8", with_solver(|o| o.tol = 1e-8)),
        ("warm mu_init 1e-4", with_solver(|o| o.warm_mu_init = 1e-4)),
        ("warm mu_init 1e-9", with_solver(|o| o.warm_mu_init = 1e-9)),
        (
            "warm pushes 1e-3",
            with_solver(|o| {
                o.warm_bound_push = 1e-3;
                o.warm_mult_bound_push = 1e-3;
            }),
        ),
        (
            "every step cold (re-optimised structure)",
            MpcOptions {
                warm_start: false,
                ..MpcOptions::default()
            },
        ),
    ];
    for (label, options) in variants {
        report(label, &run(&s, &p, options, steps, Disturbance::None));
    }
    set_mumps_analysis_reuse(false);
    report(
        "default without MUMPS analysis reuse",
        &run(&s, &p, MpcOptions::default(), steps, Disturbance::None),
    );
    set_mumps_analysis_reuse(true);
}
