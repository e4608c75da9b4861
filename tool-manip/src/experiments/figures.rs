//! The paper's Figs. 4-5 from simulated trials: estimator error in three
//! conditions (open loop undisturbed; open loop with a contact at 40 s;
//! closed loop with contacts at 40 s and 150 s), and the closed loop's θ_O and
//! θ_G against the reference, each as the mean and 95 % band over trials.

use crate::planner::Plan;
use crate::plant::randomized;
use crate::report::{Figure, Panel, Series};
use crate::scenario::Scenario;
use crate::simulation::{parse_disturbance, TrialConfig, TrialError, TrialResult, TrialRow};

use super::calibration::knock_spec;
use super::parallel::parallel_map;
use super::trial::{run_controller, trial_seeds, ControllerKind};

/// Plot every n-th step (0.25 s).
const STRIDE: usize = 5;
/// Keep simulating this long after a failure, to show the estimator diverge.
const POST_FAILURE_S: f64 = 40.0;

pub struct FigureTrials {
    pub open_nominal: Vec<TrialResult>,
    pub open_disturbed: Vec<TrialResult>,
    pub closed_disturbed: Vec<TrialResult>,
}

struct Condition {
    kind: ControllerKind,
    disturbances: Vec<String>,
}

pub fn run_figure_trials(
    scenario: &Scenario,
    plan: &Plan,
    trials: usize,
    base_seed: u64,
    d2_knock_n: [f64; 2],
    workers: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<FigureTrials, TrialError> {
    trial_seeds(base_seed, trials)?;
    let at_40 = knock_spec(40.0, d2_knock_n[0]);
    let at_150 = knock_spec(150.0, d2_knock_n[1]);
    let conditions = [
        Condition {
            kind: ControllerKind::OpenLoop,
            disturbances: vec![],
        },
        Condition {
            kind: ControllerKind::OpenLoop,
            disturbances: vec![at_40.clone()],
        },
        Condition {
            kind: ControllerKind::ClosedLoop,
            disturbances: vec![at_40, at_150],
        },
    ];
    let jobs: Vec<(usize, u64)> = (0..3)
        .flat_map(|c| (0..trials).map(move |k| (c, base_seed + k as u64)))
        .collect();
    let run = |&(c, seed): &(usize, u64)| trial(scenario, plan, &conditions[c], seed);
    let mut results = parallel_map(&jobs, workers, &run, &|done, total, _| {
        progress(done, total)
    })
    .into_iter();
    let mut take = || results.by_ref().take(trials).collect::<Result<Vec<_>, _>>();
    Ok(FigureTrials {
        open_nominal: take()?,
        open_disturbed: take()?,
        closed_disturbed: take()?,
    })
}

fn trial(
    scenario: &Scenario,
    plan: &Plan,
    condition: &Condition,
    seed: u64,
) -> Result<TrialResult, TrialError> {
    let r = randomized(scenario, seed);
    let mut c = TrialConfig::new(scenario);
    c.seed = seed;
    c.plant = r.config(&c.plant);
    c.plant_scenario = r.scenario;
    c.post_failure_s = POST_FAILURE_S;
    for spec in &condition.disturbances {
        c.disturbances
            .push(parse_disturbance(spec, scenario).map_err(|e| TrialError::Setup(e.to_string()))?);
    }
    run_controller(scenario, plan, &c, condition.kind)
}

/// Mean and half-width of the 95 % band (1.96 σ over trials) of `value` at
/// each plotted step, over the trials that reached it.
fn band(trials: &[TrialResult], value: impl Fn(&TrialRow) -> f64) -> Vec<(f64, f64, f64)> {
    let len = trials.iter().map(|t| t.rows.len()).max().unwrap_or(0);
    (0..len)
        .step_by(STRIDE)
        .filter_map(|k| {
            let v: Vec<(f64, f64)> = trials
                .iter()
                .filter_map(|t| t.rows.get(k))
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

fn error_deg(row: &TrialRow) -> f64 {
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
    let deg = |f: fn(&TrialRow) -> f64| move |row: &TrialRow| f(row).to_degrees();
    let reference = |f: fn(&TrialRow) -> f64| {
        let first = t
            .closed_disturbed
            .first()
            .map(|r| r.rows.as_slice())
            .unwrap_or(&[]);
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
        .title("Fig. 5: closed loop under contacts at t = 40 s and 150 s (mean and 95 % band)")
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
