//! `experiment figures`: the paper's Figs. 4-5 as SVG (and PNG with rsvg-convert).

use std::fmt::Write;
use std::process::ExitCode;
use std::sync::Mutex;

use tool_manip::experiments::{figure4, figure5, run_figure_trials};
use tool_manip::planner::{self, PlannerOptions};
use tool_manip::report::{svg_to_png, write_text_file};
use tool_manip::scenario::Scenario;

use crate::cli::FiguresArgs;
use crate::error::CliError;
use crate::output::print_text;
use crate::progress::Progress;

pub fn run(args: &FiguresArgs) -> Result<ExitCode, CliError> {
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
        let svg = write_text_file(&args.out, &format!("{name}.svg"), &fig.to_svg())?;
        let png = args.out.join(format!("{name}.png"));
        let png_note = if svg_to_png(&svg, &png)? {
            png.display().to_string()
        } else {
            "no PNG: rsvg-convert not installed".into()
        };
        let _ = writeln!(out, "wrote {} ({png_note})", svg.display());
    }
    print_text(&out)?;
    Ok(ExitCode::SUCCESS)
}
