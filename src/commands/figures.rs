//! `experiment figures`: the paper's Figs. 4-5 as SVG (and PNG with rsvg-convert).
//!
//! Each finished trial's plotted rows are appended to OUT.journal.jsonl; SIGINT/SIGTERM stop
//! the run (exit 130) keeping them, and `--resume` continues without redoing them.

use std::collections::BTreeMap;
use std::fmt::Write;
use std::process::ExitCode;
use std::sync::Mutex;

use tool_manip::experiments::{
    assemble_figures, figure4, figure5, read_journal, run_figure_jobs, FigureRow, FiguresConfig,
    Journal, JournalContents, JournalHeader, Shard,
};
use tool_manip::planner::{self, Plan, PlannerOptions};
use tool_manip::report::{svg_to_png, OutputDir};
use tool_manip::scenario::Scenario;
use tool_manip::simulation::TrialError;

use super::journaled::{self, earlier_journal, journal_path};
use crate::cli::FiguresArgs;
use crate::error::CliError;
use crate::output::{print_text, run_description};
use crate::progress::Progress;

const EXPERIMENT: &str = "figures";

pub fn run(args: &FiguresArgs) -> Result<ExitCode, CliError> {
    let scenario = Scenario::p0();
    let mut config = FiguresConfig {
        trials: args.trials as usize,
        base_seed: args.seed,
        d2_knock_n: [-1.0, -1.0],
    };
    config.validate(&scenario).map_err(invalid)?;
    let mut dir = OutputDir::create(&args.out)?;
    let path = journal_path(&args.out);
    let earlier = earlier_journal(&path, args.resume)?;
    let plan = planner::plan(&scenario, &PlannerOptions::default())?;
    config.d2_knock_n = match &earlier {
        // The journal's knocks: a resumed run must not depend on recalibrating.
        Some(h) => {
            serde_json::from_value::<FiguresConfig>(h.config.clone())
                .map_err(|e| CliError::InvalidInput(format!("{}: {e}", path.display())))?
                .d2_knock_n
        }
        None => super::experiment::d2_knocks(&scenario, &plan)?,
    };
    let header = JournalHeader::new(
        EXPERIMENT,
        serde_json::to_value(&config).map_err(|e| CliError::Other(e.to_string()))?,
        Shard::WHOLE.pair(),
    );
    let (journal, done) = match earlier {
        Some(_) => Journal::resume::<Vec<FigureRow>>(&path, &header)?,
        None => (Journal::create(&path, &header)?, BTreeMap::new()),
    };
    run_journaled(
        &scenario,
        &plan,
        &config,
        args.workers as usize,
        &journal,
        &done,
    )?;
    journaled::stage_journal(&mut dir, &path)?;
    let c: JournalContents<Vec<FigureRow>> = read_journal(&path)?;
    let results =
        assemble_figures(&config, &c.records).map_err(|e| CliError::Other(e.to_string()))?;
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
    journaled::remove_journal(&path)?;
    print_text(&out)?;
    Ok(ExitCode::SUCCESS)
}

fn invalid(e: TrialError) -> CliError {
    CliError::InvalidInput(format!("--seed/--trials: {e}"))
}

/// Runs the trials not yet `done`, journaling each; a failed trial or SIGINT/SIGTERM stops
/// the run, keeping the finished ones.
fn run_journaled(
    scenario: &Scenario,
    plan: &Plan,
    config: &FiguresConfig,
    workers: usize,
    journal: &Journal,
    done: &BTreeMap<usize, Vec<FigureRow>>,
) -> Result<(), CliError> {
    let total = config.job_count();
    let todo: Vec<usize> = (0..total).filter(|i| !done.contains_key(i)).collect();
    let stop = crate::interrupt::token();
    let state = Mutex::new((done.len(), Progress::new(total), None::<CliError>));
    run_figure_jobs(
        scenario,
        plan,
        config,
        &todo,
        workers,
        Some(&stop),
        &|i, rows| {
            let mut s = state.lock().unwrap_or_else(|p| p.into_inner());
            let appended = rows
                .map_err(|e| CliError::Other(format!("figure trial {i}: {e}")))
                .and_then(|rows| Ok(journal.append(i, &rows)?));
            match appended {
                Ok(()) => {
                    s.0 += 1;
                    let n = s.0;
                    s.1.show(n, "trials");
                }
                Err(e) => {
                    s.2.get_or_insert(e);
                    stop.stop();
                }
            }
        },
    );
    let (finished, mut bar, error) = state.into_inner().unwrap_or_else(|p| p.into_inner());
    if let Some(e) = error {
        eprintln!();
        return Err(e);
    }
    if stop.is_stopped() {
        eprintln!();
        return Err(journaled::interrupted(finished, total, journal.path()));
    }
    bar.finish("done");
    Ok(())
}
