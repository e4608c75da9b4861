//! The paper's Figs. 4-5 from simulated trials: estimator error in three
//! conditions (open loop undisturbed; open loop with a contact at 40 s;
//! closed loop with contacts at 40 s and 150 s), and the closed loop's θ_O and
//! θ_G against the reference, each as the mean and 95 % band over trials.

use std::collections::BTreeMap;
use std::sync::Mutex;

use ipopt::StopToken;
use serde::{Deserialize, Serialize};

use crate::planner::Plan;
use crate::plant::randomized;
use crate::report::{Figure, Panel, Series};
use crate::scenario::Scenario;
use crate::simulation::{parse_disturbance, TrialConfig, TrialError, TrialResult, TrialRow};

use super::calibration::knock_spec;
use super::journal::null_as_nan;
use super::parallel::parallel_map;
use super::trial::{run_controller, trial_seeds, ControllerKind};

/// Plot every n-th step (0.25 s).
const STRIDE: usize = 5;
/// Keep simulating this long after a failure, to show the estimator diverge.
const POST_FAILURE_S: f64 = 40.0;

/// What the figures plot of one plant step (one row of a trial's journal record).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FigureRow {
    pub t_s: f64,
    #[serde(deserialize_with = "null_as_nan")]
    pub theta_o_rad: f64,
    /// NaN before the estimator's first update (JSON `null`).
    #[serde(deserialize_with = "null_as_nan")]
    pub theta_o_est_rad: f64,
    #[serde(deserialize_with = "null_as_nan")]
    pub theta_o_ref_rad: f64,
    #[serde(deserialize_with = "null_as_nan")]
    pub theta_g_rad: f64,
    #[serde(deserialize_with = "null_as_nan")]
    pub theta_g_ref_rad: f64,
}

impl From<&TrialRow> for FigureRow {
    fn from(r: &TrialRow) -> Self {
        Self {
            t_s: r.t_s,
            theta_o_rad: r.theta_o_rad,
            theta_o_est_rad: r.theta_o_est_rad,
            theta_o_ref_rad: r.theta_o_ref_rad,
            theta_g_rad: r.theta_g_rad,
            theta_g_ref_rad: r.theta_g_ref_rad,
        }
    }
}

/// The rows of each trial, per condition.
pub struct FigureTrials {
    pub open_nominal: Vec<Vec<FigureRow>>,
    pub open_disturbed: Vec<Vec<FigureRow>>,
    pub closed_disturbed: Vec<Vec<FigureRow>>,
}

/// Everything that decides the figures' trials: the header of their journal.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FiguresConfig {
    pub trials: usize,
    pub base_seed: u64,
    /// Disturbance 2 knocks at 40 s and 150 s (N).
    pub d2_knock_n: [f64; 2],
}

impl FiguresConfig {
    /// Three conditions × trials, numbered condition-major.
    pub fn job_count(&self) -> usize {
        3 * self.trials
    }

    /// The seed range, and the knocks as disturbances of the scenario.
    pub fn validate(&self, scenario: &Scenario) -> Result<(), TrialError> {
        trial_seeds(self.base_seed, self.trials)?;
        for c in conditions(self.d2_knock_n) {
            for spec in &c.disturbances {
                parse_disturbance(spec, scenario).map_err(TrialError::Disturbance)?;
            }
        }
        Ok(())
    }
}

struct Condition {
    kind: ControllerKind,
    disturbances: Vec<String>,
}

fn conditions(d2_knock_n: [f64; 2]) -> [Condition; 3] {
    let at_40 = knock_spec(40.0, d2_knock_n[0]);
    let at_150 = knock_spec(150.0, d2_knock_n[1]);
    [
        Condition {
            kind: ControllerKind::OpenLoop,
            disturbances: vec![],
        },
        Condition {
            kind: ControllerKind::OpenLoop,
            disturbances: vec![at_40.clone()],
        },
        // This project's closed loop (the CLI's default): the paper's own loses half the
        // 40 s knocks (docs/table2.md), so its mean and band would show the falls, not the
        // tracking the paper's Fig. 5 shows.
        Condition {
            kind: ControllerKind::ClosedLoop,
            disturbances: vec![at_40, at_150],
        },
    ]
}

/// Runs the jobs `jobs` (indices below [`FiguresConfig::job_count`]) on `workers` threads;
/// `done(index, rows)` is called as each finishes (an error too). Once `stop` is set no job
/// starts and running ones end at their next plant step, unreported.
pub fn run_figure_jobs(
    scenario: &Scenario,
    plan: &Plan,
    config: &FiguresConfig,
    jobs: &[usize],
    workers: usize,
    stop: Option<&StopToken>,
    done: &(dyn Fn(usize, Result<Vec<FigureRow>, TrialError>) + Sync),
) {
    let conditions = conditions(config.d2_knock_n);
    let trials = config.trials.max(1);
    let run = |&index: &usize| {
        if stop.is_some_and(StopToken::is_stopped) {
            return;
        }
        let Some(condition) = conditions.get(index / trials) else {
            return;
        };
        let seed = config.base_seed.wrapping_add((index % trials) as u64);
        match trial(scenario, plan, condition, seed, stop) {
            Err(TrialError::Stopped { .. }) => {}
            r => done(
                index,
                r.map(|t| t.rows.iter().map(FigureRow::from).collect()),
            ),
        }
    };
    parallel_map(jobs, workers, &run, &|_, _, _| {});
}

/// The figures' trials from every job's rows; an error names the first missing job.
pub fn assemble_figures(
    config: &FiguresConfig,
    records: &BTreeMap<usize, Vec<FigureRow>>,
) -> Result<FigureTrials, TrialError> {
    let take = |condition: usize| {
        (0..config.trials)
            .map(|k| {
                let job = condition * config.trials + k;
                records
                    .get(&job)
                    .cloned()
                    .ok_or_else(|| TrialError::Invalid {
                        what: "figure trials",
                        reason: format!("job {job} has no outcome"),
                    })
            })
            .collect::<Result<Vec<_>, _>>()
    };
    Ok(FigureTrials {
        open_nominal: take(0)?,
        open_disturbed: take(1)?,
        closed_disturbed: take(2)?,
    })
}

/// Runs every figure trial (no journal); `progress(done, total)` after each.
pub fn run_figure_trials(
    scenario: &Scenario,
    plan: &Plan,
    config: &FiguresConfig,
    workers: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<FigureTrials, TrialError> {
    config.validate(scenario)?;
    let total = config.job_count();
    let jobs: Vec<usize> = (0..total).collect();
    let records = Mutex::new((BTreeMap::new(), None));
    run_figure_jobs(scenario, plan, config, &jobs, workers, None, &|i, r| {
        let mut m = records.lock().unwrap_or_else(|p| p.into_inner());
        match r {
            Ok(rows) => {
                m.0.insert(i, rows);
            }
            Err(e) => {
                m.1.get_or_insert(e);
            }
        }
        progress(m.0.len(), total);
    });
    let (records, error) = records.into_inner().unwrap_or_else(|p| p.into_inner());
    match error {
        Some(e) => Err(e),
        None => assemble_figures(config, &records),
    }
}

fn trial(
    scenario: &Scenario,
    plan: &Plan,
    condition: &Condition,
    seed: u64,
    stop: Option<&StopToken>,
) -> Result<TrialResult, TrialError> {
    let r = randomized(scenario, seed);
    let mut c = TrialConfig::new(scenario);
    c.seed = seed;
    c.plant = r.config(&c.plant);
    c.plant_scenario = r.scenario;
    c.post_failure_s = POST_FAILURE_S;
    c.stop = stop.cloned();
    for spec in &condition.disturbances {
        c.disturbances
            .push(parse_disturbance(spec, scenario).map_err(TrialError::Disturbance)?);
    }
    run_controller(scenario, plan, &c, condition.kind)
}

/// Mean and half-width of the 95 % band (1.96 σ over trials) of `value` at
/// each plotted step, over the trials that reached it.
fn band(trials: &[Vec<FigureRow>], value: impl Fn(&FigureRow) -> f64) -> Vec<(f64, f64, f64)> {
    let len = trials.iter().map(Vec::len).max().unwrap_or(0);
    (0..len)
        .step_by(STRIDE)
        .filter_map(|k| {
            let v: Vec<(f64, f64)> = trials
                .iter()
                .filter_map(|t| t.get(k))
                .map(|row| (row.t_s, value(row)))
                .filter(|(_, v)| v.is_finite())
                .collect();
            if v.is_empty() {
                return None;
            }
            let n = v.len() as f64;
            let mean = v.iter().map(|p| p.1).sum::<f64>() / n;
            let var = v.iter().map(|p| (p.1 - mean).powi(2)).sum::<f64>() / n;
            Some((v[0].0, mean, 1.96 * var.sqrt()))
        })
        .collect()
}

fn band_series(panel: Panel, label: &str, color: &str, b: &[(f64, f64, f64)]) -> Panel {
    panel
        .series(Series::new(format!("{label} (mean)"), b.iter().map(|p| (p.0, p.1))).color(color))
        .series(
            Series::new(
                format!("{label} + 95 %"),
                b.iter().map(|p| (p.0, p.1 + p.2)),
            )
            .color(color)
            .dashed(),
        )
        .series(
            Series::new(
                format!("{label} − 95 %"),
                b.iter().map(|p| (p.0, p.1 - p.2)),
            )
            .color(color)
            .dashed(),
        )
}

fn error_deg(row: &FigureRow) -> f64 {
    (row.theta_o_est_rad - row.theta_o_rad).to_degrees()
}

/// Fig. 4: estimator error θ̂_O − θ_O over time, one panel per condition.
pub fn figure4(t: &FigureTrials) -> Figure {
    let panels = [
        ("Open loop, no disturbance", &t.open_nominal, "#1f77b4"),
        (
            "Open loop, contact at t = 40 s",
            &t.open_disturbed,
            "#d62728",
        ),
        (
            "Closed loop, contacts at t = 40 s and 150 s",
            &t.closed_disturbed,
            "#2ca02c",
        ),
    ];
    let mut fig =
        Figure::new().title("Fig. 4: tactile estimator error (mean and 95 % band over trials)");
    for (title, trials, color) in panels {
        let panel = Panel::new(title)
            .x_label("t [s]")
            .y_label("θ̂_O − θ_O [deg]");
        fig = fig.panel(band_series(panel, "error", color, &band(trials, error_deg)));
    }
    fig.size(960.0, 260.0)
}

/// Fig. 5: the closed loop's θ_O and θ_G under contacts at 40 s and 150 s.
pub fn figure5(t: &FigureTrials) -> Figure {
    let deg = |f: fn(&FigureRow) -> f64| move |row: &FigureRow| f(row).to_degrees();
    let reference = |f: fn(&FigureRow) -> f64| {
        let first = t.closed_disturbed.first().map(Vec::as_slice).unwrap_or(&[]);
        Series::new(
            "reference",
            first
                .iter()
                .step_by(STRIDE)
                .map(|row| (row.t_s, f(row).to_degrees())),
        )
        .color("black")
        .dashed()
    };
    let theta_o = Panel::new("Object angle θ_O")
        .x_label("t [s]")
        .y_label("θ_O [deg]")
        .series(reference(|r| r.theta_o_ref_rad));
    let theta_g = Panel::new("Gripper angle θ_G")
        .x_label("t [s]")
        .y_label("θ_G [deg]")
        .series(reference(|r| r.theta_g_ref_rad));
    Figure::new()
        .title("Fig. 5: closed-loop under contacts at t = 40 s and 150 s (mean and 95 % band)")
        .panel(band_series(
            theta_o,
            "θ_O",
            "#1f77b4",
            &band(&t.closed_disturbed, deg(|r| r.theta_o_rad)),
        ))
        .panel(band_series(
            theta_g,
            "θ_G",
            "#ff7f0e",
            &band(&t.closed_disturbed, deg(|r| r.theta_g_rad)),
        ))
        .size(960.0, 300.0)
}
