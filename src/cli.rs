// The command-line definition (clap derive), and nothing else.
//
// build.rs `include!`s this file to render the man pages and shell completions from the very
// definition the binary parses, so it may use only std and clap, and it carries no inner
// (`//!`) doc comments, which `include!` rejects.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// Tactile tool manipulation: plan a robot pushing a box with a hand-held tool.
///
/// Exit status:
///   0    success (a simulated trial that fails is a finished run: its outcome is in the output)
///   1    a check failed (check-derivatives), or an output file or journal could not be written
///   2    invalid input, found before any work starts: a bad flag, scenario file, --set,
///        disturbance, --shard or --out, an out-of-range value, a journal of other flags
///   3    physically infeasible, or a solver failed (the planner's, or the plant's mid-run)
///   130  stopped by SIGINT or SIGTERM; experiment table2/figures and catalog keep every
///        finished trial in their journal: rerun the same command with --resume
///
/// Every command writes its --out directory whole or not at all: the files are staged in a
/// hidden directory beside it and renamed into place with a manifest.json naming the run.
#[derive(Debug, Parser)]
#[command(
    name = "tool-manip",
    version,
    propagate_version = true,
    verbatim_doc_comment
)]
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
    /// Plan the scenario, then run it in the simulated manipulator (quasi-static plant,
    /// encoders, GelSlim, tactile estimator) and write sim.csv, summary.json and plots.
    ///
    /// Disturbances (repeatable, combinable): `slip:10deg` (initial in-grasp rotation, also
    /// `rad`); `push:object:t=40:F=1.5[:T=0.5][:dir=0][:at=X,Y]` (a sin² force pulse of peak
    /// F newtons over T seconds on the object at (X, Y) in its frame, default the COM, along
    /// the world direction dir in degrees, 0 = +x = restoring); `knock:tool:t=40:F=-1.0[:T=0.5]
    /// [:at=D]` (the same on the tool, D metres behind the tip, default 0.05, along the tip
    /// face). A trial that fails (contact lost, object fallen, pivot slipped) still exits 0:
    /// the outcome is in summary.json.
    Simulate(SimulateArgs),
    /// Run the paper's experiments in simulation (Table II; Figs. 4-5).
    Experiment(ExperimentArgs),
    /// Render an animated replay of a plan or a simulated trial: animation.gif and a
    /// self-contained animation.html (play/pause, speed, time slider; `#t=SECONDS` in the URL
    /// opens it paused at that time).
    ///
    /// DIR holds sim.csv + summary.json (from `simulate`) or plan.csv + plan.json (from
    /// `plan`). The scene is drawn to scale in the world frame: floor, the true box, the
    /// estimator's box (blue outline) with the 95 % band of its corner B (light blue arc), the
    /// plan's pose (grey), tool and gripper fingers, contact points A, B, C with force arrows
    /// (green stick, orange slip), disturbance forces (purple), a clock, the trial's events and
    /// a θ_S timeline. A bad directory, a truncated CSV or a NaN where a value is needed is
    /// invalid input (exit 2), named by file and line, and nothing is written.
    Animate(AnimateArgs),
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
    /// Also write animation.gif and animation.html of the plan into the output directory,
    /// with the defaults of `animate`.
    #[arg(long)]
    pub animate: bool,
}

#[derive(Debug, Args)]
pub struct CatalogArgs {
    /// Directory for catalog.csv, catalog.md and journal.jsonl (while running, the journal
    /// is DIR.journal.jsonl beside it).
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
    #[command(flatten)]
    pub journal: JournalArgs,
}

#[derive(Debug, Args)]
pub struct CheckDerivativesArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Random perturbations of the initial guess to check besides the guess itself
    /// (deterministic; angles ±0.05 rad, forces ±0.5 N).
    #[arg(long, allow_negative_numbers = true, value_name = "N", default_value_t = 3,
          value_parser = clap::value_parser!(u32).range(0..=100))]
    pub points: u32,
    /// Horizon (task.knots) of the copy of the scenario that Ipopt's derivative checker runs
    /// on. Its second-order test in Ipopt 3.11 grows faster than cubically with the problem
    /// size (measured: 20 knots 2.5 s, 40 knots 31 s; P0's 160 did not finish in 10 min),
    /// while every knot has the same rows, so at most 60. The finite-difference checks use
    /// the full horizon.
    #[arg(long, allow_negative_numbers = true, value_name = "N", default_value_t = 20,
          value_parser = clap::value_parser!(u32).range(2..=60))]
    pub ipopt_knots: u32,
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// The controller that drives the gripper.
    #[arg(long, value_enum, default_value = "open-loop")]
    pub controller: Controller,
    /// A disturbance spec (see above); repeatable.
    #[arg(long = "disturbance", value_name = "SPEC")]
    pub disturbances: Vec<String>,
    /// Seed of the sensor noise and faults (and of --randomize).
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "S",
        default_value_t = 0
    )]
    pub seed: u64,
    /// Scale μ_A, μ_B, m_O, m_T and the grip force by ±10 % from the seed (MODEL.md §3.6);
    /// the controller keeps the nominal scenario.
    #[arg(long)]
    pub randomize: bool,
    #[command(flatten)]
    pub plant: PlantSetArgs,
    /// Probability that a GelSlim sample is missing.
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "P",
        default_value_t = 0.0
    )]
    pub tactile_dropout: f64,
    /// Probability that a GelSlim sample is NaN.
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "P",
        default_value_t = 0.0
    )]
    pub tactile_nan: f64,
    /// Simulated time in seconds (default: the plan's duration).
    #[arg(long, allow_negative_numbers = true, value_name = "SECONDS")]
    pub duration: Option<f64>,
    /// A wall-clock budget of each MPC solve in ms, for real-time use (default: none).
    /// Without it the budget is simulated (60 iterations a warm step, 200 the first), so the
    /// outcome is the same on any machine; with it, a late solve falls back to the previous
    /// solution and the outcome depends on the machine's speed and load.
    #[arg(long, allow_negative_numbers = true, value_name = "MS")]
    pub mpc_deadline_ms: Option<u64>,
    #[command(flatten)]
    pub robust: RobustArgs,
    /// Directory for sim.csv, summary.json, theta_o.svg, theta_s.svg, forces.svg and
    /// timing.csv (the wall time of each controller solve, the one machine-dependent file).
    #[arg(long, value_name = "DIR", default_value = "out/sim")]
    pub out: PathBuf,
    /// Also write animation.gif and animation.html into the output directory, with the
    /// defaults of `animate` (run `animate` for other settings).
    #[arg(long)]
    pub animate: bool,
}

/// Controllers available to `simulate`.
// The variant names are the CLI's values (open-loop, paper, closed-loop).
#[allow(clippy::enum_variant_names)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Controller {
    /// Replay the offline plan through the stiffness controller (the paper's open loop).
    OpenLoop,
    /// The paper's closed loop, unchanged: tactile estimator + MPC (9) at N = 160,
    /// re-planning every 0.5 s.
    Paper,
    /// This project's closed loop (the default): the paper's, with the MPC's grasp moment
    /// bounded by ½ m_max (0.0445 N·m for P0) before the balance angle and by 0.002 N·m
    /// past it; a re-plan at the next plant step when the GelSlim's θ_S moves 0.6°; the
    /// estimator's θ_S the median of 0.25 s of GelSlim readings; the scenario's box and
    /// pivot planned with until the estimate has pinned them; and the object's mass estimated
    /// from the force that holds it (the offline plan unchanged).
    /// docs/table2.md has what it wins and loses; the --mpc-*, --transient-*, --estimator-*
    /// and --geometry-trust-mm flags change it further.
    ClosedLoop,
    /// A diagnostic, not a controller: `closed-loop` fed the plant's true state (no sensor
    /// noise, no estimator), re-planning the moment that state moves: what perfect, instant
    /// sensing buys this MPC.
    Oracle,
    /// The oracle with the sensors' latency and noise: the true θ_O, pivot, size, contact
    /// point and mass of the newest plant step at least the GelSlim's latency old (the
    /// previous one); θ_S and θ_G as sensed. What a perfect estimator behind these sensors
    /// buys this MPC.
    OracleSensed,
}

/// Closed-loop robustifications (MODEL.md §4 items 4 and 10), not in the paper. With
/// `simulate` they change the closed-loop controller chosen by --controller; with
/// `experiment table2` they change the closed-loop column only (never the paper's).
#[derive(Debug, Args, Default)]
pub struct RobustArgs {
    /// MPC re-planning rate in Hz (paper: 2). The knot spacing and the rate bounds per knot
    /// follow it; the horizon keeps --mpc-horizon-knots knots; a wall-clock budget set with
    /// --mpc-deadline-ms is capped at 0.8 of the period (the first, cold solve gets 0.4 s).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub mpc_rate_hz: Option<f64>,
    /// Tactile estimator rate in Hz (paper and default: 2).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub estimator_rate_hz: Option<f64>,
    /// MPC horizon N in knots (default 160).
    #[arg(long, allow_negative_numbers = true, value_name = "N")]
    pub mpc_horizon_knots: Option<usize>,
    /// Friction margin Δμ at B: the MPC plans |f_t| ≤ (μ_B − Δμ) f_n (default 0).
    #[arg(long, value_name = "DMU", allow_negative_numbers = true)]
    pub mpc_friction_margin: Option<f64>,
    /// Grasp moment bound of the MPC's rows, |m_G| ≤ this (N·m; default: the scenario's
    /// grasp.moment_max_nm, 0 for P0). The offline plan is not changed.
    #[arg(long, value_name = "NM", allow_negative_numbers = true)]
    pub mpc_moment_max_nm: Option<f64>,
    /// With a grasp moment bound: the bound of the knots past the balance angle (the
    /// restoring phase), |m_G| ≤ this (N·m, > 0; default: the same bound everywhere).
    #[arg(long, value_name = "NM", allow_negative_numbers = true)]
    pub mpc_restoring_moment_max_nm: Option<f64>,
    /// Gate MPC updates on a tactile transient: a θ_S change above DEG degrees within
    /// --transient-window-s holds the last command until θ_S has settled (0 = gate off).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub transient_gate_deg: Option<f64>,
    /// The span over which the θ_S change is measured (s, default 0.2).
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub transient_window_s: Option<f64>,
    /// How long θ_S must be quiet before the MPC updates again (s, default 0.3).
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub transient_settle_s: Option<f64>,
    /// After a transient, wait for the next regular MPC period instead of re-planning as soon
    /// as θ_S has settled.
    #[arg(long)]
    pub transient_no_replan: bool,
    /// After a transient, the first --transient-slow-steps MPC steps move at most this
    /// fraction of the rate bounds in their first knot (0 < f ≤ 1, default 1).
    #[arg(long, value_name = "F", allow_negative_numbers = true)]
    pub transient_slow_scale: Option<f64>,
    /// How many MPC steps after a transient are slowed (default 0).
    #[arg(long, allow_negative_numbers = true, value_name = "N")]
    pub transient_slow_steps: Option<usize>,
    /// While gated, press the held gripper pose this many millimetres along the tool axis
    /// towards the tip (0 ≤ mm ≤ 20, default 0 = just hold).
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub transient_press_mm: Option<f64>,
    /// Re-plan at once (at the next 20 Hz plant step, with a fresh estimate) when the
    /// GelSlim's θ_S, the median of its last 0.1 s, has moved more than DEG degrees since
    /// the last MPC solve (`closed-loop`'s default: 0.6; 0 = off).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub slip_trigger_deg: Option<f64>,
    /// Least time between an MPC solve and a triggered re-plan (s, 0.05-0.5, default 0.1).
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub slip_trigger_interval_s: Option<f64>,
    /// A triggered re-plan uses the latest periodic estimate instead of running the
    /// estimator first.
    #[arg(long)]
    pub slip_trigger_no_estimate: bool,
    /// Also trigger when the encoders show the gripper moved more than MM millimetres over
    /// 0.1 s while its command was held (an external force on the tool; 0 = off).
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub slip_trigger_encoder_mm: Option<f64>,
    /// Before the balance angle, trigger when the held gripper moved more than MM
    /// millimetres over 0.1 s along the tip face's normal, towards the box: the tool–box
    /// contact unloading, as when a push takes the box away (0 = off).
    #[arg(long, value_name = "MM", allow_negative_numbers = true)]
    pub slip_trigger_unload_mm: Option<f64>,
    /// Modelled solve latency: each MPC command takes effect N plant steps (50 ms each) after
    /// the sample it was solved from (default 0: in the step that starts at the sample).
    #[arg(long, allow_negative_numbers = true, value_name = "N")]
    pub command_delay_steps: Option<usize>,
    /// After a contact event, estimate where B touches the tip face and plan with it
    /// (the estimator's fourth shared unknown and the MPC's offset parameter).
    #[arg(long)]
    pub contact_offset: bool,
    /// Offset-free action: estimate the object's mass from the stiffness force that holds
    /// the lifted box, and plan with it (on in closed-loop; this turns it on elsewhere).
    #[arg(long, conflicts_with = "no_weight_estimate")]
    pub weight_estimate: bool,
    /// Plan with the model's object mass (closed-loop estimates it by default).
    #[arg(long)]
    pub no_weight_estimate: bool,
    /// The estimator's θ_S at each sample: the median of the GelSlim readings of the last S
    /// seconds, cut at a step (closed-loop: 0.25; 0 = the newest reading, the paper).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub estimator_tactile_window_s: Option<f64>,
    /// The MPC plans with the scenario's box size and pivot while the estimator's σ of the
    /// pivot is above HI mm, with the estimate below LO mm, blended between (closed-loop:
    /// 10,4; `off` plans with the estimate from the first sample, the paper).
    #[arg(long, value_name = "HI,LO|off")]
    pub geometry_trust_mm: Option<String>,
}

/// A simulated plant that differs from the controllers' model.
#[derive(Debug, Args)]
pub struct PlantSetArgs {
    /// Override one key of the simulated plant's scenario only (after the randomisation),
    /// e.g. `--plant-set object.mass_kg=0.45`: a plant that differs from the model the
    /// controllers plan with. Repeatable; the same keys and values as --set.
    #[arg(long = "plant-set", value_name = "KEY=VALUE")]
    pub plant_set: Vec<String>,
}

#[derive(Debug, Args)]
pub struct ExperimentArgs {
    #[command(subcommand)]
    pub which: ExperimentCommand,
}

// Parsed once per run: the size of the largest variant's arguments does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Subcommand)]
pub enum ExperimentCommand {
    /// Table II: open vs closed loop under Disturbance 1 (initial in-grasp rotation 5°, 10°,
    /// 15°) and Disturbance 2 (an unexpected contact at t = 40 s and 150 s); N seeded,
    /// parameter-randomised trials per cell. Writes table2.json and table2.md.
    Table2(Table2Args),
    /// Figs. 4-5: estimator error in three conditions and the closed loop's θ_O, θ_G under
    /// contacts at 40 s and 150 s, mean and 95 % band over trials. Writes SVG (and PNG when
    /// rsvg-convert is installed).
    Figures(FiguresArgs),
    /// The sweep that sets Disturbance 2's size: open-loop runs under knocks of growing size.
    CalibrateD2(CalibrateArgs),
    /// Combine the journals of `table2 --shard I/N` runs into the table2.json and table2.md
    /// that one unsharded run would have written (byte for byte); also the journals of
    /// `catalog --shard I/N` runs into catalog.csv and catalog.md.
    Merge(MergeArgs),
}

/// Journal, resume and shard flags of a long experiment.
#[derive(Debug, Args)]
pub struct JournalArgs {
    /// Continue the interrupted run whose journal is OUT.journal.jsonl (same flags): finished
    /// trials are kept, not redone.
    #[arg(long)]
    pub resume: bool,
    /// Run only shard I of N (0 ≤ I < N): the jobs whose index is I mod N. Each shard writes
    /// its journal into --out; `experiment merge` combines them. Default 0/1 (everything).
    #[arg(long, value_name = "I/N", default_value = "0/1")]
    pub shard: String,
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Output directories (holding journal.jsonl) or journal files of the shards.
    #[arg(value_name = "DIR", required = true)]
    pub inputs: Vec<PathBuf>,
    /// Directory for the merged table2.json, table2.md and journal.jsonl.
    #[arg(long, value_name = "DIR", default_value = "out/table2")]
    pub out: PathBuf,
}

#[derive(Debug, Args)]
pub struct Table2Args {
    /// Trials per cell (the paper: 5).
    #[arg(long, allow_negative_numbers = true, value_name = "N", default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..))]
    pub trials: u32,
    /// Seed of the first trial (trial k uses seed + k).
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "S",
        default_value_t = 0
    )]
    pub seed: u64,
    /// Peak force of the Disturbance 2 knock on the tool at both times (N, along −x_T when
    /// negative); default: calibrated per time by the sweep of `experiment calibrate-d2`.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub d2_knock_n: Option<f64>,
    /// Worker threads (the plant runs in parallel; Ipopt solves are serialised).
    #[arg(long, allow_negative_numbers = true, value_name = "N", default_value_t = 2,
          value_parser = clap::value_parser!(u32).range(1..=256))]
    pub workers: u32,
    /// Controllers (columns), comma-separated: open-loop, paper, closed-loop (default: all
    /// three).
    #[arg(long, value_enum, value_delimiter = ',', value_name = "LIST")]
    pub controllers: Vec<Controller>,
    /// Rows to run, comma-separated: d1-5, d1-10, d1-15, d2-40, d2-150 (the knock on the
    /// tool), nominal (the randomised plant with no disturbance), d2obj-40, d2obj-150 (the
    /// push on the object) (default: all).
    #[arg(long, value_delimiter = ',', value_name = "LIST")]
    pub cells: Vec<String>,
    /// A wall-clock budget of each MPC solve in ms, for real-time use (default: none).
    /// Without it the budget is simulated (60 iterations a warm step, 200 the first), so the
    /// outcome is the same on any machine; with it, a late solve falls back to the previous
    /// solution and the outcome depends on the machine's speed and load.
    #[arg(long, allow_negative_numbers = true, value_name = "MS")]
    pub mpc_deadline_ms: Option<u64>,
    #[command(flatten)]
    pub robust: RobustArgs,
    #[command(flatten)]
    pub plant: PlantSetArgs,
    #[command(flatten)]
    pub journal: JournalArgs,
    /// Directory for table2.json, table2.md and journal.jsonl (while running, the journal is
    /// DIR.journal.jsonl beside it).
    #[arg(long, value_name = "DIR", default_value = "out/table2")]
    pub out: PathBuf,
}

#[derive(Debug, Args)]
pub struct FiguresArgs {
    /// Trials per condition.
    #[arg(long, allow_negative_numbers = true, value_name = "N", default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..))]
    pub trials: u32,
    /// Seed of the first trial.
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "S",
        default_value_t = 0
    )]
    pub seed: u64,
    /// Worker threads.
    #[arg(long, allow_negative_numbers = true, value_name = "N", default_value_t = 2,
          value_parser = clap::value_parser!(u32).range(1..=256))]
    pub workers: u32,
    /// Continue the interrupted run whose journal is OUT.journal.jsonl (same flags).
    #[arg(long)]
    pub resume: bool,
    /// Directory for fig4.svg, fig5.svg (and .png) and journal.jsonl (while running, the
    /// journal is DIR.journal.jsonl beside it).
    #[arg(long, value_name = "DIR", default_value = "out/figures")]
    pub out: PathBuf,
}

#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// Time of the knock (s).
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "SECONDS",
        default_value_t = 40.0
    )]
    pub at: f64,
}

#[derive(Debug, Args)]
pub struct AnimateArgs {
    /// Directory holding sim.csv + summary.json or plan.csv + plan.json.
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
    /// Directory for animation.gif and animation.html (default: DIR).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Frames per second of playback (the GIF's frame rate; at most 100).
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "N",
        default_value_t = 10.0
    )]
    pub fps: f64,
    /// Simulated seconds per second of playback: a frame every SPEED/FPS simulated seconds
    /// (default: a frame every 2 s, a 200 s trial in 10 s and 101 frames).
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "X",
        default_value_t = 20.0
    )]
    pub speed: f64,
    /// Frame width in pixels.
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "PX",
        default_value_t = 640
    )]
    pub width: u32,
    /// Frame height in pixels (header and θ_S timeline included).
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "PX",
        default_value_t = 520
    )]
    pub height: u32,
}

#[derive(Debug, Args)]
pub struct ManArgs {
    /// The command whose page to print (default: the page of the whole tool).
    #[arg(value_enum, value_name = "COMMAND")]
    pub command: Option<ManPage>,
}

/// Commands that have their own man page (`tool-manip-<command>(1)`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ManPage {
    Plan,
    Catalog,
    CheckDerivatives,
    Simulate,
    Experiment,
    Animate,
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
