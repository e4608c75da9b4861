//! One module per subcommand; each `run` returns the exit status or a [`CliError`].

mod animate;
mod catalog;
mod check_derivatives;
mod docs;
mod experiment;
mod figures;
mod journaled;
mod plan;
mod robust;
mod simulate;
mod table2;

use std::process::ExitCode;

use crate::cli::Command;
use crate::error::CliError;

pub fn run(command: &Command) -> Result<ExitCode, CliError> {
    match command {
        Command::Plan(args) => plan::run(args),
        Command::Catalog(args) => catalog::run(args),
        Command::CheckDerivatives(args) => check_derivatives::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Experiment(args) => experiment::run(args),
        Command::Animate(args) => animate::run(args),
        Command::Man(args) => docs::man(args),
        Command::Completions(args) => docs::completions(args),
    }
}
