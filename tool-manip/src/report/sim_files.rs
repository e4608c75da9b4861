//! Outputs of one simulated trial: `sim.csv` (a row per plant step),
//! `summary.json`, and three plots: θ_O true vs estimated with its 95 % band
//! (the paper's Fig. 4), θ_S true vs measured, contact forces.

use std::fmt::Write;
use std::path::PathBuf;

use serde::Serialize;

use crate::scenario::Scenario;
use crate::simulation::{TrialResult, TrialRow};

use super::output_dir::{OutputDir, OutputError};
use super::svg::{Figure, Panel, Series};

pub const SIM_CSV_HEADER: &str =
    "t_s,theta_o_ref_rad,theta_o_rad,theta_o_est_rad,theta_o_est_std_rad,\
theta_s_rad,theta_s_meas_rad,theta_g_rad,theta_g_ref_rad,f_a_normal_n,f_a_tangential_n,mode_a,\
f_b_normal_n,f_b_tangential_n,mode_b,grasp_moment_nm,grasp_slipping,pivot_x_m,slip_flag,failure,\
ctrl_iterations,ctrl_status,ctrl_fallback,\
gripper_x_m,gripper_y_m,tool_x_m,tool_y_m,theta_t_rad,pivot_y_m,f_a_x_n,f_a_y_n,f_b_x_n,f_b_y_n,\
f_c_x_n,f_c_y_n,est_pivot_x_m,est_width_m,est_height_m,b_tip_offset_m,tool_contact";

/// `timing.csv`: the wall time of each controller solve, the one output that depends on the
/// machine (everything else is the same bytes for the same inputs and seed).
pub const TIMING_CSV_HEADER: &str = "t_s,ctrl_iterations,ctrl_solve_time_s";

/// Plots use every n-th row (0.2 s at the default 0.05 s step).
const PLOT_STRIDE: usize = 4;

pub struct SimFiles {
    pub csv: PathBuf,
    pub json: PathBuf,
    pub theta_o_svg: PathBuf,
    pub theta_s_svg: PathBuf,
    pub forces_svg: PathBuf,
    pub timing_csv: PathBuf,
}

pub fn sim_csv(rows: &[TrialRow]) -> String {
    let mut out = String::with_capacity(200 * rows.len());
    out.push_str(SIM_CSV_HEADER);
    out.push('\n');
    for r in rows {
        let _ = write!(
            out,
            "{:.3},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.6e},{:.6e},{},{:.6e},{:.6e},{},{:.6e},{},{:.6e},{},{},{},{},{}",
            r.t_s, r.theta_o_ref_rad, r.theta_o_rad, r.theta_o_est_rad, r.theta_o_est_std_rad,
            r.theta_s_rad, r.theta_s_meas_rad, r.theta_g_rad, r.theta_g_ref_rad,
            r.f_a_normal_n, r.f_a_tangential_n, r.mode_a, r.f_b_normal_n, r.f_b_tangential_n, r.mode_b,
            r.grasp_moment_nm, r.grasp_slipping, r.pivot_x_m, r.slip_flag, r.failure,
            r.ctrl_iterations.map_or(String::new(), |i| i.to_string()),
            r.ctrl_status,
            r.ctrl_fallback
        );
        // The replay columns (appended, so older readers of the first 23 keep working).
        let extra = [
            r.gripper_m[0],
            r.gripper_m[1],
            r.tool_pose[0],
            r.tool_pose[1],
            r.tool_pose[2],
            r.pivot_y_m,
            r.f_a_world_n[0],
            r.f_a_world_n[1],
            r.f_b_world_n[0],
            r.f_b_world_n[1],
            r.f_c_world_n[0],
            r.f_c_world_n[1],
            r.est_pivot_x_m,
            r.est_size_m[0],
            r.est_size_m[1],
            r.b_tip_offset_m,
        ];
        for v in extra {
            let _ = write!(out, ",{v:.9e}");
        }
        let _ = write!(out, ",{}", r.tool_contact);
        out.push('\n');
    }
    out
}

/// A row per controller solve: its time, iterations and wall time.
pub fn timing_csv(rows: &[TrialRow]) -> String {
    let mut out = String::from(TIMING_CSV_HEADER);
    out.push('\n');
    for r in rows {
        if let (Some(i), Some(t)) = (r.ctrl_iterations, r.ctrl_solve_time_s) {
            let _ = writeln!(out, "{:.3},{i},{t:.6e}", r.t_s);
        }
    }
    out
}

#[derive(Serialize)]
struct SummaryFile<'a, T: Serialize> {
    tool_version: &'static str,
    controller: &'a str,
    seed: u64,
    disturbances: &'a [String],
    summary: &'a T,
    scenario: &'a Scenario,
}

pub fn sim_json(
    result: &TrialResult,
    scenario: &Scenario,
    controller: &str,
    seed: u64,
    disturbances: &[String],
) -> String {
    let file = SummaryFile {
        tool_version: env!("CARGO_PKG_VERSION"),
        controller,
        seed,
        disturbances,
        summary: &result.summary,
        scenario,
    };
    serde_json::to_string_pretty(&file).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

fn series(rows: &[TrialRow], label: &str, f: impl Fn(&TrialRow) -> f64) -> Series {
    let points: Vec<(f64, f64)> = rows
        .iter()
        .step_by(PLOT_STRIDE)
        .map(|r| (r.t_s, f(r)))
        .filter(|p| p.1.is_finite())
        .collect();
    Series::new(label, points)
}

fn deg(v: f64) -> f64 {
    v.to_degrees()
}

pub fn theta_o_figure(rows: &[TrialRow]) -> Figure {
    let band = |sign: f64| {
        move |r: &TrialRow| deg(r.theta_o_est_rad + sign * 1.96 * r.theta_o_est_std_rad)
    };
    let angles = Panel::new("Object angle: true, estimated (95 % band), reference")
        .x_label("t [s]")
        .y_label("θ_O [deg]")
        .series(series(rows, "θ_O true", |r| deg(r.theta_o_rad)))
        .series(series(rows, "θ̂_O estimate", |r| deg(r.theta_o_est_rad)))
        .series(series(rows, "θ̂_O + 1.96σ", band(1.0)).dashed())
        .series(series(rows, "θ̂_O − 1.96σ", band(-1.0)).dashed())
        .series(
            series(rows, "θ̄_O reference", |r| deg(r.theta_o_ref_rad))
                .color("black")
                .dashed(),
        );
    let error = Panel::new("Estimation error")
        .x_label("t [s]")
        .y_label("θ̂_O − θ_O [deg]")
        .series(series(rows, "error", |r| {
            deg(r.theta_o_est_rad - r.theta_o_rad)
        }))
        .series(series(rows, "+1.96σ", |r| deg(1.96 * r.theta_o_est_std_rad)).dashed())
        .series(series(rows, "−1.96σ", |r| deg(-1.96 * r.theta_o_est_std_rad)).dashed());
    Figure::new()
        .title("Tactile estimator (cf. Fig. 4)")
        .panel(angles)
        .panel(error)
        .size(960.0, 320.0)
}

pub fn theta_s_figure(rows: &[TrialRow]) -> Figure {
    let panel = Panel::new("In-grasp rotation and gripper angle")
        .x_label("t [s]")
        .y_label("θ_S [deg]")
        .series(series(rows, "θ_S true", |r| deg(r.theta_s_rad)))
        .series(series(
            rows,
            "θ_S measured (GelSlim, relative to the nominal grasp)",
            |r| deg(r.theta_s_meas_rad),
        ));
    let gripper = Panel::new("Gripper angle")
        .x_label("t [s]")
        .y_label("θ_G [deg]")
        .series(series(rows, "θ_G", |r| deg(r.theta_g_rad)))
        .series(series(rows, "θ_G plan", |r| deg(r.theta_g_ref_rad)).dashed());
    Figure::new()
        .title("Grasp")
        .panel(panel)
        .panel(gripper)
        .size(960.0, 280.0)
}

pub fn forces_figure(rows: &[TrialRow]) -> Figure {
    let contacts = Panel::new("Contact forces")
        .x_label("t [s]")
        .y_label("force [N]")
        .series(series(rows, "A normal (floor)", |r| r.f_a_normal_n))
        .series(series(rows, "A tangential", |r| r.f_a_tangential_n))
        .series(series(rows, "B normal (tool)", |r| r.f_b_normal_n))
        .series(series(rows, "B tangential", |r| r.f_b_tangential_n));
    let grasp = Panel::new("Grasp moment")
        .x_label("t [s]")
        .y_label("moment [N·m]")
        .series(series(rows, "gripper → tool moment", |r| {
            r.grasp_moment_nm
        }));
    Figure::new()
        .title("Forces")
        .panel(contacts)
        .panel(grasp)
        .size(960.0, 280.0)
}

/// Stages `sim.csv`, `summary.json` and the three plots in `out` (the caller commits).
pub fn write_sim_files(
    result: &TrialResult,
    scenario: &Scenario,
    controller: &str,
    seed: u64,
    disturbances: &[String],
    out: &mut OutputDir,
) -> Result<SimFiles, OutputError> {
    let json = sim_json(result, scenario, controller, seed, disturbances);
    Ok(SimFiles {
        csv: out.write("sim.csv", sim_csv(&result.rows).as_bytes())?,
        json: out.write("summary.json", json.as_bytes())?,
        theta_o_svg: out.write(
            "theta_o.svg",
            theta_o_figure(&result.rows).to_svg().as_bytes(),
        )?,
        theta_s_svg: out.write(
            "theta_s.svg",
            theta_s_figure(&result.rows).to_svg().as_bytes(),
        )?,
        forces_svg: out.write(
            "forces.svg",
            forces_figure(&result.rows).to_svg().as_bytes(),
        )?,
        timing_csv: out.write("timing.csv", timing_csv(&result.rows).as_bytes())?,
    })
}
