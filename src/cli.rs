// The command-line definition (clap derive), and nothing else.
//
// build.rs `include!`s this file to render the man pages and shell completions from the very
// definition the binary parses, so it may use only std and clap, and it carries no inner
// (`//!`) doc comments, which `include!` rejects.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// Tactile tool manipulation: plan a robot pushing a box with a hand-held tool.
///
/// Exit status: 0 success; 1 a check failed or an output file could not be written; 2 invalid
/// input (bad flag, scenario file or --set, out-of-range value); 3 physically infeasible or the
/// solver failed.
#[derive(Debug, Parser)]
#[command(name = "tool-manip", version, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Plan one scenario (trajectory optimisation (5)) and write plan.csv, plan.json, plan.svg.
    Plan(PlanArgs),
    /// Plan every object × tool × floor of the catalogue and classify each outcome.
    ///
    /// Each combination starts from P0 with `object`, `tool` and `floor` set to the catalogue
    /// entries (the object brings its recommended goal), then applies the --set overrides in
    /// order (an explicit task.goal_theta_o_rad wins), then plans. Outcomes: planned; refused
    /// (an out-of-range value, or the start/goal screen names the physical reason); infeasible
    /// (Ipopt found it locally infeasible: the worst rows are named); failed (any other solver
    /// outcome). Unknown ids or keys stop the sweep before it starts (exit 2).
    Catalog(CatalogArgs),
    /// Check the planner's gradient, Jacobian and Hessian by finite differences and with
    /// Ipopt's own derivative checker.
    CheckDerivatives(CheckDerivativesArgs),
    /// Print a man page (roff) for the tool or one of its commands.
    Man(ManArgs),
    /// Print a shell completion script.
    Completions(CompletionsArgs),
}

/// Where the scenario comes from: a file or P0, then the overrides.
#[derive(Debug, Args)]
pub struct ScenarioArgs {
    /// Scenario TOML file; keys it omits take their P0 values (default: the canonical
    /// scenario P0 of MODEL.md §2.8).
    #[arg(long, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
    #[command(flatten)]
    pub overrides: OverrideArgs,
}

#[derive(Debug, Args)]
pub struct OverrideArgs {
    /// Override one scenario key, e.g. `--set floor.mu=0.9`, `--set object=O3`,
    /// `--set object.com_m=[0.04,0.07]`; the value is a TOML value. Repeatable, applied in
    /// order. Every key, its unit and P0 default: tool-manip/src/scenario/KEYS.md.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

#[derive(Debug, Args)]
pub struct PlanArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Directory for plan.csv, plan.json and plan.svg (created if missing).
    #[arg(long, value_name = "DIR", default_value = "out/plan")]
    pub out: PathBuf,
    /// Ipopt's print_level (0 silent ... 12 everything); Ipopt prints to stdout.
    #[arg(long, value_name = "N", default_value_t = 0,
          value_parser = clap::value_parser!(i32).range(0..=12))]
    pub print_level: i32,
}

#[derive(Debug, Args)]
pub struct CatalogArgs {
    /// Directory for catalog.csv and catalog.md (created if missing).
    #[arg(long, value_name = "DIR", default_value = "out/catalog")]
    pub out: PathBuf,
    #[command(flatten)]
    pub overrides: OverrideArgs,
    /// Objects to sweep, comma-separated catalogue ids (default: all, O1..O12).
    #[arg(long, value_name = "IDS", value_delimiter = ',')]
    pub objects: Vec<String>,
    /// Tools to sweep, comma-separated catalogue ids (default: all, T1..T4).
    #[arg(long, value_name = "IDS", value_delimiter = ',')]
    pub tools: Vec<String>,
    /// Floors to sweep, comma-separated catalogue ids (default: all, S1..S5).
    #[arg(long, value_name = "IDS", value_delimiter = ',')]
    pub floors: Vec<String>,
}

#[derive(Debug, Args)]
pub struct CheckDerivativesArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Random perturbations of the initial guess to check besides the guess itself
    /// (deterministic; angles ±0.05 rad, forces ±0.5 N).
    #[arg(long, value_name = "N", default_value_t = 3)]
    pub points: usize,
    /// Horizon (task.knots) of the copy of the scenario that Ipopt's derivative checker runs
    /// on. Its second-order test in Ipopt 3.11 grows faster than cubically with the problem
    /// size (measured: 20 knots 2.5 s, 40 knots 31 s; P0's 160 did not finish in 10 min),
    /// while every knot has the same rows. The finite-difference checks use the full horizon.
    #[arg(long, value_name = "N", default_value_t = 20,
          value_parser = clap::value_parser!(u32).range(2..))]
    pub ipopt_knots: u32,
}

#[derive(Debug, Args)]
pub struct ManArgs {
    /// The command whose page to print (default: the page of the whole tool).
    #[arg(value_enum, value_name = "COMMAND")]
    pub command: Option<ManPage>,
}

/// Commands that have their own man page (tool-manip-<command>(1)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ManPage {
    Plan,
    Catalog,
    CheckDerivatives,
    Man,
    Completions,
}

#[derive(Debug, Args)]
pub struct CompletionsArgs {
    /// The shell to complete for.
    #[arg(value_enum)]
    pub shell: Shell,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Shell {
    Bash,
    Zsh,
    Fish,
}
