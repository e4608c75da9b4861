//! MUMPS against the native KKT solver (`kkt_solver native`), interleaved in
//! one run: per round, one P0 cold trajectory optimisation and one stretch of
//! warm MPC steps (N = 160) with each solver, alternating which goes first.
//! Reports medians over rounds: TO solve time and where the KKT time went
//! (per factorisation, per solve, analysis), MPC warm step times (p50, p95,
//! max), iterations, and every fallback to MUMPS.
//!
//! `cargo bench -p tool-manip --bench kkt [-- ROUNDS [STEPS]]` (default 9 rounds, 40 steps);
//! `KKT_BENCH_ONLY=mumps|native` runs one solver only (for profiling).

#![cfg_attr(test, allow(dead_code))]

use std::time::Duration;

use ipopt::{OptionValue, SolveStats};
use tool_manip::mechanics::{TH_G, TH_O};
use tool_manip::mpc::{MpcController, MpcMeasurement, MpcOptions};
use tool_manip::planner::{plan, Plan, PlannerOptions, Reference};
use tool_manip::rng::Rng;
use tool_manip::scenario::Scenario;

const SOLVERS: [&str; 2] = ["mumps", "native"];

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// CPU time of the calling thread (CLOCK_THREAD_CPUTIME_ID): unlike wall time it does
/// not grow while another process holds the core, so it separates code changes from load.
fn thread_cpu_ms() -> f64 {
    #[repr(C)]
    struct Timespec {
        sec: i64,
        nsec: i64,
    }
    extern "C" {
        fn clock_gettime(clock: i32, t: *mut Timespec) -> i32;
    }
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut t = Timespec { sec: 0, nsec: 0 };
    // SAFETY: glibc's clock_gettime on 64-bit Linux, writing one timespec we own.
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut t) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID)");
    t.sec as f64 * 1e3 + t.nsec as f64 * 1e-6
}

fn quantile(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    let rank = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[rank - 1]
}

fn kkt(name: &str) -> Vec<(String, OptionValue)> {
    vec![("kkt_solver".to_owned(), name.into())]
}

/// Per-call KKT times of one solve: (analysis ms, ms per factorisation, ms
/// per solve), native and MUMPS phases together.
fn kkt_times(st: &SolveStats) -> (f64, f64, f64) {
    let t = &st.timings;
    let k = &st.kkt;
    let factorizations = (st.mumps_factorizations + k.factorizations).max(1) as f64;
    let solves = (st.mumps_solves + k.solves).max(1) as f64;
    (
        ms(t.mumps_analysis + k.analysis_time),
        ms(t.mumps_factorization + k.factorization_time) / factorizations,
        ms(t.mumps_solve + k.solve_time) / solves,
    )
}

/// Milliseconds per native factorisation and per MUMPS factorisation of one
/// solve (NaN where there were none).
fn per_call(st: &SolveStats) -> (f64, f64) {
    let per = |t: Duration, n: usize| if n == 0 { f64::NAN } else { ms(t) / n as f64 };
    (
        per(st.kkt.factorization_time, st.kkt.factorizations),
        per(st.timings.mumps_factorization, st.mumps_factorizations),
    )
}

fn finite(v: &[f64]) -> Vec<f64> {
    v.iter().copied().filter(|x| x.is_finite()).collect()
}

fn median(v: &[f64]) -> f64 {
    let v = finite(v);
    if v.is_empty() {
        f64::NAN
    } else {
        quantile(&v, 0.5)
    }
}

#[derive(Default)]
struct Cold {
    solve_ms: Vec<f64>,
    kkt_ms: Vec<f64>,
    analysis_ms: Vec<f64>,
    factor_ms: Vec<f64>,
    solve_call_ms: Vec<f64>,
    iterations: Vec<f64>,
    objective: f64,
    fallbacks: usize,
    factorizations: usize,
    native_analysis_ms: Vec<f64>,
    mumps_analysis_ms: Vec<f64>,
    native_factor_ms: Vec<f64>,
    mumps_factor_ms: Vec<f64>,
}

#[derive(Default)]
struct Warm {
    step_ms: Vec<f64>,
    /// The thread's CPU time over `MpcController::step` (all of it, not only the solve).
    step_cpu_ms: Vec<f64>,
    iterations: Vec<f64>,
    factor_ms: Vec<f64>,
    fallbacks: usize,
    factorizations: usize,
    mismatches: usize,
    native_factor_ms: Vec<f64>,
    mumps_factor_ms: Vec<f64>,
    /// Where a step's time went: our callbacks, the KKT solver (analysis,
    /// factorisations, solves), and factorisations and solves per step.
    callbacks_ms: Vec<f64>,
    kkt_ms: Vec<f64>,
    factorizations_per_step: Vec<f64>,
    solves_per_step: Vec<f64>,
}

fn cold(s: &Scenario, name: &str, into: &mut Cold) -> Plan {
    let options = PlannerOptions {
        extra: kkt(name),
        ..PlannerOptions::default()
    };
    let p = plan(s, &options).expect("P0 plans");
    let st = &p.stats;
    let (analysis, factor, solve) = kkt_times(st);
    let t = &st.timings;
    into.solve_ms.push(p.solve_time_s * 1e3);
    into.kkt_ms.push(ms(t.mumps_analysis
        + t.mumps_factorization
        + t.mumps_solve
        + st.kkt.analysis_time
        + st.kkt.factorization_time
        + st.kkt.solve_time));
    into.analysis_ms.push(analysis);
    into.factor_ms.push(factor);
    into.solve_call_ms.push(solve);
    into.iterations.push(p.iterations as f64);
    into.objective = p.objective;
    into.fallbacks += st.kkt.fallbacks();
    into.factorizations += st.kkt.factorizations + st.mumps_factorizations;
    into.native_analysis_ms.push(ms(st.kkt.analysis_time));
    into.mumps_analysis_ms.push(ms(t.mumps_analysis));
    let (native, mumps) = per_call(st);
    into.native_factor_ms.push(native);
    into.mumps_factor_ms.push(mumps);
    p
}

fn warm(s: &Scenario, p: &Plan, name: &str, steps: usize, into: &mut Warm) {
    let mut options = MpcOptions::default();
    options.solver.extra = kkt(name);
    let mut mpc = MpcController::new(s, Reference::new(p), options).expect("MPC builds");
    let mut rng = Rng::new(7);
    let mut z = p.knots[0];
    for k in 0..steps {
        let measured = MpcMeasurement::from_sensors(
            z[TH_O] + rng.gaussian(1e-3),
            z[TH_G] + rng.gaussian(1e-3),
            rng.gaussian(2e-3),
            s.tool.gamma_rad,
            [
                s.object.width_m + rng.gaussian(1e-3),
                s.object.height_m + rng.gaussian(1e-3),
            ],
            [rng.gaussian(5e-4), s.object.pivot_m[1]],
        );
        let cpu0 = thread_cpu_ms();
        let step = mpc.step(k as f64 * 0.5, measured);
        let cpu = thread_cpu_ms() - cpu0;
        if let Some(knot) = step.knot {
            z = knot;
        }
        if !step.warm_started {
            continue;
        }
        into.step_ms.push(step.solve_time_s * 1e3);
        into.step_cpu_ms.push(cpu);
        into.iterations.push(step.iterations as f64);
        if let Some(st) = &step.stats {
            into.factor_ms.push(kkt_times(st).1);
            into.fallbacks += st.kkt.fallbacks();
            into.factorizations += st.kkt.factorizations + st.mumps_factorizations;
            into.mismatches += st.kkt.inertia_mismatches;
            let (native, mumps) = per_call(st);
            into.native_factor_ms.push(native);
            into.mumps_factor_ms.push(mumps);
            let t = &st.timings;
            let k = &st.kkt;
            into.callbacks_ms.push(ms(t.callbacks));
            into.kkt_ms.push(ms(t.mumps_analysis
                + t.mumps_factorization
                + t.mumps_solve
                + k.analysis_time
                + k.factorization_time
                + k.solve_time));
            into.factorizations_per_step
                .push((k.factorizations + st.mumps_factorizations) as f64);
            into.solves_per_step
                .push((k.solves + st.mumps_solves) as f64);
        }
    }
}

fn main() {
    let mut args = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse::<usize>().ok());
    let rounds = args.next().unwrap_or(9);
    let steps = args.next().unwrap_or(40);
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    println!(
        "P0 (N = 160): {rounds} rounds of [TO cold + {steps} MPC steps] per KKT solver, interleaved, {cores} cores"
    );
    let s = Scenario::p0();
    let mut colds: Vec<Cold> = SOLVERS.iter().map(|_| Cold::default()).collect();
    let mut warms: Vec<Warm> = SOLVERS.iter().map(|_| Warm::default()).collect();
    let reference = plan(&s, &PlannerOptions::default()).expect("P0 plans");
    // KKT_BENCH_ONLY=mumps|native runs one solver only (for profiling).
    let only = std::env::var("KKT_BENCH_ONLY").ok();
    for round in 0..rounds {
        for i in 0..SOLVERS.len() {
            // Alternate which solver runs first in a round.
            let which = if round % 2 == 0 {
                i
            } else {
                SOLVERS.len() - 1 - i
            };
            if only.as_deref().is_some_and(|o| o != SOLVERS[which]) {
                continue;
            }
            cold(&s, SOLVERS[which], &mut colds[which]);
            warm(&s, &reference, SOLVERS[which], steps, &mut warms[which]);
        }
    }
    println!("TO cold (P0, 17 iterations expected): medians over rounds");
    for (name, c) in SOLVERS.iter().zip(&colds) {
        println!(
            "  {name:<6} solve {:6.1} ms | KKT total {:5.1} ms: analysis {:5.2} ms, per factorisation {:.3} ms, per solve {:.3} ms | iterations {} | J* {:.9} | fallbacks {} of {} factorisations",
            quantile(&c.solve_ms, 0.5),
            quantile(&c.kkt_ms, 0.5),
            quantile(&c.analysis_ms, 0.5),
            quantile(&c.factor_ms, 0.5),
            quantile(&c.solve_call_ms, 0.5),
            quantile(&c.iterations, 0.5),
            c.objective,
            c.fallbacks,
            c.factorizations,
        );
        println!(
            "         analysis native {:.2} ms, MUMPS {:.2} ms | per factorisation: native calls {:.3} ms, MUMPS calls {:.3} ms",
            median(&c.native_analysis_ms),
            median(&c.mumps_analysis_ms),
            median(&c.native_factor_ms),
            median(&c.mumps_factor_ms),
        );
    }
    println!("MPC warm steps (N = 160, default MPC options)");
    for (name, w) in SOLVERS.iter().zip(&warms) {
        println!(
            "  {name:<6} step p50 {:6.2} ms p95 {:6.2} max {:6.2} | iterations p50 {} max {} | per factorisation p50 {:.3} ms | fallbacks {} of {} factorisations, inertia mismatches {}",
            quantile(&w.step_ms, 0.5),
            quantile(&w.step_ms, 0.95),
            quantile(&w.step_ms, 1.0),
            quantile(&w.iterations, 0.5),
            quantile(&w.iterations, 1.0),
            quantile(&w.factor_ms, 0.5),
            w.fallbacks,
            w.factorizations,
            w.mismatches,
        );
        println!(
            "         per factorisation: native calls {:.3} ms, MUMPS calls {:.3} ms",
            median(&w.native_factor_ms),
            median(&w.mumps_factor_ms),
        );
        let rest: Vec<f64> = w
            .step_ms
            .iter()
            .zip(&w.callbacks_ms)
            .zip(&w.kkt_ms)
            .map(|((s, c), k)| s - c - k)
            .collect();
        println!(
            "         step p50 split: callbacks {:.2} ms, KKT {:.2} ms, rest (Ipopt, shim) {:.2} ms | per step p50: {} factorisations, {} solves",
            median(&w.callbacks_ms),
            median(&w.kkt_ms),
            median(&rest),
            median(&w.factorizations_per_step),
            median(&w.solves_per_step),
        );
        println!(
            "         step thread CPU time (whole MpcController::step) p50 {:.3} ms, mean {:.3} ms",
            quantile(&w.step_cpu_ms, 0.5),
            w.step_cpu_ms.iter().sum::<f64>() / w.step_cpu_ms.len().max(1) as f64,
        );
    }
    let cold_p50 = |k: usize| quantile(&colds[k].solve_ms, 0.5);
    let warm_p50 = |k: usize| quantile(&warms[k].step_ms, 0.5);
    let per_native_call = median(&colds[1].native_factor_ms);
    let per_mumps_call = median(&colds[0].mumps_factor_ms);
    println!(
        "ratios native/mumps: TO cold solve {:.2}, factorisation (native call / MUMPS call, P0 TO) {:.3} ({:.1}x faster), MPC warm p50 {:.2}",
        cold_p50(1) / cold_p50(0),
        per_native_call / per_mumps_call,
        per_mumps_call / per_native_call,
        warm_p50(1) / warm_p50(0),
    );
    println!(
        "BENCH name=kkt_to_cold mumps_ms={:.3} native_ms={:.3}",
        quantile(&colds[0].solve_ms, 0.5),
        quantile(&colds[1].solve_ms, 0.5)
    );
    println!(
        "BENCH name=kkt_mpc_warm mumps_ms={:.3} native_ms={:.3}",
        quantile(&warms[0].step_ms, 0.5),
        quantile(&warms[1].step_ms, 0.5)
    );
}
