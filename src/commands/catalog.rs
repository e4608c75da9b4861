//! `catalog`: plan every selected object × tool × floor and classify each outcome.
//!
//! Runs sequentially: Ipopt (Debian's MUMPS) is serialised by a process-wide lock anyway.

use std::fmt::Write;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use tool_manip::planner::{self, PlanError, PlannerOptions};
use tool_manip::report::{
    count_by, write_catalog_files, CatalogFiles, CatalogRow, OutcomeCounts, OutputDir,
};
use tool_manip::scenario::{catalog, Scenario, ScenarioError};

use crate::cli::CatalogArgs;
use crate::error::CliError;
use crate::output::{print_text, run_description};
use crate::progress::Progress;
use crate::scenario_input::apply_overrides;

pub fn run(args: &CatalogArgs) -> Result<ExitCode, CliError> {
    let combinations = selected_combinations(args)?;
    // Keys and syntax of --set are the user's input: reject them once, up front. Their values
    // are checked per combination (a range may hold for one object and not another).
    apply_overrides(&mut Scenario::p0(), &args.overrides.set)?;
    let mut out = OutputDir::create(&args.out)?;
    let started = Instant::now();
    let rows = sweep(&combinations, &args.overrides.set);
    let files = write_catalog_files(&rows, &mut out)?;
    out.commit(&run_description())?;
    print_text(&summary(&rows, &files, started.elapsed()))?;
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

fn sweep(combinations: &[Combination], overrides: &[String]) -> Vec<CatalogRow> {
    let mut progress = Progress::new(combinations.len());
    let rows = combinations
        .iter()
        .enumerate()
        .map(|(i, ids)| {
            progress.show(i + 1, &ids.join(" "));
            plan_combination(*ids, overrides)
        })
        .collect();
    progress.finish("done");
    rows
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
