//! Output files of the command-line tool, kept in the library so that later commands (MPC and
//! simulation runs, the Fig. 4/5 plots) write the same formats.
//!
//! * [`svg`] with [`ticks`]: a small hand-written line-plot builder (stacked panels, nice axes);
//! * [`plan_files`] and [`plan_plot`]: `plan.csv`, `plan.json` and `plan.svg` of one [`Plan`];
//! * [`catalog_outcome`] and [`catalog_files`]: the classified catalogue sweep and its
//!   `catalog.csv` / `catalog.md`;
//! * [`sim_files`]: `sim.csv`, `summary.json` and the plots of one simulated trial;
//! * [`output_dir`]: every command's output directory, staged and renamed into place whole.
//! * [`animation`]: the animated replay (GIF and HTML) of a plan or a trial.
//!
//! [`Plan`]: crate::planner::Plan

pub mod animation;
pub mod catalog_files;
pub mod catalog_outcome;
pub mod output_dir;
pub mod plan_files;
pub mod plan_plot;
pub mod png;
pub mod sim_files;
pub mod svg;
pub mod ticks;

pub use catalog_files::{
    catalog_csv, catalog_markdown, write_catalog_files, CatalogFiles, CATALOG_CSV_HEADER,
};
pub use catalog_outcome::{count_by, CatalogRow, Outcome, OutcomeCounts};
pub use output_dir::{OutputDir, OutputError, MANIFEST};
pub use plan_files::{plan_csv, plan_json, write_plan_files, PlanFiles, PLAN_CSV_HEADER};
pub use plan_plot::plan_figure;
pub use png::svg_to_png;
pub use sim_files::{
    sim_csv, timing_csv, write_sim_files, SimFiles, SIM_CSV_HEADER, TIMING_CSV_HEADER,
};
pub use svg::{Figure, Panel, Series};
pub use ticks::Axis;
