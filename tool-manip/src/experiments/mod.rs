//! The paper's experiments in simulation: Table II and Figs. 4-5.

mod calibration;
mod figures;
mod interval;
mod journal;
mod parallel;
mod shard;
mod table2;
mod trial;

pub use calibration::{
    calibrate_knock, knock_spec, KnockCalibration, SweepRow, IRREVERSIBLE_SLIP_RAD,
    KNOCK_DURATION_S,
};
pub use figures::{
    assemble_figures, figure4, figure5, run_figure_jobs, run_figure_trials, FigureRow,
    FigureTrials, FiguresConfig,
};
pub use interval::wilson_95;
pub use journal::{read_journal, Journal, JournalContents, JournalError, JournalHeader};
pub use parallel::parallel_map;
pub use shard::{Shard, ShardError, MAX_SHARDS};
pub use table2::{
    assemble_table2, cells, d2_knock_trial, object_push_spec, run_table2, run_table2_jobs,
    table2_job_label, table2_markdown, trial_config, Cell, CellResult, Table2, Table2Config,
    Table2Controller, Table2Error, Table2Header, TrialOutcome, CELL_NAMES, D2_OBJECT_PUSH_N,
};
pub use trial::{
    check_closed_loop, run_closed_loop, run_controller, trial_seeds, ControllerKind,
    CLOSED_LOOP_RATE_HZ, MAX_MPC_HORIZON_KNOTS,
};
