//! The paper's Table II in simulation: open loop vs closed loop under
//! Disturbance 1 (initial in-grasp rotation 5°, 10°, 15°) and Disturbance 2
//! (an unexpected contact at t = 40 s and at t = 150 s), N seeded,
//! parameter-randomised trials per cell (MODEL.md §3.6).

use serde::Serialize;

use crate::planner::Plan;
use crate::plant::randomized;
use crate::scenario::Scenario;
use crate::simulation::{parse_disturbance, TrialConfig, TrialError, TrialSummary};

use super::calibration::knock_spec;
use super::interval::wilson_95;
use super::parallel::parallel_map;
use super::trial::{run_controller, ControllerKind};

#[derive(Clone, Debug, Serialize)]
pub struct Cell {
    pub group: &'static str,
    pub label: String,
    pub disturbances: Vec<String>,
}

/// The rows of Table II, in the paper's order; `d2_knock_n` gives the knock
/// of Disturbance 2 at 40 s and at 150 s.
pub fn cells(d2_knock_n: [f64; 2]) -> Vec<Cell> {
    let d1 = [5, 10, 15].map(|deg| Cell {
        group: "Disturbance 1",
        label: format!("initial in-grasp rotation {deg}°"),
        disturbances: vec![format!("slip:{deg}deg")],
    });
    let d2 = [(40.0, d2_knock_n[0]), (150.0, d2_knock_n[1])].map(|(t, f)| Cell {
        group: "Disturbance 2",
        label: format!("unexpected contact at t = {t} s"),
        disturbances: vec![knock_spec(t, f)],
    });
    d1.into_iter().chain(d2).collect()
}

#[derive(Clone, Debug, Serialize)]
pub struct TrialOutcome {
    pub seed: u64,
    pub success: bool,
    pub failure: Option<String>,
    pub failure_time_s: Option<f64>,
    pub final_theta_o_deg: f64,
    pub error: Option<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct CellResult {
    pub cell: Cell,
    pub controller: &'static str,
    pub successes: usize,
    pub trials: usize,
    /// Wilson 95 % interval of the success rate.
    pub interval_95: (f64, f64),
    pub outcomes: Vec<TrialOutcome>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Table2 {
    pub trials_per_cell: usize,
    pub base_seed: u64,
    /// Disturbance 2 knocks at 40 s and 150 s (N).
    pub d2_knock_n: [f64; 2],
    pub results: Vec<CellResult>,
}

pub struct Table2Config {
    pub scenario: Scenario,
    pub trials: usize,
    pub base_seed: u64,
    pub d2_knock_n: [f64; 2],
    pub workers: usize,
}

struct Job {
    cell: usize,
    kind: ControllerKind,
    seed: u64,
}

fn trial(
    scenario: &Scenario,
    plan: &Plan,
    cell: &Cell,
    kind: ControllerKind,
    seed: u64,
) -> TrialOutcome {
    let outcome = |r: Result<TrialSummary, TrialError>| match r {
        Ok(s) => TrialOutcome {
            seed,
            success: s.success,
            failure: s.failure,
            failure_time_s: s.failure_time_s,
            final_theta_o_deg: s.final_theta_o_rad.to_degrees(),
            error: None,
        },
        Err(e) => TrialOutcome {
            seed,
            success: false,
            failure: None,
            failure_time_s: None,
            final_theta_o_deg: f64::NAN,
            error: Some(e.to_string()),
        },
    };
    let r = randomized(scenario, seed);
    let mut c = TrialConfig::new(scenario);
    c.seed = seed;
    c.plant = r.config(&c.plant);
    c.plant_scenario = r.scenario;
    for spec in &cell.disturbances {
        match parse_disturbance(spec, scenario) {
            Ok(d) => c.disturbances.push(d),
            Err(e) => return outcome(Err(TrialError::Setup(e.to_string()))),
        }
    }
    outcome(run_controller(scenario, plan, &c, kind).map(|t| t.summary))
}

/// Runs every cell × controller × trial on `workers` threads; `progress` is
/// called after each trial with (done, total, what just finished).
pub fn run_table2(
    config: &Table2Config,
    plan: &Plan,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Table2 {
    let cells = cells(config.d2_knock_n);
    let kinds = [ControllerKind::OpenLoop, ControllerKind::ClosedLoop];
    let jobs: Vec<Job> = (0..cells.len())
        .flat_map(|cell| kinds.iter().map(move |&kind| (cell, kind)))
        .flat_map(|(cell, kind)| {
            (0..config.trials).map(move |k| Job {
                cell,
                kind,
                seed: config.base_seed + k as u64,
            })
        })
        .collect();
    let run = |job: &Job| trial(&config.scenario, plan, &cells[job.cell], job.kind, job.seed);
    let report = |done: usize, total: usize, i: usize| {
        let job = &jobs[i];
        progress(
            done,
            total,
            &format!(
                "{} {} seed {}",
                cells[job.cell].label,
                job.kind.name(),
                job.seed
            ),
        );
    };
    let outcomes = parallel_map(&jobs, config.workers, &run, &report);
    let results = collect(&cells, &kinds, config.trials, outcomes);
    Table2 {
        trials_per_cell: config.trials,
        base_seed: config.base_seed,
        d2_knock_n: config.d2_knock_n,
        results,
    }
}

fn collect(
    cells: &[Cell],
    kinds: &[ControllerKind],
    trials: usize,
    outcomes: Vec<TrialOutcome>,
) -> Vec<CellResult> {
    let mut it = outcomes.into_iter();
    let mut results = Vec::new();
    for cell in cells {
        for kind in kinds {
            let outcomes: Vec<TrialOutcome> = it.by_ref().take(trials).collect();
            let successes = outcomes.iter().filter(|o| o.success).count();
            results.push(CellResult {
                cell: cell.clone(),
                controller: kind.name(),
                successes,
                trials,
                interval_95: wilson_95(successes, trials),
                outcomes,
            });
        }
    }
    results
}

/// Table II as Markdown: one row per disturbance, open and closed loop side
/// by side, k/N with the 95 % interval.
pub fn table2_markdown(t: &Table2) -> String {
    let mut out = String::from("| disturbance | open loop | closed loop |\n|---|---|---|\n");
    for pair in t.results.chunks(2) {
        let cell = |r: &CellResult| {
            format!(
                "{}/{} [{:.2}, {:.2}]",
                r.successes, r.trials, r.interval_95.0, r.interval_95.1
            )
        };
        let label = format!("{}: {}", pair[0].cell.group, pair[0].cell.label);
        let closed = pair.get(1).map_or(String::new(), cell);
        out.push_str(&format!("| {label} | {} | {closed} |\n", cell(&pair[0])));
    }
    out.push_str(&format!(
        "\n{} seeded, parameter-randomised trials per cell (seeds {}..{}); success = no failure flag and |θ_O(T) − θ_O,g| < 5°; [a, b] = Wilson 95 % interval. Disturbance 2 = knock on the tool for 0.5 s, 5 cm behind the tip: {:.2} N at 40 s, {:.2} N at 150 s (calibrated: the smallest knock whose nominal open-loop run slips the grasp by more than 2°).\n",
        t.trials_per_cell,
        t.base_seed,
        t.base_seed + t.trials_per_cell as u64 - 1,
        t.d2_knock_n[0],
        t.d2_knock_n[1]
    ));
    out
}
