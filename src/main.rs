//! `tool-manip`: the command-line front end of the tactile tool-manipulation planner.
//!
//! `plan` one scenario, sweep the `catalog`, `check-derivatives` of the NLP, and print the
//! `man` pages or shell `completions` (rendered by build.rs from [`cli`]).

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

/// The clap definition, shared with build.rs (which `include!`s it for the man pages).
mod cli;
mod commands;
mod error;
mod interrupt;
mod output;
mod progress;
mod scenario_input;

fn main() -> ExitCode {
    // clap prints usage errors itself and exits 2, the status of every other invalid input.
    let cli = cli::Cli::parse();
    match commands::run(&cli.command) {
        Ok(code) => code,
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "tool-manip: error: {e}");
            e.exit_code()
        }
    }
}
