//! `catalog`: plan every selected object × tool × floor and classify each outcome.
//!
//! Runs sequentially: Ipopt (Debian's MUMPS) is serialised by a process-wide lock anyway.
//! Each planned combination is appended to OUT.journal.jsonl as it finishes; SIGINT/SIGTERM
//! stop after the combination in progress (exit 130) and `--resume` continues; `--shard I/N`
//! plans the combinations whose index is I mod N, and `experiment merge` combines shards.

use std::collections::BTreeMap;
use std::fmt::Write;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use tool_manip::planner::{self, PlanError, PlannerOptions};
use tool_manip::report::{
    count_by, write_catalog_files, CatalogFiles, CatalogRow, OutcomeCounts, OutputDir,
};
use tool_manip::scenario::{catalog, Scenario, ScenarioError};

use tool_manip::experiments::{read_journal, Journal, JournalContents, JournalHeader};

use super::journaled::{self, earlier_journal, journal_path, JOURNAL};
use crate::cli::{CatalogArgs, MergeArgs};
use crate::error::CliError;
use crate::output::{print_text, run_description};
use crate::progress::Progress;
use crate::scenario_input::apply_overrides;

/// The experiment's name in journal headers.
pub const EXPERIMENT: &str = "catalog";

pub fn run(args: &CatalogArgs) -> Result<ExitCode, CliError> {
    let shard = journaled::shard(&args.journal.shard)?;
    let combinations = selected_combinations(args)?;
    // Keys and syntax of --set are the user's input: reject them once, up front. Their values
    // are checked per combination (a range may hold for one object and not another).
    apply_overrides(&mut Scenario::p0(), &args.overrides.set)?;
    refuse_swept_entries(&args.overrides.set)?;
    let mut out = OutputDir::create(&args.out)?;
    let path = journal_path(&args.out);
    let earlier = earlier_journal(&path, args.journal.resume)?;
    let config = serde_json::json!({
        "combinations": combinations,
        "overrides": args.overrides.set,
    });
    let header = JournalHeader::new(EXPERIMENT, config, shard.pair());
    let (journal, done) = match earlier {
        Some(_) => Journal::resume::<CatalogRow>(&path, &header)?,
        None => (Journal::create(&path, &header)?, BTreeMap::new()),
    };
    let started = Instant::now();
    let mine: Vec<usize> = (0..combinations.len())
        .filter(|&i| shard.contains(i))
        .collect();
    sweep(&combinations, &args.overrides.set, &mine, &journal, &done)?;
    journaled::stage_journal(&mut out, &path)?;
    let text = if shard.count() == 1 {
        let c: JournalContents<CatalogRow> = read_journal(&path)?;
        let rows: Vec<CatalogRow> = c.records.into_values().collect();
        let files = write_catalog_files(&rows, &mut out)?;
        summary(&rows, &files, started.elapsed())
    } else {
        format!(
            "shard {shard}: {} combinations; wrote {}/{JOURNAL}. Combine the shards with \
             `tool-manip experiment merge DIR... --out DIR`\n",
            mine.len(),
            args.out.display()
        )
    };
    out.commit(&run_description())?;
    journaled::remove_journal(&path)?;
    print_text(&text)?;
    Ok(ExitCode::SUCCESS)
}

/// `experiment merge` of catalogue shards: catalog.csv and catalog.md of all combinations.
pub fn merge(args: &MergeArgs, mut out: OutputDir) -> Result<ExitCode, CliError> {
    let (first, records) = journaled::read_shards::<CatalogRow>(&args.inputs)?;
    let total = first.config["combinations"].as_array().map_or(0, Vec::len);
    if let Some((&job, _)) = records.range(total..).next() {
        return Err(CliError::InvalidInput(format!(
            "an outcome for job {job}, but the catalogue has jobs 0..{total} only: a journal of \
             another run"
        )));
    }
    if let Some(missing) = (0..total).find(|i| !records.contains_key(i)) {
        return Err(CliError::InvalidInput(format!(
            "{} of {total} combinations have no outcome (the first is job {missing}): a shard \
             is missing or unfinished",
            total - records.len()
        )));
    }
    super::table2::write_merged_journal(&mut out, &first, &records)?;
    let rows: Vec<CatalogRow> = records.into_values().collect();
    let files = write_catalog_files(&rows, &mut out)?;
    out.commit(&run_description())?;
    let mut text = summary(&rows, &files, Duration::ZERO);
    text.push_str("(merged)\n");
    print_text(&text)?;
    Ok(ExitCode::SUCCESS)
}

/// Object, tool and floor ids of one combination.
type Combination = [&'static str; 3];

/// The cartesian product, object-major, of the selected (or all) catalogue ids.
fn selected_combinations(args: &CatalogArgs) -> Result<Vec<Combination>, CliError> {
    let objects = select(
        &args.objects,
        catalog::objects(),
        |o| &o.id,
        catalog::object,
    )?;
    let tools = select(&args.tools, catalog::tools(), |t| &t.id, catalog::tool)?;
    let floors = select(&args.floors, catalog::floors(), |s| &s.id, catalog::floor)?;
    let mut out = Vec::with_capacity(objects.len() * tools.len() * floors.len());
    for &o in &objects {
        for &t in &tools {
            out.extend(floors.iter().map(|&f| [o, t, f]));
        }
    }
    Ok(out)
}

/// Canonical ids of the requested entries (case-insensitive lookup), or all of them.
fn select<T: 'static>(
    requested: &[String],
    all: &'static [T],
    id_of: fn(&'static T) -> &'static String,
    lookup: fn(&str) -> Result<&'static T, ScenarioError>,
) -> Result<Vec<&'static str>, CliError> {
    if requested.is_empty() {
        return Ok(all.iter().map(|e| id_of(e).as_str()).collect());
    }
    requested
        .iter()
        .map(|id| Ok(id_of(lookup(id)?).as_str()))
        .collect()
}

/// Plans the combinations `mine` (indices) not yet `done` (resumed from the journal),
/// appending each row; stops between combinations on SIGINT/SIGTERM.
fn sweep(
    combinations: &[Combination],
    overrides: &[String],
    mine: &[usize],
    journal: &Journal,
    done: &BTreeMap<usize, CatalogRow>,
) -> Result<(), CliError> {
    let stop = crate::interrupt::token();
    let mut progress = Progress::new(mine.len());
    let todo = mine.iter().filter(|i| !done.contains_key(i));
    for (finished, &i) in (done.len()..).zip(todo) {
        if stop.is_stopped() {
            eprintln!();
            return Err(journaled::interrupted(finished, mine.len(), journal.path()));
        }
        progress.show(finished + 1, &combinations[i].join(" "));
        journal.append(i, &plan_combination(combinations[i], overrides))?;
    }
    progress.finish("done");
    Ok(())
}

/// `--set object=O3` (or tool=, floor=) would replace the swept entry in every row, which
/// would still carry the swept id: the sweep's axes are chosen with --objects, --tools and
/// --floors. Keys inside an entry (`object.mass_kg=…`) change every row's entry, as meant.
fn refuse_swept_entries(overrides: &[String]) -> Result<(), CliError> {
    for spec in overrides {
        let key = spec.split('=').next().unwrap_or_default().trim();
        if let Some(flag) = [
            ("object", "--objects"),
            ("tool", "--tools"),
            ("floor", "--floors"),
        ]
        .iter()
        .find_map(|&(axis, flag)| (key == axis).then_some(flag))
        {
            return Err(CliError::InvalidInput(format!(
                "--set {spec}: the catalogue sweeps `{key}`; choose its entries with {flag}"
            )));
        }
    }
    Ok(())
}

/// P0 with the catalogue entries (the object's recommended goal comes with it), then the
/// user's overrides (an explicit task.goal_theta_o_rad wins), then the planner.
fn plan_combination(ids: Combination, overrides: &[String]) -> CatalogRow {
    let started = Instant::now();
    let [object, tool, floor] = ids;
    let entries = [
        format!("object=\"{object}\""),
        format!("tool=\"{tool}\""),
        format!("floor=\"{floor}\""),
    ];
    let mut scenario = Scenario::p0();
    let built = entries
        .iter()
        .chain(overrides)
        .try_for_each(|spec| scenario.apply_override(spec));
    // A failed override leaves the scenario unchanged, so its goal is still the one in force.
    let result = match built {
        Ok(()) => planner::plan(&scenario, &PlannerOptions::default()),
        Err(e) => Err(PlanError::Scenario(e)),
    };
    CatalogRow::new(
        ids,
        scenario.task.goal_theta_o_rad,
        &result,
        started.elapsed(),
    )
}

fn summary(rows: &[CatalogRow], files: &CatalogFiles, elapsed: Duration) -> String {
    let counts = OutcomeCounts::of(rows);
    let mut out = format!("{} combinations: {counts}\n", counts.total());
    for (kind, groups) in [
        ("floor", count_by(rows, |r| &r.floor)),
        ("tool", count_by(rows, |r| &r.tool)),
    ] {
        for (id, c) in groups {
            let _ = writeln!(out, "  {kind:<5} {id:<4} {c}");
        }
    }
    let _ = writeln!(out, "total run time {:.1} s", elapsed.as_secs_f64());
    let _ = writeln!(
        out,
        "wrote {}\n      {}",
        files.csv.display(),
        files.markdown.display()
    );
    out
}
