//! Sizing Disturbance 2 (MODEL.md §3.6): the event must change the contact
//! state irreversibly, yet be physically recoverable. In a quasi-static world
//! a knock that does not slip anything is fully reversible, so the knock is
//! the smallest one (in 0.05 N steps, along −x_T, 0.5 s, 5 cm behind the tip)
//! whose nominal open-loop run rotates the tool in the grasp by more than
//! [`IRREVERSIBLE_SLIP_RAD`]. The criterion looks only at the plant, never at
//! whether a controller then succeeds.

use serde::Serialize;

use crate::planner::Plan;
use crate::scenario::Scenario;
use crate::simulation::{parse_disturbance, run_open_loop, TrialConfig, TrialError};

/// In-grasp rotation that counts as an irreversible contact-state change.
pub const IRREVERSIBLE_SLIP_RAD: f64 = 2.0 * std::f64::consts::PI / 180.0;
const FIRST_KNOCK_N: f64 = -0.6;
const KNOCK_STEP_N: f64 = -0.05;
const MAX_STEPS: usize = 40;

#[derive(Clone, Debug, Serialize)]
pub struct SweepRow {
    pub knock_n: f64,
    pub max_in_grasp_rotation_deg: f64,
    pub outcome: String,
    pub final_theta_o_deg: f64,
}

#[derive(Clone, Debug, Serialize)]
pub struct KnockCalibration {
    pub time_s: f64,
    pub knock_n: f64,
    pub sweep: Vec<SweepRow>,
}

pub fn knock_spec(time_s: f64, knock_n: f64) -> String {
    format!("knock:tool:t={time_s}:F={knock_n:.2}:T={KNOCK_DURATION_S}")
}

/// How long the Disturbance 2 knock lasts (s).
pub const KNOCK_DURATION_S: f64 = 0.5;

fn sweep_row(
    scenario: &Scenario,
    plan: &Plan,
    time_s: f64,
    knock_n: f64,
) -> Result<SweepRow, TrialError> {
    let mut c = TrialConfig::new(scenario);
    let d = parse_disturbance(&knock_spec(time_s, knock_n), scenario)
        .map_err(TrialError::Disturbance)?;
    c.disturbances = vec![d];
    let r = run_open_loop(scenario, plan, &c)?;
    let slip = r
        .rows
        .iter()
        .map(|row| row.theta_s_rad.abs())
        .fold(0.0, f64::max);
    Ok(SweepRow {
        knock_n,
        max_in_grasp_rotation_deg: slip.to_degrees(),
        outcome: r.summary.failure.unwrap_or_else(|| {
            if r.summary.success {
                "success".into()
            } else {
                "goal missed".into()
            }
        }),
        final_theta_o_deg: r.summary.final_theta_o_rad.to_degrees(),
    })
}

/// The Disturbance 2 knock at `time_s` for the nominal scenario and plan; `progress(k, max)`
/// is called before sweep run k (1-based) of at most `max`.
pub fn calibrate_knock(
    scenario: &Scenario,
    plan: &Plan,
    time_s: f64,
    progress: &dyn Fn(usize, usize),
) -> Result<KnockCalibration, TrialError> {
    let mut sweep = Vec::new();
    for k in 0..MAX_STEPS {
        progress(k + 1, MAX_STEPS);
        let knock_n = FIRST_KNOCK_N + KNOCK_STEP_N * k as f64;
        let row = sweep_row(scenario, plan, time_s, knock_n)?;
        let found = row.max_in_grasp_rotation_deg > IRREVERSIBLE_SLIP_RAD.to_degrees();
        sweep.push(row);
        if found {
            return Ok(KnockCalibration {
                time_s,
                knock_n,
                sweep,
            });
        }
    }
    Err(TrialError::Setup(
        format!(
            "no knock up to {:.2} N slips the grasp at t = {time_s} s",
            FIRST_KNOCK_N + KNOCK_STEP_N * MAX_STEPS as f64
        )
        .into(),
    ))
}
