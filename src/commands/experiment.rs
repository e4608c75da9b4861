//! `experiment`: Table II, Figs. 4-5 and the Disturbance 2 calibration sweep.

use std::cell::RefCell;
use std::fmt::Write;
use std::process::ExitCode;

use tool_manip::experiments::{calibrate_knock, KnockCalibration, KNOCK_DURATION_S};
use tool_manip::planner::Plan;
use tool_manip::planner::{self, PlannerOptions};
use tool_manip::scenario::Scenario;

use crate::cli::{CalibrateArgs, ExperimentArgs, ExperimentCommand};
use crate::error::CliError;
use crate::output::print_text;
use crate::progress::Progress;

pub fn run(args: &ExperimentArgs) -> Result<ExitCode, CliError> {
    match &args.which {
        ExperimentCommand::Table2(a) => super::table2::run(a),
        ExperimentCommand::Merge(a) => super::table2::merge(a),
        ExperimentCommand::Figures(a) => super::figures::run(a),
        ExperimentCommand::CalibrateD2(a) => calibrate(a),
    }
}

/// The calibrated Disturbance 2 knocks at 40 s and 150 s, with a progress bar.
pub fn d2_knocks(scenario: &Scenario, plan: &Plan) -> Result<[f64; 2], CliError> {
    Ok([40.0, 150.0].map(|t| calibrated(scenario, plan, t).map(|c| c.knock_n)))
        .and_then(|[a, b]| Ok([a?, b?]))
}

/// The calibration sweep at `time_s`, showing each open-loop run on the progress bar.
fn calibrated(scenario: &Scenario, plan: &Plan, time_s: f64) -> Result<KnockCalibration, CliError> {
    let bar = RefCell::new(None::<Progress>);
    let result = calibrate_knock(scenario, plan, time_s, &|k, max| {
        let mut bar = bar.borrow_mut();
        bar.get_or_insert_with(|| Progress::new(max))
            .show(k, &format!("calibrating Disturbance 2 at t = {time_s} s"));
    });
    if let Some(mut b) = bar.into_inner() {
        // A full bar only when the sweep found its knock.
        match &result {
            Ok(_) => b.finish("calibrated"),
            Err(_) => b.abandon(),
        }
    }
    Ok(result?)
}

/// The calibration sweep of Disturbance 2 at `args.at`, as a Markdown table.
fn calibrate(args: &CalibrateArgs) -> Result<ExitCode, CliError> {
    if !(args.at.is_finite() && args.at >= 0.0) {
        return Err(CliError::InvalidInput(format!(
            "--at {}: must be a time ≥ 0",
            args.at
        )));
    }
    let scenario = Scenario::p0();
    // The 0.5 s knock must end inside the plan's run, which is checked before the sweep.
    let duration_s = scenario.task.knots as f64 * scenario.task.knot_period_s;
    if args.at + KNOCK_DURATION_S > duration_s {
        return Err(CliError::InvalidInput(format!(
            "--at {:?}: the {KNOCK_DURATION_S} s knock must end by the end of the run \
             ({duration_s} s)",
            args.at
        )));
    }
    let plan = planner::plan(&scenario, &PlannerOptions::default())?;
    let c = calibrated(&scenario, &plan, args.at)?;
    print_text(&calibration_markdown(&c))?;
    Ok(ExitCode::SUCCESS)
}

fn calibration_markdown(c: &KnockCalibration) -> String {
    let mut out = String::from("| knock [N] | max in-grasp rotation [deg] | open-loop outcome | final θ_O [deg] |\n|---|---|---|---|\n");
    for r in &c.sweep {
        let _ = writeln!(
            out,
            "| {:.2} | {:.2} | {} | {:.2} |",
            r.knock_n, r.max_in_grasp_rotation_deg, r.outcome, r.final_theta_o_deg
        );
    }
    let _ = writeln!(out, "\nDisturbance 2 at t = {} s: {:.2} N (the first knock that slips the grasp by more than 2°).", c.time_s, c.knock_n);
    out
}
