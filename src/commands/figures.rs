//! `experiment figures`: the paper's Figs. 4-5 as SVG (and PNG with rsvg-convert).

use std::fmt::Write;
use std::process::ExitCode;
use std::sync::Mutex;

use tool_manip::experiments::{figure4, figure5, run_figure_trials, trial_seeds};
use tool_manip::planner::{self, PlannerOptions};
use tool_manip::report::{svg_to_png, OutputDir};
use tool_manip::scenario::Scenario;

use crate::cli::FiguresArgs;
use crate::error::CliError;
use crate::output::{print_text, run_description};
use crate::progress::Progress;

pub fn run(args: &FiguresArgs) -> Result<ExitCode, CliError> {
    trial_seeds(args.seed, args.trials as usize)
        .map_err(|e| CliError::InvalidInput(format!("--seed/--trials: {e}")))?;
    let mut dir = OutputDir::create(&args.out)?;
    let scenario = Scenario::p0();
    let plan = planner::plan(&scenario, &PlannerOptions::default())?;
    let d2 = super::experiment::d2_knocks(&scenario, &plan)?;
    let trials = args.trials as usize;
    let bar = Mutex::new(Progress::new(3 * trials));
    let results = run_figure_trials(
        &scenario,
        &plan,
        trials,
        args.seed,
        d2,
        args.workers,
        &|done, _| {
            bar.lock()
                .unwrap_or_else(|p| p.into_inner())
                .show(done, "trials");
        },
    )
    .map_err(|e| CliError::Other(e.to_string()))?;
    bar.lock().unwrap_or_else(|p| p.into_inner()).finish("done");
    let mut out = String::new();
    for (name, fig) in [("fig4", figure4(&results)), ("fig5", figure5(&results))] {
        let (svg, png) = (format!("{name}.svg"), format!("{name}.png"));
        let svg_path = dir.write(&svg, fig.to_svg().as_bytes())?;
        let png_note = if svg_to_png(&dir.staging_path(&svg), &dir.staging_path(&png))? {
            dir.adopt(&png)?.display().to_string()
        } else {
            "no PNG: rsvg-convert not installed".into()
        };
        let _ = writeln!(out, "wrote {} ({png_note})", svg_path.display());
    }
    dir.commit(&run_description())?;
    print_text(&out)?;
    Ok(ExitCode::SUCCESS)
}
