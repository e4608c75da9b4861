//! The files of one plan: `plan.csv` (one row per knot), `plan.json` (resolved scenario and
//! solve summary) and `plan.svg` (see [`super::plan_plot`]).

use std::fmt::Write;
use std::path::PathBuf;

use serde::Serialize;

use crate::planner::Plan;
use crate::scenario::Scenario;

use super::output_dir::{OutputDir, OutputError};
use super::plan_plot::plan_figure;

/// Header of `plan.csv`: knot index, time, then the knot variables with their SI units.
pub const PLAN_CSV_HEADER: &str =
    "k,t_s,theta_o_rad,theta_t_rad,theta_g_rad,f_ax_n,f_ay_n,f_t_n,f_n_n,u_x_n,u_y_n";

/// Where [`write_plan_files`] put the three files.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlanFiles {
    pub csv: PathBuf,
    pub json: PathBuf,
    pub svg: PathBuf,
}

/// `plan.csv`: t_s = k · knot period; `{:.12e}` keeps every value to 13 significant digits,
/// enough to compare against the reference solution far below the solver tolerance.
pub fn plan_csv(plan: &Plan) -> String {
    let mut out = String::with_capacity(160 * (plan.knots.len() + 1));
    out.push_str(PLAN_CSV_HEADER);
    out.push('\n');
    for (k, z) in plan.knots.iter().enumerate() {
        let _ = write!(out, "{k},{:.12e}", k as f64 * plan.knot_period_s);
        for value in z {
            let _ = write!(out, ",{value:.12e}");
        }
        out.push('\n');
    }
    out
}

/// The record in `plan.json`.
#[derive(Serialize)]
struct PlanRecord<'a> {
    tool_manip_version: &'static str,
    scenario: &'a Scenario,
    status: &'a str,
    objective: f64,
    tracking_cost: f64,
    force_cost: f64,
    iterations: usize,
    max_equality_residual: f64,
    max_inequality_violation: f64,
    /// Knots in the plan (task.knots + 1).
    knots: usize,
    knot_period_s: f64,
}

/// `plan.json`: the resolved scenario (every key explicit, so the run can be repeated from it
/// alone) and the solve summary, pretty-printed. No wall-clock time: the same scenario gives
/// the same bytes on any machine (the solve time is printed, not stored).
pub fn plan_json(plan: &Plan, scenario: &Scenario) -> String {
    let record = PlanRecord {
        tool_manip_version: env!("CARGO_PKG_VERSION"),
        scenario,
        status: &plan.status.to_string(),
        objective: plan.objective,
        tracking_cost: plan.tracking_cost,
        force_cost: plan.force_cost,
        iterations: plan.iterations,
        max_equality_residual: plan.max_equality_residual,
        max_inequality_violation: plan.max_inequality_violation,
        knots: plan.knots.len(),
        knot_period_s: plan.knot_period_s,
    };
    // Only numbers, strings and arrays: serialisation cannot fail (non-finite becomes null).
    let mut text = serde_json::to_string_pretty(&record).expect("plan record serialises to JSON");
    text.push('\n');
    text
}

/// Stages `plan.csv`, `plan.json` and `plan.svg` in `out` (see [`OutputDir`]; the caller
/// commits). Errors name the file.
pub fn write_plan_files(
    plan: &Plan,
    scenario: &Scenario,
    out: &mut OutputDir,
) -> Result<PlanFiles, OutputError> {
    Ok(PlanFiles {
        csv: out.write("plan.csv", plan_csv(plan).as_bytes())?,
        json: out.write("plan.json", plan_json(plan, scenario).as_bytes())?,
        svg: out.write("plan.svg", plan_figure(plan, scenario).to_svg().as_bytes())?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::NV;

    fn tiny_plan() -> Plan {
        let knot = |k: f64| -> [f64; NV] { std::array::from_fn(|i| k + i as f64 / 10.0) };
        Plan {
            knots: vec![knot(0.0), knot(1.0), knot(2.0)],
            knot_period_s: 1.25,
            objective: 3.5,
            tracking_cost: 3.0,
            force_cost: 0.5,
            status: ipopt::Status::SolveSucceeded,
            iterations: 7,
            solve_time_s: 0.01,
            max_equality_residual: 1e-12,
            max_inequality_violation: 0.0,
            stats: Default::default(),
        }
    }

    #[test]
    fn csv_has_header_and_one_row_per_knot() {
        let csv = plan_csv(&tiny_plan());
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], PLAN_CSV_HEADER);
        assert_eq!(lines.len(), 4);
        let row: Vec<f64> = lines[2].split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(row.len(), 11);
        assert_eq!((row[0], row[1], row[2]), (1.0, 1.25, 1.0));
        assert!((row[10] - 1.8).abs() < 1e-12);
    }

    #[test]
    fn json_round_trips_scenario_and_summary() {
        let mut scenario = Scenario::p0();
        scenario.apply_override("object=O3").unwrap();
        let text = plan_json(&tiny_plan(), &scenario);
        let value: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(value["objective"], 3.5);
        assert_eq!(value["knots"], 3);
        assert_eq!(value["status"], "SolveSucceeded");
        let back: Scenario = serde_json::from_value(value["scenario"].clone()).unwrap();
        assert_eq!(back, scenario);
    }

    #[test]
    fn writes_the_three_files() {
        let dir =
            std::env::temp_dir().join(format!("tool-manip-plan-files-{}", std::process::id()));
        let mut out = OutputDir::create(&dir).unwrap();
        let files = write_plan_files(&tiny_plan(), &Scenario::p0(), &mut out).unwrap();
        out.commit("plan test").unwrap();
        for path in [&files.csv, &files.json, &files.svg] {
            assert!(
                std::fs::metadata(path).unwrap().len() > 0,
                "{}",
                path.display()
            );
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
