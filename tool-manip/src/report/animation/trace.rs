//! What a replay shows, read from a run's directory: the poses, forces and flags of every
//! row of `sim.csv` (or every knot of `plan.csv`), the scenario and the disturbances.

use std::path::Path;

use crate::mechanics::{knot_points, NV};
use crate::planar::rotate;
use crate::plant::ContactMode;
use crate::scenario::Scenario;
use crate::simulation::{parse_disturbance, Disturbance, ForcePulse};

use super::csv::{Row, Table};
use super::error::AnimationError;

/// Where the trace came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TraceKind {
    /// An offline plan: A and B stick, no estimator, no events.
    Plan,
    /// A simulated trial.
    Trial,
}

/// The estimator's box at one instant: p̂_A = (x, floor), r̂_O, θ̂_O and its σ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EstimatedBox {
    pub pivot_x_m: f64,
    pub size_m: [f64; 2],
    pub theta_o_rad: f64,
    pub theta_o_std_rad: f64,
}

/// One instant of the scene, Σ_W throughout.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub t_s: f64,
    /// (x_A, y_A, θ_O).
    pub object_pose: [f64; 3],
    /// (x_c, y_c, θ_T): the tip centre c.
    pub tool_pose: [f64; 3],
    /// (x_S, y_S, θ_G).
    pub gripper_pose: [f64; 3],
    pub theta_s_rad: f64,
    /// NaN while no tactile sample has arrived.
    pub theta_s_meas_rad: f64,
    /// (θ̄_O, θ̄_G) of the plan at this time.
    pub reference_rad: [f64; 2],
    pub estimate: Option<EstimatedBox>,
    /// Forces on the object at A and at B, and gripper → tool at S (N).
    pub forces_n: [[f64; 2]; 3],
    /// Modes at A, B and of the grasp (slip = the tool moved in the grasp).
    pub modes: [ContactMode; 3],
    pub slip_flag: bool,
    /// The failure label once the trial has failed.
    pub failure: Option<String>,
}

/// A run to replay.
#[derive(Clone, Debug)]
pub struct Trace {
    pub kind: TraceKind,
    pub scenario: Scenario,
    pub samples: Vec<Sample>,
    /// The force pulses of the trial (pushes and knocks).
    pub pulses: Vec<ForcePulse>,
    /// Initial in-grasp rotation of a `slip:` disturbance (rad).
    pub initial_slip_rad: Option<f64>,
}

impl Trace {
    /// Reads `dir/sim.csv` + `dir/summary.json` if present, else `dir/plan.csv` +
    /// `dir/plan.json`.
    pub fn load(dir: &Path) -> Result<Self, AnimationError> {
        let has = |name: &str| dir.join(name).is_file();
        if has("sim.csv") && has("summary.json") {
            load_trial(&dir.join("sim.csv"), &dir.join("summary.json"))
        } else if has("plan.csv") && has("plan.json") {
            load_plan(&dir.join("plan.csv"), &dir.join("plan.json"))
        } else {
            Err(AnimationError::MissingInput {
                dir: dir.to_path_buf(),
            })
        }
    }

    pub fn start_s(&self) -> f64 {
        self.samples[0].t_s
    }

    pub fn end_s(&self) -> f64 {
        self.samples[self.samples.len() - 1].t_s
    }

    /// The last sample at or before `t_s` (the first one before the start).
    pub fn at(&self, t_s: f64) -> &Sample {
        let i = self.samples.partition_point(|s| s.t_s <= t_s + 1e-9);
        &self.samples[i.saturating_sub(1)]
    }
}

fn read_json(path: &Path) -> Result<serde_json::Value, AnimationError> {
    let text = std::fs::read_to_string(path).map_err(|source| AnimationError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    serde_json::from_str(&text)
        .map_err(|e| AnimationError::invalid(path, Some(e.line()), format!("invalid JSON: {e}")))
}

fn scenario_of(path: &Path, json: &serde_json::Value) -> Result<Scenario, AnimationError> {
    let value = json
        .get("scenario")
        .ok_or_else(|| AnimationError::invalid(path, None, "no `scenario` record".into()))?;
    let scenario: Scenario = serde_json::from_value(value.clone())
        .map_err(|e| AnimationError::invalid(path, None, format!("scenario: {e}")))?;
    // The same checks as a scenario the planner reads: a negative width would draw.
    scenario
        .validate()
        .map_err(|e| AnimationError::invalid(path, None, format!("scenario: {e}")))?;
    Ok(scenario)
}

const SIM_COLUMNS: [&str; 28] = [
    "t_s",
    "theta_o_ref_rad",
    "theta_o_rad",
    "theta_o_est_rad",
    "theta_o_est_std_rad",
    "theta_s_rad",
    "theta_s_meas_rad",
    "theta_g_rad",
    "theta_g_ref_rad",
    "mode_a",
    "mode_b",
    "grasp_slipping",
    "pivot_x_m",
    "slip_flag",
    "failure",
    "gripper_x_m",
    "gripper_y_m",
    "tool_x_m",
    "tool_y_m",
    "theta_t_rad",
    "pivot_y_m",
    "f_a_x_n",
    "f_a_y_n",
    "f_b_x_n",
    "f_b_y_n",
    "est_pivot_x_m",
    "est_width_m",
    "est_height_m",
];

fn load_trial(csv: &Path, json_path: &Path) -> Result<Trace, AnimationError> {
    let json = read_json(json_path)?;
    let scenario = scenario_of(json_path, &json)?;
    let (pulses, initial_slip_rad) = disturbances(json_path, &json, &scenario)?;
    let table = Table::read(csv)?;
    table.require(&SIM_COLUMNS)?;
    table.require(&["f_c_x_n", "f_c_y_n"])?;
    let samples = table
        .rows()
        .map(|r| trial_sample(&r))
        .collect::<Result<Vec<_>, _>>()?;
    check_times(&table, &samples)?;
    Ok(Trace {
        kind: TraceKind::Trial,
        scenario,
        samples,
        pulses,
        initial_slip_rad,
    })
}

fn disturbances(
    path: &Path,
    json: &serde_json::Value,
    scenario: &Scenario,
) -> Result<(Vec<ForcePulse>, Option<f64>), AnimationError> {
    let specs = json
        .get("disturbances")
        .and_then(|d| d.as_array())
        .ok_or_else(|| AnimationError::invalid(path, None, "no `disturbances` list".into()))?;
    let mut pulses = Vec::new();
    let mut slip = None;
    for spec in specs {
        let text = spec.as_str().ok_or_else(|| {
            AnimationError::invalid(path, None, format!("disturbance {spec} is not a string"))
        })?;
        match parse_disturbance(text, scenario)
            .map_err(|e| AnimationError::invalid(path, None, e.to_string()))?
        {
            Disturbance::Push(p) => pulses.push(p),
            Disturbance::InitialSlip { theta_s0_rad } => {
                *slip.get_or_insert(0.0) += theta_s0_rad;
            }
        }
    }
    Ok((pulses, slip))
}

fn mode(row: &Row, name: &str) -> Result<ContactMode, AnimationError> {
    match row.string(name)?.as_str() {
        "stick" => Ok(ContactMode::Stick),
        "slip" => Ok(ContactMode::Slip),
        "separated" => Ok(ContactMode::Separated),
        other => Err(row.error(format!(
            "{name} = `{other}`, expected stick, slip or separated"
        ))),
    }
}

fn pair(row: &Row, x: &str, y: &str) -> Result<[f64; 2], AnimationError> {
    Ok([row.finite(x)?, row.finite(y)?])
}

fn trial_sample(r: &Row) -> Result<Sample, AnimationError> {
    let estimate = {
        let e = [
            r.number("est_pivot_x_m")?,
            r.number("est_width_m")?,
            r.number("est_height_m")?,
            r.number("theta_o_est_rad")?,
            r.number("theta_o_est_std_rad")?,
        ];
        e.iter().all(|v| v.is_finite()).then_some(EstimatedBox {
            pivot_x_m: e[0],
            size_m: [e[1], e[2]],
            theta_o_rad: e[3],
            theta_o_std_rad: e[4],
        })
    };
    let failure = r.string("failure")?;
    Ok(Sample {
        t_s: r.finite("t_s")?,
        object_pose: [
            r.finite("pivot_x_m")?,
            r.finite("pivot_y_m")?,
            r.finite("theta_o_rad")?,
        ],
        tool_pose: [
            r.finite("tool_x_m")?,
            r.finite("tool_y_m")?,
            r.finite("theta_t_rad")?,
        ],
        gripper_pose: [
            r.finite("gripper_x_m")?,
            r.finite("gripper_y_m")?,
            r.finite("theta_g_rad")?,
        ],
        theta_s_rad: r.finite("theta_s_rad")?,
        theta_s_meas_rad: r.number("theta_s_meas_rad")?,
        reference_rad: [r.finite("theta_o_ref_rad")?, r.finite("theta_g_ref_rad")?],
        estimate,
        forces_n: [
            pair(r, "f_a_x_n", "f_a_y_n")?,
            pair(r, "f_b_x_n", "f_b_y_n")?,
            pair(r, "f_c_x_n", "f_c_y_n")?,
        ],
        modes: [
            mode(r, "mode_a")?,
            mode(r, "mode_b")?,
            if r.flag("grasp_slipping")? {
                ContactMode::Slip
            } else {
                ContactMode::Stick
            },
        ],
        slip_flag: r.flag("slip_flag")?,
        failure: (!failure.is_empty()).then_some(failure),
    })
}

/// Times must increase strictly: the frame lookup bisects them.
fn check_times(table: &Table, samples: &[Sample]) -> Result<(), AnimationError> {
    for (k, pair) in samples.windows(2).enumerate() {
        if pair[1].t_s <= pair[0].t_s {
            let line = table.rows().nth(k + 1).map(|r| r.line());
            return Err(AnimationError::invalid(
                table.path(),
                line,
                format!(
                    "t_s = {} does not increase (previous row {})",
                    pair[1].t_s, pair[0].t_s
                ),
            ));
        }
    }
    Ok(())
}

const PLAN_COLUMNS: [&str; 11] = [
    "k",
    "t_s",
    "theta_o_rad",
    "theta_t_rad",
    "theta_g_rad",
    "f_ax_n",
    "f_ay_n",
    "f_t_n",
    "f_n_n",
    "u_x_n",
    "u_y_n",
];

fn load_plan(csv: &Path, json_path: &Path) -> Result<Trace, AnimationError> {
    let json = read_json(json_path)?;
    let scenario = scenario_of(json_path, &json)?;
    let table = Table::read(csv)?;
    table.require(&PLAN_COLUMNS)?;
    let samples = table
        .rows()
        .map(|r| plan_sample(&r, &scenario))
        .collect::<Result<Vec<_>, _>>()?;
    check_times(&table, &samples)?;
    Ok(Trace {
        kind: TraceKind::Plan,
        scenario,
        samples,
        pulses: Vec::new(),
        initial_slip_rad: None,
    })
}

/// A knot placed in Σ_W with the planner's own kinematics ([`knot_points`], p_A at the
/// origin), shifted to the scenario's pivot.
fn plan_sample(r: &Row, scenario: &Scenario) -> Result<Sample, AnimationError> {
    let mut z = [0.0; NV];
    for (value, name) in z.iter_mut().zip(&PLAN_COLUMNS[2..]) {
        *value = r.finite(name)?;
    }
    let [theta_o, theta_t, theta_g, f_ax, f_ay, f_t, f_n, u_x, u_y] = z;
    let points = knot_points(&scenario.model_params(), &z);
    let pivot = scenario.object.pivot_m;
    let shift = |p: [f64; 2]| [p[0] + pivot[0], p[1] + pivot[1]];
    let b = shift(points.vertex_m);
    let s = shift(points.grasp_m);
    Ok(Sample {
        t_s: r.finite("t_s")?,
        object_pose: [pivot[0], pivot[1], theta_o],
        tool_pose: [b[0], b[1], theta_t],
        gripper_pose: [s[0], s[1], theta_g],
        theta_s_rad: theta_t - theta_g - scenario.tool.gamma_rad,
        theta_s_meas_rad: f64::NAN,
        reference_rad: [theta_o, theta_g],
        estimate: None,
        forces_n: [
            [f_ax, f_ay],
            rotate(theta_t, [f_t, f_n]),
            rotate(theta_g, [u_x, u_y]),
        ],
        modes: [ContactMode::Stick; 3],
        slip_flag: false,
        failure: None,
    })
}
