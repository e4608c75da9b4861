//! The paper's experiments in simulation: Table II and Figs. 4-5.

mod calibration;
mod figures;
mod interval;
mod parallel;
mod table2;
mod trial;

pub use calibration::{
    calibrate_knock, knock_spec, KnockCalibration, SweepRow, IRREVERSIBLE_SLIP_RAD,
};
pub use figures::{figure4, figure5, run_figure_trials, FigureTrials};
pub use interval::wilson_95;
pub use parallel::parallel_map;
pub use table2::{
    cells, d2_knock_trial, run_table2, table2_markdown, trial_config, Cell, CellResult, Table2,
    Table2Config, Table2Controller, TrialOutcome, CELL_NAMES,
};
pub use trial::{run_closed_loop, run_controller, ControllerKind};
