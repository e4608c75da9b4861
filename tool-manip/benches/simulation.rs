//! Per-step cost of the simulator: plant step (Clarabel SOCP) over the
//! open-loop P0 run, and estimator updates (full history and a 40-sample
//! window) over the same run's 2 Hz samples. Medians, p95 and max.
//!
//! `cargo bench -p tool-manip --bench simulation`

use std::time::Instant;

use tool_manip::estimator::{EstimatorConfig, Measurement, TactileEstimator, ToolKinematics};
use tool_manip::mechanics::TH_G;
use tool_manip::planner::{plan, PlannerOptions};
use tool_manip::plant::{initial_state, Plant, PlantConfig, GRIPPER};
use tool_manip::rng::Rng;
use tool_manip::scenario::Scenario;
use tool_manip::simulation::{OpenLoopController, Reference};

fn quantiles(mut v: Vec<f64>) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
    (at(0.5), at(0.95), v[v.len() - 1])
}

fn report(label: &str, samples_us: Vec<f64>) {
    let n = samples_us.len();
    let (median, p95, max) = quantiles(samples_us);
    println!("{label:<36} n {n:5}  median {median:8.1} µs  p95 {p95:8.1} µs  max {max:8.1} µs");
}

fn main() {
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    println!("open-loop P0, {cores} cores");
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let reference = Reference::new(&p);
    let start = initial_state(&s, p.knots[0][TH_G], 0.0);
    let start_gripper = [start.q[GRIPPER], start.q[GRIPPER + 1], start.q[GRIPPER + 2]];
    let config = PlantConfig::default();
    let mut plant = Plant::new(&s, &config, start).unwrap();
    let controller = OpenLoopController::new(&s, reference.clone(), start_gripper);
    let steps = (reference.duration_s() / config.step_s).round() as usize;
    let mut step_us = Vec::with_capacity(steps);
    let mut measurements = Vec::new();
    let mut rng = Rng::new(1);
    for k in 0..steps {
        let t = k as f64 * config.step_s;
        let t0 = Instant::now();
        let r = plant.step(&controller.command(t), &[]).unwrap();
        step_us.push(t0.elapsed().as_secs_f64() * 1e6);
        if k % 10 == 9 {
            measurements.push(Measurement {
                time_s: r.time_s,
                p_s_m: [
                    r.q[GRIPPER] + rng.gaussian(1e-4),
                    r.q[GRIPPER + 1] + rng.gaussian(1e-4),
                ],
                theta_g_rad: r.q[GRIPPER + 2] + rng.gaussian(0.05f64.to_radians()),
                theta_s_rad: r.theta_s_rad + rng.gaussian(0.2f64.to_radians()),
            });
        }
    }
    report("plant step", step_us);
    let tool = ToolKinematics::from_params(&s.model_params());
    for (label, window) in [
        ("estimator update (full history)", None),
        ("estimator update (window 40)", Some(40)),
    ] {
        let mut est = TactileEstimator::new(EstimatorConfig {
            window,
            ..EstimatorConfig::default()
        })
        .unwrap();
        let mut times = Vec::with_capacity(measurements.len());
        for m in &measurements {
            let t0 = Instant::now();
            est.push(m, &tool).unwrap();
            times.push(t0.elapsed().as_secs_f64() * 1e6);
        }
        report(label, times);
    }
}
