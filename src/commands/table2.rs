//! `experiment table2` as a journal, and `experiment merge` of sharded runs.
//!
//! Every finished trial is appended to OUT.journal.jsonl (fsync'd) as it completes. SIGINT or
//! SIGTERM stops the run with exit 130 and keeps the journal; `--resume` continues it. When
//! all of the shard's trials are done, OUT is written whole (table2.json and table2.md for an
//! unsharded run, journal.jsonl always) and the journal beside it is removed. A merge of the
//! shards' journals builds the table with the same function as a single run, so the files are
//! byte-identical.

use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::Path;
use std::process::ExitCode;
use std::sync::Mutex;

use tool_manip::experiments::{
    assemble_table2, read_journal, run_table2_jobs, table2_job_label, table2_markdown,
    ControllerKind, Journal, JournalContents, JournalHeader, Shard, Table2, Table2Config,
    Table2Controller, Table2Error, Table2Header, TrialOutcome, CELL_NAMES,
};
use tool_manip::planner::{self, PlannerOptions};
use tool_manip::report::OutputDir;
use tool_manip::scenario::Scenario;

use super::journaled::{self, earlier_journal, journal_path, JOURNAL};
use crate::cli::{MergeArgs, Table2Args};
use crate::error::CliError;
use crate::output::{print_text, run_description};
use crate::progress::Progress;

/// The experiment's name in journal headers.
const EXPERIMENT: &str = "table2";
impl From<Table2Error> for CliError {
    fn from(e: Table2Error) -> Self {
        CliError::InvalidInput(e.to_string())
    }
}

pub fn run(args: &Table2Args) -> Result<ExitCode, CliError> {
    let shard = journaled::shard(&args.journal.shard)?;
    let mut config = config(args)?;
    let out = OutputDir::create(&args.out)?;
    let path = journal_path(&args.out);
    let earlier = earlier_journal(&path, args.journal.resume)?
        .map(|h| header_of(&h, &path))
        .transpose()?;
    config.validate()?;
    let plan = planner::plan(&config.scenario, &PlannerOptions::default())?;
    config.d2_knock_n = match (args.d2_knock_n, &earlier) {
        (Some(f), _) => [f, f],
        // The journal's knocks: a resumed run must not depend on recalibrating.
        (None, Some(h)) => h.d2_knock_n,
        (None, None) => super::experiment::d2_knocks(&config.scenario, &plan)?,
    };
    config.validate()?;
    let header = config.header();
    let journal_header = JournalHeader::new(EXPERIMENT, to_value(&header)?, shard.pair());
    let (journal, done) = match earlier {
        Some(_) => Journal::resume::<TrialOutcome>(&path, &journal_header)?,
        None => (Journal::create(&path, &journal_header)?, BTreeMap::new()),
    };
    let mine: Vec<usize> = (0..header.job_count())
        .filter(|&j| shard.contains(j))
        .collect();
    let todo: Vec<usize> = mine
        .iter()
        .copied()
        .filter(|j| !done.contains_key(j))
        .collect();
    run_journaled(&config, &plan, &header, &journal, &todo, mine.len())?;
    let table = finish(out, &path, &header, shard)?;
    print_text(&summary(table.as_ref(), &args.out, shard, mine.len()))?;
    Ok(ExitCode::SUCCESS)
}

/// `--d2-knock-n`: non-zero, at most the largest pulse in size, and in 0.01 N steps (the
/// rows' disturbance spec writes it to 0.01 N; a finer value would be rounded silently).
fn check_knock_n(force_n: f64) -> Result<(), CliError> {
    use tool_manip::simulation::MAX_PULSE_N;
    let hundredths = force_n * 100.0;
    let ok = force_n.is_finite()
        && force_n != 0.0
        && force_n.abs() <= MAX_PULSE_N
        && (hundredths - hundredths.round()).abs() < 1e-6;
    if ok {
        return Ok(());
    }
    Err(CliError::InvalidInput(format!(
        "--d2-knock-n {force_n}: must be non-zero, at most {MAX_PULSE_N} N in size and a \
         multiple of 0.01 N"
    )))
}

/// The configuration of the flags (the Disturbance 2 knocks still to be set).
fn config(args: &Table2Args) -> Result<Table2Config, CliError> {
    let controllers = table2_controllers(args)?;
    let cells = table2_cells(args)?;
    let scenario = Scenario::p0();
    for o in controllers.iter().filter_map(|c| c.closed_loop.as_ref()) {
        super::robust::check_scenario(o, &scenario)?;
    }
    let d2 = match args.d2_knock_n {
        Some(f) => {
            check_knock_n(f)?;
            [f, f]
        }
        // A stand-in inside the limits until the calibration has run.
        None => [-1.0, -1.0],
    };
    Ok(Table2Config {
        scenario,
        trials: args.trials as usize,
        base_seed: args.seed,
        d2_knock_n: d2,
        workers: args.workers as usize,
        controllers,
        cells,
        plant_set: args.plant.plant_set.clone(),
    })
}

fn header_of(h: &JournalHeader, path: &Path) -> Result<Table2Header, CliError> {
    if h.experiment != EXPERIMENT {
        return Err(CliError::InvalidInput(format!(
            "{} is a journal of `{}`, not of {EXPERIMENT}",
            path.display(),
            h.experiment
        )));
    }
    serde_json::from_value(h.config.clone()).map_err(|e| {
        CliError::InvalidInput(format!("{}: not a Table II header: {e}", path.display()))
    })
}

fn to_value(h: &Table2Header) -> Result<serde_json::Value, CliError> {
    serde_json::to_value(h).map_err(|e| CliError::Other(e.to_string()))
}

/// Runs `todo`, appending each outcome to the journal; stops on SIGINT/SIGTERM (exit 130) or
/// when the journal cannot be written (exit 1), keeping every finished trial.
fn run_journaled(
    config: &Table2Config,
    plan: &tool_manip::planner::Plan,
    header: &Table2Header,
    journal: &Journal,
    todo: &[usize],
    shard_jobs: usize,
) -> Result<(), CliError> {
    let stop = crate::interrupt::token();
    let already = shard_jobs - todo.len();
    let finished = Mutex::new(already);
    let bar = Mutex::new(Progress::new(shard_jobs));
    let write_error = Mutex::new(None);
    if already > 0 {
        lock(&bar).show(already, &format!("resumed: {already} trials already done"));
    }
    run_table2_jobs(config, plan, todo, Some(&stop), &|i, outcome| {
        if let Err(e) = journal.append(i, outcome) {
            *lock(&write_error) = Some(e);
            stop.stop();
            return;
        }
        let mut n = lock(&finished);
        *n += 1;
        lock(&bar).show(*n, &table2_job_label(header, i));
    });
    let done = *lock(&finished);
    if let Some(e) = lock(&write_error).take() {
        eprintln!();
        return Err(CliError::Other(e.to_string()));
    }
    if stop.is_stopped() {
        eprintln!();
        return Err(journaled::interrupted(done, shard_jobs, journal.path()));
    }
    lock(&bar).finish("done");
    Ok(())
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// Writes the output directory whole: the journal, and for an unsharded run the table (which
/// it returns); then removes the journal beside it.
fn finish(
    mut out: OutputDir,
    path: &Path,
    header: &Table2Header,
    shard: Shard,
) -> Result<Option<Table2>, CliError> {
    journaled::stage_journal(&mut out, path)?;
    let table = if shard.count() == 1 {
        let c: JournalContents<TrialOutcome> = read_journal(path)?;
        let table = assemble_table2(header, &c.records)?;
        write_table(&mut out, &table)?;
        Some(table)
    } else {
        None
    };
    out.commit(&run_description())?;
    journaled::remove_journal(path)?;
    Ok(table)
}

fn write_table(out: &mut OutputDir, table: &Table2) -> Result<(), CliError> {
    let mut json =
        serde_json::to_string_pretty(table).map_err(|e| CliError::Other(e.to_string()))?;
    json.push('\n');
    out.write("table2.json", json.as_bytes())?;
    out.write("table2.md", table2_markdown(table).as_bytes())?;
    Ok(())
}

fn summary(table: Option<&Table2>, out: &Path, shard: Shard, jobs: usize) -> String {
    match table {
        Some(t) => {
            let mut text = table2_markdown(t);
            let _ = writeln!(
                text,
                "\nwrote {0}/table2.json, {0}/table2.md, {0}/{JOURNAL}",
                out.display()
            );
            text
        }
        None => format!(
            "shard {shard}: {jobs} trials; wrote {}/{JOURNAL}. Combine the shards with \
             `tool-manip experiment merge DIR... --out DIR`\n",
            out.display()
        ),
    }
}

/// `experiment merge`: the shards' journals as one table (Table II, or the catalogue).
pub fn merge(args: &MergeArgs) -> Result<ExitCode, CliError> {
    let out = OutputDir::create(&args.out)?;
    let (first, _) = journaled::read_shards::<serde_json::Value>(&args.inputs[..1])?;
    if first.experiment == super::catalog::EXPERIMENT {
        return super::catalog::merge(args, out);
    }
    let (first, records) = journaled::read_shards::<TrialOutcome>(&args.inputs)?;
    let header = header_of(&first, &args.inputs[0])?;
    let table = assemble_table2(&header, &records)?;
    let mut out = out;
    write_merged_journal(&mut out, &first, &records)?;
    write_table(&mut out, &table)?;
    out.commit(&run_description())?;
    print_text(&summary(
        Some(&table),
        &args.out,
        Shard::WHOLE,
        records.len(),
    ))?;
    Ok(ExitCode::SUCCESS)
}

/// The shards' records as one unsharded journal, in job order.
pub fn write_merged_journal<R: serde::Serialize>(
    out: &mut OutputDir,
    first: &JournalHeader,
    records: &BTreeMap<usize, R>,
) -> Result<(), CliError> {
    let merged = JournalHeader::new(&first.experiment, first.config.clone(), Shard::WHOLE.pair());
    let journal = Journal::create(&out.staging_path(JOURNAL), &merged)?;
    for (job, record) in records {
        journal.append(*job, record)?;
    }
    drop(journal);
    out.adopt(JOURNAL)?;
    Ok(())
}

/// The columns of `--controllers`; the robustification flags change the closed-loop column
/// only.
fn table2_controllers(args: &Table2Args) -> Result<Vec<Table2Controller>, CliError> {
    let kinds: Vec<ControllerKind> = if args.controllers.is_empty() {
        vec![
            ControllerKind::OpenLoop,
            ControllerKind::Paper,
            ControllerKind::ClosedLoop,
        ]
    } else {
        args.controllers
            .iter()
            .map(|&c| super::robust::kind(c))
            .collect()
    };
    let robust = kinds.contains(&ControllerKind::ClosedLoop);
    if let (Some(flag), false) = (super::robust::first_given(&args.robust), robust) {
        return Err(CliError::InvalidInput(format!(
            "{flag} changes the closed-loop column: add closed-loop to --controllers"
        )));
    }
    let mut out = Vec::new();
    for kind in kinds {
        let mut c = Table2Controller::of(kind);
        if kind == ControllerKind::ClosedLoop {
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

/// The rows of `--cells` (default: all of them), as indices into `cells`.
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
