//! The MPC as users run it: every step of whole closed-loop trials (Table II's randomised
//! plant, sensors and estimator), nominal and disturbed. Per cell and over all cells: the
//! distribution of iterations (machine-independent) and of wall time per step (p50, p95, p99,
//! max), budget-stopped steps, fallbacks, and the trials' outcomes.
//!
//! `cargo bench -p tool-manip --bench closed_loop [-- TRIALS [CONTROLLER]]` (default 3 trials
//! per cell, seeds 0.., controller `closed-loop`; `paper` also works). Steps after
//! a trial's failure are left out. `CLOSED_LOOP_BENCH_VERBOSE=1` lists every step over 15
//! iterations.

#![cfg_attr(test, allow(dead_code))]

use tool_manip::experiments::{cells, run_controller, trial_config, ControllerKind, CELL_NAMES};
use tool_manip::planner::{plan, PlannerOptions};
use tool_manip::scenario::Scenario;

/// Disturbance 2's knock as calibrated by `experiment calibrate-d2` (README, Table II); the
/// cells are Table II's eight rows.
const D2_KNOCK_N: [f64; 2] = [-1.20, -1.10];

/// The value at quantile `q` (nearest rank) of `v`.
fn quantile(v: &[f64], q: f64) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    let rank = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[rank - 1]
}

#[derive(Default)]
struct Steps {
    iterations: Vec<f64>,
    ms: Vec<f64>,
    /// KKT factorisations the native solver handed to MUMPS, per step.
    kkt_fallbacks: Vec<usize>,
    stopped: usize,
    fallbacks: usize,
    successes: usize,
    trials: usize,
}

impl Steps {
    /// How many steps handed a factorisation to MUMPS, and the ms quantiles of the others:
    /// with the native solver those steps cost MUMPS time (docs/kkt-solver.md).
    fn kkt_fallback_line(&self) -> String {
        let with: Vec<usize> = (0..self.ms.len())
            .filter(|&i| self.kkt_fallbacks[i] > 0)
            .collect();
        let others: Vec<f64> = (0..self.ms.len())
            .filter(|&i| self.kkt_fallbacks[i] == 0)
            .map(|i| self.ms[i])
            .collect();
        let total: usize = self.kkt_fallbacks.iter().sum();
        if others.is_empty() {
            return format!("KKT fallbacks to MUMPS: {total} in {} steps", with.len());
        }
        format!(
            "KKT fallbacks to MUMPS: {total} in {} of {} steps; the other steps ms p50 {:.1} \
             p99 {:.1}",
            with.len(),
            self.ms.len(),
            quantile(&others, 0.5),
            quantile(&others, 0.99)
        )
    }

    fn extend(&mut self, other: &Steps) {
        self.iterations.extend(&other.iterations);
        self.ms.extend(&other.ms);
        self.kkt_fallbacks.extend(&other.kkt_fallbacks);
        self.stopped += other.stopped;
        self.fallbacks += other.fallbacks;
        self.successes += other.successes;
        self.trials += other.trials;
    }

    fn line(&self, name: &str) -> String {
        if self.iterations.is_empty() {
            return format!("{name:<9} no MPC steps");
        }
        let q = |v: &[f64], p: f64| quantile(v, p);
        let (it, ms) = (&self.iterations, &self.ms);
        format!(
            "{name:<9} {:>5} steps | iterations p50 {:>3.0} p95 {:>3.0} p99 {:>3.0} max {:>3.0} | \
             ms p50 {:>6.1} p95 {:>6.1} p99 {:>6.1} max {:>6.1} | budget-stopped {:>3}, \
             fallbacks {:>3} | success {}/{}",
            it.len(),
            q(it, 0.5),
            q(it, 0.95),
            q(it, 0.99),
            q(it, 1.0),
            q(ms, 0.5),
            q(ms, 0.95),
            q(ms, 0.99),
            q(ms, 1.0),
            self.stopped,
            self.fallbacks,
            self.successes,
            self.trials
        )
    }
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let trials: u64 = args.first().and_then(|a| a.parse().ok()).unwrap_or(3);
    let kind = match args.get(1).map(String::as_str) {
        Some("paper") => ControllerKind::Paper,
        _ => ControllerKind::ClosedLoop,
    };
    let verbose = std::env::var_os("CLOSED_LOOP_BENCH_VERBOSE").is_some();
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).expect("P0 plans");
    println!(
        "closed-loop steps, {}, {trials} trials per cell (seeds 0..{trials}), {cores} cores, one thread",
        kind.name()
    );
    let mut all = Steps::default();
    for (name, row) in CELL_NAMES.iter().zip(cells(D2_KNOCK_N)) {
        let mut cell = Steps::default();
        for seed in 0..trials {
            let c = trial_config(&s, seed, &row.disturbances).expect("cell config");
            let t = run_controller(&s, &p, &c, kind).expect("trial runs");
            cell.trials += 1;
            cell.successes += usize::from(t.summary.success);
            // Steps after a failure steer a lost trial: not what the controller is for.
            let end_s = t.summary.failure_time_s.unwrap_or(f64::INFINITY);
            let steps = t.rows.iter().filter(|r| r.ctrl_iterations.is_some());
            for r in steps.filter(|r| r.t_s <= end_s) {
                if verbose && r.ctrl_iterations.unwrap_or(0) > 15 {
                    eprintln!(
                        "{name} seed {seed} t {:.2} s: {} iterations, {}",
                        r.t_s,
                        r.ctrl_iterations.unwrap_or(0),
                        r.ctrl_status
                    );
                }
                cell.iterations.push(r.ctrl_iterations.unwrap_or(0) as f64);
                cell.ms.push(r.ctrl_solve_time_s.unwrap_or(0.0) * 1e3);
                cell.kkt_fallbacks.push(r.ctrl_kkt_fallbacks);
                cell.stopped += usize::from(r.ctrl_status == "iteration budget");
                cell.fallbacks += usize::from(r.ctrl_fallback);
            }
            eprint!(".");
        }
        eprintln!();
        println!("{}", cell.line(name));
        all.extend(&cell);
    }
    println!("{}", all.line("all"));
    println!("{}", all.kkt_fallback_line());
    let q = |p: f64| quantile(&all.iterations, p);
    let m = |p: f64| quantile(&all.ms, p);
    println!(
        "BENCH closed_loop_steps controller={} trials_per_cell={trials} cores={cores} steps={} it_p50={} it_p95={} it_p99={} it_max={} ms_p50={:.2} ms_p95={:.2} ms_p99={:.2} ms_max={:.2}",
        kind.name(),
        all.iterations.len(),
        q(0.5),
        q(0.95),
        q(0.99),
        q(1.0),
        m(0.5),
        m(0.95),
        m(0.99),
        m(1.0)
    );
}
