//! `experiment`: Table II, Figs. 4-5 and the Disturbance 2 calibration sweep.

use std::fmt::Write;
use std::process::ExitCode;
use std::sync::Mutex;

use tool_manip::experiments::{
    calibrate_knock, run_table2, table2_markdown, ControllerKind, KnockCalibration, Table2Config,
    Table2Controller, CELL_NAMES,
};
use tool_manip::planner::Plan;
use tool_manip::planner::{self, PlannerOptions};
use tool_manip::report::write_text_file;
use tool_manip::scenario::Scenario;

use crate::cli::{CalibrateArgs, ExperimentArgs, ExperimentCommand, Table2Args};
use crate::error::CliError;
use crate::output::print_text;
use crate::progress::Progress;

pub fn run(args: &ExperimentArgs) -> Result<ExitCode, CliError> {
    match &args.which {
        ExperimentCommand::Table2(a) => table2(a),
        ExperimentCommand::Figures(a) => super::figures::run(a),
        ExperimentCommand::CalibrateD2(a) => calibrate(a),
    }
}

/// The columns of `--controllers`; the robustification flags change the robust column only.
fn table2_controllers(args: &Table2Args) -> Result<Vec<Table2Controller>, CliError> {
    let kinds: Vec<ControllerKind> = if args.controllers.is_empty() {
        vec![ControllerKind::OpenLoop, ControllerKind::ClosedLoop]
    } else {
        args.controllers
            .iter()
            .map(|&c| super::robust::kind(c))
            .collect()
    };
    let robust = kinds.contains(&ControllerKind::RobustClosedLoop);
    if super::robust::any(&args.robust) && !robust {
        return Err(CliError::InvalidInput(
            "the --mpc-* and --transient-* flags change the robust-closed-loop column: add it to --controllers".into(),
        ));
    }
    let mut out = Vec::new();
    for kind in kinds {
        let mut c = Table2Controller::of(kind);
        if kind == ControllerKind::RobustClosedLoop {
            c.closed_loop = c
                .closed_loop
                .map(|o| super::robust::apply(o, &args.robust))
                .transpose()?;
        }
        c.closed_loop = c
            .closed_loop
            .map(|o| super::robust::with_deadline(o, args.mpc_deadline_ms))
            .transpose()?;
        if out.iter().any(|o: &Table2Controller| o.name == c.name) {
            return Err(CliError::InvalidInput(format!(
                "--controllers: {} is listed twice",
                c.name
            )));
        }
        out.push(c);
    }
    Ok(out)
}

/// The rows of `--cells` (default: all five), as indices into `cells`.
fn table2_cells(args: &Table2Args) -> Result<Vec<usize>, CliError> {
    if args.cells.is_empty() {
        return Ok((0..CELL_NAMES.len()).collect());
    }
    args.cells
        .iter()
        .map(|name| {
            CELL_NAMES.iter().position(|c| c == name).ok_or_else(|| {
                CliError::InvalidInput(format!(
                    "--cells {name}: unknown row (one of {})",
                    CELL_NAMES.join(", ")
                ))
            })
        })
        .collect()
}

fn table2(args: &Table2Args) -> Result<ExitCode, CliError> {
    let controllers = table2_controllers(args)?;
    let cells = table2_cells(args)?;
    let scenario = Scenario::p0();
    for o in controllers.iter().filter_map(|c| c.closed_loop.as_ref()) {
        super::robust::check_scenario(o, &scenario)?;
    }
    let plan = planner::plan(&scenario, &PlannerOptions::default())?;
    let d2 = match args.d2_knock_n {
        Some(f) if f.is_finite() => [f, f],
        Some(f) => {
            return Err(CliError::InvalidInput(format!(
                "--d2-knock-n {f}: must be finite"
            )))
        }
        None => d2_knocks(&scenario, &plan)?,
    };
    let config = Table2Config {
        scenario,
        trials: args.trials as usize,
        base_seed: args.seed,
        d2_knock_n: d2,
        workers: args.workers.max(1),
        controllers,
        cells,
    };
    let jobs = config.trials * config.cells.len() * config.controllers.len();
    let bar = Mutex::new(Progress::new(jobs));
    let started = std::time::Instant::now();
    let table = run_table2(&config, &plan, &|done, _total, label| {
        bar.lock()
            .unwrap_or_else(|p| p.into_inner())
            .show(done, label);
    });
    bar.lock().unwrap_or_else(|p| p.into_inner()).finish("done");
    let markdown = table2_markdown(&table);
    let json = serde_json::to_string_pretty(&table).map_err(|e| CliError::Other(e.to_string()))?;
    write_text_file(&args.out, "table2.json", &json)?;
    write_text_file(&args.out, "table2.md", &markdown)?;
    let mut out = markdown;
    let _ = writeln!(
        out,
        "\n{:.1} s; wrote {}/table2.json, table2.md",
        started.elapsed().as_secs_f64(),
        args.out.display()
    );
    print_text(&out)?;
    Ok(ExitCode::SUCCESS)
}

/// The calibrated Disturbance 2 knocks at 40 s and 150 s.
pub fn d2_knocks(scenario: &Scenario, plan: &Plan) -> Result<[f64; 2], CliError> {
    let at = |t| {
        calibrate_knock(scenario, plan, t)
            .map(|c| c.knock_n)
            .map_err(|e| CliError::Other(e.to_string()))
    };
    Ok([at(40.0)?, at(150.0)?])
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
    let plan = planner::plan(&scenario, &PlannerOptions::default())?;
    let c =
        calibrate_knock(&scenario, &plan, args.at).map_err(|e| CliError::Other(e.to_string()))?;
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
