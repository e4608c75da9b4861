//! The paper's Table II in simulation: open loop vs closed loop under
//! Disturbance 1 (initial in-grasp rotation 5°, 10°, 15°) and Disturbance 2
//! (an unexpected contact at t = 40 s and at t = 150 s), N seeded,
//! parameter-randomised trials per cell (MODEL.md §3.6).

use std::collections::BTreeMap;
use std::fmt;
use std::sync::Arc;

use ipopt::StopToken;
use serde::{Deserialize, Serialize};

use crate::planner::Plan;
use crate::plant::randomized;
use crate::scenario::Scenario;
use crate::simulation::{parse_disturbance, TrialConfig, TrialError, TrialSummary};

use super::calibration::knock_spec;
use super::interval::wilson_95;
use super::journal::null_as_nan;
use super::parallel::parallel_map;
use super::trial::{run_closed_loop, run_controller, trial_seeds, ControllerKind};
use crate::simulation::ClosedLoopOptions;

#[derive(Clone, Debug, Serialize)]
pub struct Cell {
    pub group: &'static str,
    pub label: String,
    pub disturbances: Vec<String>,
}

/// The rows of Table II, in the paper's order, then one the paper does not have: the
/// randomised plant with no disturbance (every failure there is the controller's own).
/// `d2_knock_n` gives the knock of Disturbance 2 at 40 s and at 150 s.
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
    let nominal = Cell {
        group: "No disturbance",
        label: "randomised plant only".to_owned(),
        disturbances: Vec::new(),
    };
    let d2_object = D2_OBJECT_PUSH_N.map(|(t, f)| Cell {
        group: "Disturbance 2 on the object",
        label: format!("push at B at t = {t} s"),
        disturbances: vec![object_push_spec(t, f)],
    });
    d1.into_iter()
        .chain(d2)
        .chain([nominal])
        .chain(d2_object)
        .collect()
}

/// Disturbance 2 as the paper states it, on the object: a 0.5 s push at B in the tipping
/// direction (−x, away from the tool), (time, peak force): the smallest push in 0.05 N
/// steps whose nominal open-loop run fails, by the rule of the tool knock (checked by
/// `tests/d2_object.rs`; `scripts/d2obj-sweep` has the sweep over points and directions).
/// At 40 s it separates tool and box for the 0.5 s of the push (contact lost, for every
/// controller including the oracle); at 150 s it slips the grasp by 5° and the open loop
/// ends 6° past the goal.
pub const D2_OBJECT_PUSH_N: [(f64, f64); 2] = [(40.0, 0.95), (150.0, 1.05)];

/// The spec of the Disturbance 2 push on the object at `time_s` with peak `force_n`.
pub fn object_push_spec(time_s: f64, force_n: f64) -> String {
    format!("push:object:t={time_s}:F={force_n:.2}:T=0.5:dir=180:at=B")
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialOutcome {
    pub seed: u64,
    pub success: bool,
    pub failure: Option<String>,
    pub failure_time_s: Option<f64>,
    /// NaN when the trial failed to run (JSON: `null`).
    #[serde(deserialize_with = "null_as_nan")]
    pub final_theta_o_deg: f64,
    /// Share of the estimator's updates (before any failure) whose 95 % band holds the true
    /// θ_O (NaN without updates or when the trial failed to run; JSON: `null`).
    #[serde(default = "nan", deserialize_with = "null_as_nan")]
    pub estimator_band_coverage: f64,
    pub error: Option<String>,
}

fn nan() -> f64 {
    f64::NAN
}

#[derive(Clone, Debug, Serialize)]
pub struct CellResult {
    pub cell: Cell,
    pub controller: String,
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
    pub controllers: Vec<String>,
    /// Each column's closed-loop options (`null` for the open loop).
    pub closed_loop_options: Vec<Option<String>>,
    /// `KEY=VALUE` overrides of every trial's plant (not the model), if any.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub plant_set: Vec<String>,
    pub results: Vec<CellResult>,
}

/// Everything that decides Table II's jobs and the table made of their outcomes: the header
/// of its journal, equal for every shard of one experiment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Table2Header {
    pub trials_per_cell: usize,
    pub base_seed: u64,
    pub d2_knock_n: [f64; 2],
    pub controllers: Vec<String>,
    pub closed_loop_options: Vec<Option<String>>,
    /// Indices into [`cells`] of the rows.
    pub cells: Vec<usize>,
    /// [`Table2Config::plant_set`] (absent in journals that had none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub plant_set: Vec<String>,
}

impl Table2Header {
    /// Jobs in all: cells × controllers × trials, numbered cell-major, then controller, then
    /// trial.
    pub fn job_count(&self) -> usize {
        self.cells.len() * self.controllers.len() * self.trials_per_cell
    }

    /// (row position, column position, seed) of job `index`.
    fn job(&self, index: usize) -> (usize, usize, u64) {
        let trials = self.trials_per_cell.max(1);
        let per_cell = trials * self.controllers.len().max(1);
        let trial = index % trials;
        (
            index / per_cell,
            (index % per_cell) / trials,
            self.base_seed.wrapping_add(trial as u64),
        )
    }
}

/// The scenario error of a bad `--plant-set`, shareable (and compared by its message) so
/// that [`Table2Error`] stays `Clone` and `PartialEq`.
#[derive(Clone, Debug)]
pub struct PlantSetError(pub Arc<crate::scenario::ScenarioError>);

impl PartialEq for PlantSetError {
    fn eq(&self, other: &Self) -> bool {
        self.0.to_string() == other.0.to_string()
    }
}

impl fmt::Display for PlantSetError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

/// A Table II configuration or a set of outcomes that cannot make a table.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Table2Error {
    /// The seeds base_seed .. base_seed + trials − 1 do not fit in a u64.
    SeedOverflow { base_seed: u64, trials: usize },
    /// No trials, rows or columns.
    Empty(&'static str),
    /// A row index outside [`CELL_NAMES`].
    UnknownCell(usize),
    /// A row's disturbance is invalid (e.g. the Disturbance 2 knock out of range).
    Disturbance(crate::simulation::DisturbanceError),
    /// A plant override is malformed, unknown or out of range (the key is named).
    PlantSet(PlantSetError),
    /// The plant randomised from `seed` (±10 %) leaves a key's range (the key is named).
    Randomized { seed: u64, error: PlantSetError },
    /// An outcome for a job the table does not have (0..total).
    UnknownJob { job: usize, total: usize },
    /// Jobs without an outcome (merging incomplete shards).
    Missing {
        missing: usize,
        total: usize,
        first: usize,
    },
}

impl fmt::Display for Table2Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::SeedOverflow { base_seed, trials } => write!(
                f,
                "--seed {base_seed} with {trials} trials: seed + trials − 1 exceeds {}",
                u64::MAX
            ),
            Self::Empty(what) => write!(f, "no {what} to run"),
            Self::UnknownCell(i) => write!(f, "row {i} does not exist (0..{})", CELL_NAMES.len()),
            Self::Disturbance(e) => write!(f, "{e}"),
            Self::PlantSet(e) => write!(f, "--plant-set: {e}"),
            Self::Randomized { seed, error } => {
                f.write_str(&crate::plant::out_of_range_message(*seed, error))
            }
            Self::UnknownJob { job, total } => write!(
                f,
                "an outcome for job {job}, but the table has jobs 0..{total} only: a journal of \
                 another table"
            ),
            Self::Missing {
                missing,
                total,
                first,
            } => write!(
                f,
                "{missing} of {total} trials have no outcome (the first is job {first}): \
                 a shard is missing or unfinished"
            ),
        }
    }
}

impl std::error::Error for Table2Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Disturbance(e) => Some(e),
            Self::PlantSet(e) | Self::Randomized { error: e, .. } => Some(e.0.as_ref()),
            _ => None,
        }
    }
}

pub struct Table2Config {
    pub scenario: Scenario,
    pub trials: usize,
    pub base_seed: u64,
    pub d2_knock_n: [f64; 2],
    pub workers: usize,
    /// The columns, in order (the CLI default: open loop, paper, closed loop).
    pub controllers: Vec<Table2Controller>,
    /// Indices into [`cells`] of the rows to run (default: all of them).
    pub cells: Vec<usize>,
    /// `KEY=VALUE` scenario overrides applied, in order, to every trial's plant after its
    /// randomisation (a plant the controllers' model does not know); empty = none.
    pub plant_set: Vec<String>,
}

impl Table2Config {
    /// The journal header of this configuration.
    pub fn header(&self) -> Table2Header {
        Table2Header {
            trials_per_cell: self.trials,
            base_seed: self.base_seed,
            d2_knock_n: self.d2_knock_n,
            controllers: self.controllers.iter().map(|c| c.name.to_owned()).collect(),
            closed_loop_options: self
                .controllers
                .iter()
                .map(|c| c.closed_loop.as_ref().map(ClosedLoopOptions::describe))
                .collect(),
            cells: self.cells.clone(),
            plant_set: self.plant_set.clone(),
        }
    }

    /// Checks everything a trial would trip over, before any trial runs: the seed range, the
    /// rows, and each row's disturbances (parsed against the scenario, limits included).
    pub fn validate(&self) -> Result<(), Table2Error> {
        if self.trials == 0 {
            return Err(Table2Error::Empty("trials"));
        }
        if self.cells.is_empty() {
            return Err(Table2Error::Empty("rows"));
        }
        if self.controllers.is_empty() {
            return Err(Table2Error::Empty("controllers"));
        }
        let Ok(seeds) = trial_seeds(self.base_seed, self.trials) else {
            return Err(Table2Error::SeedOverflow {
                base_seed: self.base_seed,
                trials: self.trials,
            });
        };
        let mut plant = self.scenario.clone();
        plant
            .apply_overrides(&self.plant_set)
            .map_err(|e| Table2Error::PlantSet(PlantSetError(Arc::new(e))))?;
        // ±10 % can take a value at the edge of its range out of it (floor.mu = 2 → 2.016):
        // say so before any trial runs, for the first seed it happens to.
        for seed in seeds {
            randomized(&self.scenario, seed)
                .scenario
                .apply_overrides(&self.plant_set)
                .map_err(|e| Table2Error::Randomized {
                    seed,
                    error: PlantSetError(Arc::new(e)),
                })?;
        }
        let all = cells(self.d2_knock_n);
        for &i in &self.cells {
            let cell = all.get(i).ok_or(Table2Error::UnknownCell(i))?;
            for spec in &cell.disturbances {
                parse_disturbance(spec, &self.scenario).map_err(Table2Error::Disturbance)?;
            }
        }
        Ok(())
    }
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
            Self::of(ControllerKind::Paper),
        ]
    }
}

/// Row names accepted by `--cells`, in the order of [`cells`].
pub const CELL_NAMES: [&str; 8] = [
    "d1-5",
    "d1-10",
    "d1-15",
    "d2-40",
    "d2-150",
    "nominal",
    "d2obj-40",
    "d2obj-150",
];

/// What one job runs.
struct Job<'a> {
    cell: &'a Cell,
    controller: &'a Table2Controller,
    seed: u64,
    plant_set: &'a [String],
}

/// One trial's outcome; `None` when `stop` ended it before it finished.
fn trial(
    scenario: &Scenario,
    plan: &Plan,
    job: &Job<'_>,
    stop: Option<&StopToken>,
) -> Option<TrialOutcome> {
    let (cell, controller, seed) = (job.cell, job.controller, job.seed);
    let outcome = |r: Result<TrialSummary, TrialError>| match r {
        Ok(s) => TrialOutcome {
            seed,
            success: s.success,
            failure: s.failure,
            failure_time_s: s.failure_time_s,
            final_theta_o_deg: s.final_theta_o_rad.to_degrees(),
            estimator_band_coverage: s.estimator_band_coverage,
            error: None,
        },
        Err(e) => TrialOutcome {
            seed,
            success: false,
            failure: None,
            failure_time_s: None,
            final_theta_o_deg: f64::NAN,
            estimator_band_coverage: f64::NAN,
            error: Some(e.to_string()),
        },
    };
    let mut c = match trial_config(scenario, seed, &cell.disturbances) {
        Ok(c) => c,
        Err(e) => return Some(outcome(Err(e))),
    };
    // Checked by `Table2Config::validate` on the nominal scenario; a randomised plant that
    // the overrides leave invalid is this trial's error.
    if let Err(e) = c.plant_scenario.apply_overrides(job.plant_set) {
        let reason = e.to_string();
        return Some(outcome(Err(TrialError::Invalid {
            what: "plant_set",
            reason,
        })));
    }
    c.stop = stop.cloned();
    let result = match &controller.closed_loop {
        None => run_controller(scenario, plan, &c, ControllerKind::OpenLoop),
        Some(options) => run_closed_loop(scenario, plan, &c, options),
    };
    match result {
        Err(TrialError::Stopped { .. }) => None,
        r => Some(outcome(r.map(|t| t.summary))),
    }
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
        let d = parse_disturbance(spec, scenario).map_err(TrialError::Disturbance)?;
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

/// Runs the jobs `jobs` (indices, see [`Table2Header::job_count`]) on `config.workers`
/// threads; `done(index, outcome)` is called as each finishes. Once `stop` is set no job
/// starts, running ones end at their next plant step, and neither is reported.
pub fn run_table2_jobs(
    config: &Table2Config,
    plan: &Plan,
    jobs: &[usize],
    stop: Option<&StopToken>,
    done: &(dyn Fn(usize, &TrialOutcome) + Sync),
) {
    let header = config.header();
    let all = cells(config.d2_knock_n);
    let run = |&index: &usize| {
        if stop.is_some_and(StopToken::is_stopped) {
            return;
        }
        let (row, column, seed) = header.job(index);
        let (Some(cell), Some(controller)) = (
            config.cells.get(row).and_then(|&i| all.get(i)),
            config.controllers.get(column),
        ) else {
            return;
        };
        let job = Job {
            cell,
            controller,
            seed,
            plant_set: &config.plant_set,
        };
        if let Some(o) = trial(&config.scenario, plan, &job, stop) {
            done(index, &o);
        }
    };
    parallel_map(jobs, config.workers, &run, &|_, _, _| {});
}

/// What job `index` is, for progress lines: `initial in-grasp rotation 5° open-loop seed 3`.
pub fn table2_job_label(header: &Table2Header, index: usize) -> String {
    let (row, column, seed) = header.job(index);
    let all = cells(header.d2_knock_n);
    let cell = header.cells.get(row).and_then(|&i| all.get(i));
    format!(
        "{} {} seed {seed}",
        cell.map_or("?", |c| c.label.as_str()),
        header.controllers.get(column).map_or("?", String::as_str)
    )
}

/// Table II from the outcomes of all of `header`'s jobs: a single run and a merge of shards
/// build it from the same outcomes, so they write the same bytes.
pub fn assemble_table2(
    header: &Table2Header,
    outcomes: &BTreeMap<usize, TrialOutcome>,
) -> Result<Table2, Table2Error> {
    let total = header.job_count();
    if let Some((&job, _)) = outcomes.range(total..).next() {
        return Err(Table2Error::UnknownJob { job, total });
    }
    let missing: Vec<usize> = (0..total).filter(|i| !outcomes.contains_key(i)).collect();
    if let Some(&first) = missing.first() {
        return Err(Table2Error::Missing {
            missing: missing.len(),
            total,
            first,
        });
    }
    let all = cells(header.d2_knock_n);
    let rows: Vec<Cell> = header
        .cells
        .iter()
        .map(|&i| all.get(i).cloned().ok_or(Table2Error::UnknownCell(i)))
        .collect::<Result<_, _>>()?;
    let ordered = (0..total)
        .filter_map(|i| outcomes.get(&i).cloned())
        .collect();
    Ok(Table2 {
        trials_per_cell: header.trials_per_cell,
        base_seed: header.base_seed,
        d2_knock_n: header.d2_knock_n,
        controllers: header.controllers.clone(),
        closed_loop_options: header.closed_loop_options.clone(),
        plant_set: header.plant_set.clone(),
        results: collect(&rows, &header.controllers, header.trials_per_cell, ordered),
    })
}

/// Runs every cell × controller × trial on `workers` threads (no journal); `progress` is
/// called after each trial with (done, total, what just finished).
pub fn run_table2(
    config: &Table2Config,
    plan: &Plan,
    progress: &(dyn Fn(usize, usize, &str) + Sync),
) -> Result<Table2, Table2Error> {
    config.validate()?;
    let header = config.header();
    let total = header.job_count();
    let jobs: Vec<usize> = (0..total).collect();
    let outcomes = std::sync::Mutex::new(BTreeMap::new());
    run_table2_jobs(config, plan, &jobs, None, &|i, o| {
        let mut m = outcomes.lock().unwrap_or_else(|p| p.into_inner());
        m.insert(i, o.clone());
        progress(m.len(), total, &table2_job_label(&header, i));
    });
    let outcomes = outcomes.into_inner().unwrap_or_else(|p| p.into_inner());
    assemble_table2(&header, &outcomes)
}

fn collect(
    cells: &[Cell],
    names: &[String],
    trials: usize,
    outcomes: Vec<TrialOutcome>,
) -> Vec<CellResult> {
    let mut it = outcomes.into_iter();
    let mut results = Vec::new();
    for cell in cells {
        for name in names {
            let outcomes: Vec<TrialOutcome> = it.by_ref().take(trials).collect();
            let successes = outcomes.iter().filter(|o| o.success).count();
            results.push(CellResult {
                cell: cell.clone(),
                controller: name.clone(),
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
    let mut out = markdown_rows(t, |r| {
        format!(
            "{}/{} [{:.2}, {:.2}]",
            r.successes, r.trials, r.interval_95.0, r.interval_95.1
        )
    });
    out.push_str(&format!(
        "\n{} seeded, parameter-randomised trials per cell (seeds {}..{}); success = no failure flag and |θ_O(T) − θ_O,g| < 5°; [a, b] = Wilson 95 % interval. Disturbance 2 = knock on the tool for 0.5 s, 5 cm behind the tip: {:.2} N at 40 s, {:.2} N at 150 s (calibrated: the smallest knock whose nominal open-loop run slips the grasp by more than 2°). Disturbance 2 on the object = a 0.5 s push at B away from the tool: {:.2} N at 40 s, {:.2} N at 150 s (the smallest pushes, in 0.05 N steps, that fail the nominal open loop).\n",
        t.trials_per_cell,
        t.base_seed,
        t.base_seed
            .saturating_add((t.trials_per_cell as u64).saturating_sub(1)),
        t.d2_knock_n[0],
        t.d2_knock_n[1],
        D2_OBJECT_PUSH_N[0].1,
        D2_OBJECT_PUSH_N[1].1
    ));
    if !t.plant_set.is_empty() {
        out.push_str(&format!(
            "\nThe plant differs from the controllers' model: {} (after the randomisation).\n",
            t.plant_set.join(", ")
        ));
    }
    for (name, options) in t.controllers.iter().zip(&t.closed_loop_options) {
        if let Some(o) = options {
            out.push_str(&format!("\n{name}: {o}.\n"));
        }
    }
    out.push_str(&coverage_markdown(t));
    out
}

/// The estimator's honesty per cell: the mean over trials of the share of updates whose
/// 95 % band θ̂_O ± 1.96σ holds the true θ_O (about 0.95 when σ is honest), and the
/// smallest trial's share.
fn coverage_markdown(t: &Table2) -> String {
    let table = markdown_rows(t, |r| {
        let v: Vec<f64> = r
            .outcomes
            .iter()
            .map(|o| o.estimator_band_coverage)
            .filter(|c| c.is_finite())
            .collect();
        if v.is_empty() {
            return "–".to_owned();
        }
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let low = v.iter().copied().fold(f64::INFINITY, f64::min);
        format!("{mean:.2} ({low:.2})")
    });
    format!(
        "\nEstimator 95 % band coverage, mean (lowest trial) over each cell's trials:\n\n{table}"
    )
}

/// A Markdown table: a row per disturbance, a column per controller, `cell` of each result.
fn markdown_rows(t: &Table2, cell: impl Fn(&CellResult) -> String) -> String {
    let columns = t.controllers.len().max(1);
    let mut out = String::from("| disturbance |");
    for name in &t.controllers {
        out.push_str(&format!(" {} |", name.replace('-', " ")));
    }
    out.push_str("\n|---|");
    out.push_str(&"---|".repeat(t.controllers.len()));
    out.push('\n');
    for row in t.results.chunks(columns) {
        let label = format!("{}: {}", row[0].cell.group, row[0].cell.label);
        out.push_str(&format!("| {label} |"));
        for r in row {
            out.push_str(&format!(" {} |", cell(r)));
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ±10 % takes floor.mu = 2.0 (the top of its range) to 2.016 for seed 2: refused before
    /// any trial, naming the seed and the key; the randomised plant of seeds 0 and 1 is fine.
    #[test]
    fn a_randomised_plant_out_of_range_and_an_unknown_job_are_refused() {
        let mut scenario = Scenario::p0();
        scenario.floor.mu = 2.0;
        let config = |trials| Table2Config {
            scenario: scenario.clone(),
            trials,
            base_seed: 0,
            d2_knock_n: [-1.2, -1.1],
            workers: 1,
            controllers: vec![Table2Controller::of(ControllerKind::OpenLoop)],
            cells: vec![5],
            plant_set: Vec::new(),
        };
        assert_eq!(config(2).validate(), Ok(()));
        let e = config(3).validate().unwrap_err();
        assert!(matches!(e, Table2Error::Randomized { seed: 2, .. }), "{e}");
        assert!(e.to_string().contains("floor.mu"), "{e}");

        // Merging: an outcome for a job the table does not have is refused by number.
        let header = config(2).header();
        let outcome = |seed| TrialOutcome {
            seed,
            success: true,
            failure: None,
            failure_time_s: None,
            final_theta_o_deg: 60.0,
            estimator_band_coverage: 1.0,
            error: None,
        };
        let mut outcomes: BTreeMap<usize, TrialOutcome> =
            (0..2).map(|j| (j, outcome(j as u64))).collect();
        assert!(assemble_table2(&header, &outcomes).is_ok());
        outcomes.insert(999_999_999_999, outcome(7));
        let e = assemble_table2(&header, &outcomes).unwrap_err();
        assert_eq!(
            e,
            Table2Error::UnknownJob {
                job: 999_999_999_999,
                total: 2
            }
        );
    }
}
