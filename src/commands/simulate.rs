//! `simulate`: plan, then run one trial in the simulated manipulator.

use std::fmt::Write;
use std::process::ExitCode;

use tool_manip::experiments::{run_closed_loop, run_controller};
use tool_manip::planner::{self, PlannerOptions};
use tool_manip::plant::{out_of_range_message, randomized};
use tool_manip::report::animation::AnimationOptions;
use tool_manip::report::{write_sim_files, OutputDir, SimFiles};
use tool_manip::sensors::FaultConfig;
use tool_manip::simulation::{parse_disturbance, TrialConfig, TrialError, TrialResult};

use crate::cli::SimulateArgs;
use crate::error::CliError;
use crate::output::{print_text, run_description};
use crate::scenario_input::load_scenario;

pub fn run(args: &SimulateArgs) -> Result<ExitCode, CliError> {
    let scenario = load_scenario(&args.scenario)?;
    let config = trial_config(args, &scenario)?;
    let kind = super::robust::kind(args.controller);
    let options = match kind.closed_loop_options() {
        Some(base) => Some(super::robust::with_deadline(
            super::robust::apply(base, &args.robust)?,
            args.mpc_deadline_ms,
        )?),
        None if super::robust::any(&args.robust) || args.mpc_deadline_ms.is_some() => {
            let flag = super::robust::first_given(&args.robust).unwrap_or("--mpc-deadline-ms");
            return Err(CliError::InvalidInput(format!(
                "{flag} changes the closed loop: it needs --controller paper, closed-loop, \
                 oracle or oracle-sensed, not {}",
                kind.name()
            )));
        }
        None => None,
    };
    if let Some(o) = &options {
        super::robust::check_scenario(o, &scenario)?;
    }
    let mut out = OutputDir::create(&args.out)?;
    let plan = planner::plan(&scenario, &PlannerOptions::default())?;
    let result = match &options {
        Some(o) => run_closed_loop(&scenario, &plan, &config, o),
        None => run_controller(&scenario, &plan, &config, kind),
    }?;
    let files = write_sim_files(
        &result,
        &scenario,
        kind.name(),
        args.seed,
        &args.disturbances,
        &mut out,
    )?;
    out.commit(&run_description())?;
    print_text(&summary(&result, &files))?;
    if args.animate {
        let started = std::time::Instant::now();
        let files = super::animate::render(&args.out, &args.out, &AnimationOptions::default())?;
        print_text(&super::animate::summary(&files, started.elapsed()))?;
    }
    Ok(ExitCode::SUCCESS)
}

fn trial_config(
    args: &SimulateArgs,
    scenario: &tool_manip::scenario::Scenario,
) -> Result<TrialConfig, CliError> {
    let mut config = TrialConfig::new(scenario);
    config.seed = args.seed;
    if args.randomize {
        let r = randomized(scenario, args.seed);
        config.plant = r.config(&config.plant);
        config.plant_scenario = r.scenario;
        config.plant_scenario.validate().map_err(|e| {
            CliError::InvalidInput(format!(
                "--randomize --seed {}: {}",
                args.seed,
                out_of_range_message(args.seed, &e)
            ))
        })?;
    }
    config
        .plant_scenario
        .apply_overrides(&args.plant.plant_set)
        .map_err(|e| CliError::InvalidInput(format!("--plant-set: {e}")))?;
    for spec in &args.disturbances {
        let d =
            parse_disturbance(spec, scenario).map_err(|e| CliError::InvalidInput(e.to_string()))?;
        config.disturbances.push(d);
    }
    config.tactile_faults = FaultConfig {
        dropout_probability: args.tactile_dropout,
        nan_probability: args.tactile_nan,
        ..FaultConfig::default()
    };
    config.tactile_faults.validate().map_err(|e| {
        let flag = match e.field {
            "faults.dropout_probability" => "--tactile-dropout: ",
            "faults.nan_probability" => "--tactile-nan: ",
            _ => "",
        };
        CliError::InvalidInput(format!("{flag}{e}"))
    })?;
    config.duration_s = args.duration;
    // The plan will last knots × period; everything the run would trip over is checked now.
    let plan_duration_s = scenario.task.knots as f64 * scenario.task.knot_period_s;
    config.check(plan_duration_s).map_err(|e| match &e {
        TrialError::Invalid {
            what: "duration_s", ..
        } => CliError::InvalidInput(format!("--duration: {e}")),
        _ => e.into(),
    })?;
    Ok(config)
}

fn summary(result: &TrialResult, files: &SimFiles) -> String {
    let s = &result.summary;
    let mut out = String::new();
    let outcome = match (&s.failure, s.success) {
        (Some(f), _) => format!(
            "FAILED: {f} at t = {:.2} s",
            s.failure_time_s.unwrap_or(f64::NAN)
        ),
        (None, true) => "success".to_owned(),
        (None, false) => "FAILED: goal not reached".to_owned(),
    };
    let _ = writeln!(out, "outcome     {outcome}");
    let _ = writeln!(
        out,
        "object      θ_O = {:.2}° at t = {:.1} s (goal {:.2}°), θ_S = {:.2}°",
        s.final_theta_o_rad.to_degrees(),
        s.simulated_s,
        s.goal_theta_o_rad.to_degrees(),
        s.final_theta_s_rad.to_degrees()
    );
    let _ = writeln!(
        out,
        "estimator   RMS error {:.3}° over {} updates",
        s.estimator_rms_error_rad.to_degrees(),
        s.estimator_updates
    );
    let paths = [
        &files.csv,
        &files.json,
        &files.theta_o_svg,
        &files.theta_s_svg,
        &files.forces_svg,
        &files.timing_csv,
    ];
    for (i, path) in paths.iter().enumerate() {
        let _ = writeln!(
            out,
            "{:<11} {}",
            if i == 0 { "wrote" } else { "" },
            path.display()
        );
    }
    out
}
