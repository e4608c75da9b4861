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
use super::trial::{run_closed_loop, run_controller, ControllerKind};
use crate::simulation::ClosedLoopOptions;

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
    /// The columns, in order.
    pub controllers: Vec<&'static str>,
    /// Each column's closed-loop options (`null` for the open loop).
    pub closed_loop_options: Vec<Option<String>>,
    pub results: Vec<CellResult>,
}

pub struct Table2Config {
    pub scenario: Scenario,
    pub trials: usize,
    pub base_seed: u64,
    pub d2_knock_n: [f64; 2],
    pub workers: usize,
    /// The columns, in order (default: open loop, closed loop).
    pub controllers: Vec<Table2Controller>,
    /// Indices into [`cells`] of the rows to run (default: all five).
    pub cells: Vec<usize>,
}

/// One column of Table II: a name and, for a closed loop, its options.
#[derive(Clone, Debug)]
pub struct Table2Controller {
    pub name: &'static str,
    /// `None` = the open loop.
    pub closed_loop: Option<ClosedLoopOptions>,
}

impl Table2Controller {
    pub fn of(kind: ControllerKind) -> Self {
        Self {
            name: kind.name(),
            closed_loop: kind.closed_loop_options(),
        }
    }

    /// The paper's two columns.
    pub fn paper() -> Vec<Self> {
        vec![
            Self::of(ControllerKind::OpenLoop),
            Self::of(ControllerKind::ClosedLoop),
        ]
    }
}

/// Row names accepted by `--cells`, in the order of [`cells`].
pub const CELL_NAMES: [&str; 5] = ["d1-5", "d1-10", "d1-15", "d2-40", "d2-150"];

struct Job {
    cell: usize,
    controller: usize,
    seed: u64,
}

fn trial(
    scenario: &Scenario,
    plan: &Plan,
    cell: &Cell,
    controller: &Table2Controller,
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
    let c = match trial_config(scenario, seed, &cell.disturbances) {
        Ok(c) => c,
        Err(e) => return outcome(Err(e)),
    };
    let result = match &controller.closed_loop {
        None => run_controller(scenario, plan, &c, ControllerKind::OpenLoop),
        Some(options) => run_closed_loop(scenario, plan, &c, options),
    };
    outcome(result.map(|t| t.summary))
}

/// The trial of Table II with `seed`: the plant randomised from it (±10 %), the
/// noise seeded by it, and the disturbances `specs`.
pub fn trial_config(
    scenario: &Scenario,
    seed: u64,
    specs: &[String],
) -> Result<TrialConfig, TrialError> {
    let r = randomized(scenario, seed);
    let mut c = TrialConfig::new(scenario);
    c.seed = seed;
    c.plant = r.config(&c.plant);
    c.plant_scenario = r.scenario;
    for spec in specs {
        let d = parse_disturbance(spec, scenario).map_err(|e| TrialError::Setup(e.to_string()))?;
        c.disturbances.push(d);
    }
    Ok(c)
}

/// The Disturbance 2 trial of Table II with `seed`: a knock of `knock_n` at `time_s`.
pub fn d2_knock_trial(
    scenario: &Scenario,
    seed: u64,
    time_s: f64,
    knock_n: f64,
) -> Result<TrialConfig, TrialError> {
    trial_config(scenario, seed, &[knock_spec(time_s, knock_n)])
}

/// Runs every cell × controller × trial on `workers` threads; `progress` is
/// called after each trial with (done, total, what just finished).
pub fn run_table2(
    config: &Table2Config,
    plan: &Plan,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Table2 {
    let all = cells(config.d2_knock_n);
    let cells: Vec<Cell> = config
        .cells
        .iter()
        .filter_map(|&i| all.get(i).cloned())
        .collect();
    let controllers = &config.controllers;
    let jobs: Vec<Job> = (0..cells.len())
        .flat_map(|cell| (0..controllers.len()).map(move |controller| (cell, controller)))
        .flat_map(|(cell, controller)| {
            (0..config.trials).map(move |k| Job {
                cell,
                controller,
                seed: config.base_seed + k as u64,
            })
        })
        .collect();
    let run = |job: &Job| {
        trial(
            &config.scenario,
            plan,
            &cells[job.cell],
            &controllers[job.controller],
            job.seed,
        )
    };
    let report = |done: usize, total: usize, i: usize| {
        let job = &jobs[i];
        progress(
            done,
            total,
            &format!(
                "{} {} seed {}",
                cells[job.cell].label, controllers[job.controller].name, job.seed
            ),
        );
    };
    let outcomes = parallel_map(&jobs, config.workers, &run, &report);
    let names: Vec<&'static str> = controllers.iter().map(|c| c.name).collect();
    let results = collect(&cells, &names, config.trials, outcomes);
    Table2 {
        controllers: names,
        closed_loop_options: controllers
            .iter()
            .map(|c| c.closed_loop.as_ref().map(ClosedLoopOptions::describe))
            .collect(),
        trials_per_cell: config.trials,
        base_seed: config.base_seed,
        d2_knock_n: config.d2_knock_n,
        results,
    }
}

fn collect(
    cells: &[Cell],
    names: &[&'static str],
    trials: usize,
    outcomes: Vec<TrialOutcome>,
) -> Vec<CellResult> {
    let mut it = outcomes.into_iter();
    let mut results = Vec::new();
    for cell in cells {
        for &name in names {
            let outcomes: Vec<TrialOutcome> = it.by_ref().take(trials).collect();
            let successes = outcomes.iter().filter(|o| o.success).count();
            results.push(CellResult {
                cell: cell.clone(),
                controller: name,
                successes,
                trials,
                interval_95: wilson_95(successes, trials),
                outcomes,
            });
        }
    }
    results
}

/// Table II as Markdown: one row per disturbance, the controllers side by
/// side, k/N with the 95 % interval.
pub fn table2_markdown(t: &Table2) -> String {
    let columns = t.controllers.len().max(1);
    let mut out = String::from("| disturbance |");
    for name in &t.controllers {
        out.push_str(&format!(" {} |", name.replace('-', " ")));
    }
    out.push_str("\n|---|");
    out.push_str(&"---|".repeat(t.controllers.len()));
    out.push('\n');
    for row in t.results.chunks(columns) {
        let cell = |r: &CellResult| {
            format!(
                "{}/{} [{:.2}, {:.2}]",
                r.successes, r.trials, r.interval_95.0, r.interval_95.1
            )
        };
        let label = format!("{}: {}", row[0].cell.group, row[0].cell.label);
        out.push_str(&format!("| {label} |"));
        for r in row {
            out.push_str(&format!(" {} |", cell(r)));
        }
        out.push('\n');
    }
    out.push_str(&format!(
        "\n{} seeded, parameter-randomised trials per cell (seeds {}..{}); success = no failure flag and |θ_O(T) − θ_O,g| < 5°; [a, b] = Wilson 95 % interval. Disturbance 2 = knock on the tool for 0.5 s, 5 cm behind the tip: {:.2} N at 40 s, {:.2} N at 150 s (calibrated: the smallest knock whose nominal open-loop run slips the grasp by more than 2°).\n",
        t.trials_per_cell,
        t.base_seed,
        t.base_seed + t.trials_per_cell as u64 - 1,
        t.d2_knock_n[0],
        t.d2_knock_n[1]
    ));
    for (name, options) in t.controllers.iter().zip(&t.closed_loop_options) {
        if let Some(o) = options {
            out.push_str(&format!("\n{name}: {o}.\n"));
        }
    }
    out
}
