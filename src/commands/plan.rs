//! `plan`: solve one scenario and write plan.csv, plan.json and plan.svg.

use std::fmt::Write;
use std::process::ExitCode;

use tool_manip::planner::{self, Plan, PlannerOptions};
use tool_manip::report::animation::AnimationOptions;
use tool_manip::report::{write_plan_files, OutputDir, PlanFiles};

use crate::cli::PlanArgs;
use crate::error::CliError;
use crate::output::{print_text, run_description};
use crate::scenario_input::load_scenario;

pub fn run(args: &PlanArgs) -> Result<ExitCode, CliError> {
    let scenario = load_scenario(&args.scenario)?;
    let mut out = OutputDir::create(&args.out)?;
    let options = PlannerOptions {
        print_level: args.print_level,
        ..PlannerOptions::default()
    };
    let plan = planner::plan(&scenario, &options)?;
    let files = write_plan_files(&plan, &scenario, &mut out)?;
    out.commit(&run_description())?;
    print_text(&summary(&plan, &files))?;
    if args.animate {
        let started = std::time::Instant::now();
        let files = super::animate::render(&args.out, &args.out, &AnimationOptions::default())?;
        print_text(&super::animate::summary(&files, started.elapsed()))?;
    }
    Ok(ExitCode::SUCCESS)
}

/// What a person checks first: did it solve, J and its parts, effort, and how exact.
fn summary(plan: &Plan, files: &PlanFiles) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "status      {}", plan.status);
    let _ = writeln!(
        out,
        "objective   J = {:.9} (tracking {:.9} + force {:.9})",
        plan.objective, plan.tracking_cost, plan.force_cost
    );
    let _ = writeln!(
        out,
        "solve       {} iterations in {:.1} ms, {} knots",
        plan.iterations,
        plan.solve_time_s * 1e3,
        plan.knots.len()
    );
    let _ = writeln!(
        out,
        "residuals   max |equality| {:.2e}, max inequality/bound violation {:.2e}",
        plan.max_equality_residual, plan.max_inequality_violation
    );
    for (label, path) in [("wrote", &files.csv), ("", &files.json), ("", &files.svg)] {
        let _ = writeln!(out, "{label:<11} {}", path.display());
    }
    out
}
