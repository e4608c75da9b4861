//! `check-derivatives`: the trajectory NLP's gradient, Jacobian and Hessian against finite
//! differences at the initial guess and at random perturbations of it, then Ipopt's own
//! second-order derivative test.

use std::fmt::Write;
use std::process::ExitCode;

use ipopt::derivative_test::{self, DerivativeTestReport, Order};
use ipopt::fd::{check_gradient, check_hessian, check_jacobian, FdOptions, FdReport};
use ipopt::{EvalError, Nlp};
use tool_manip::mechanics::{NR, NV};
use tool_manip::planner::TrajectoryNlp;
use tool_manip::scenario::Scenario;

use crate::cli::CheckDerivativesArgs;
use crate::error::CliError;
use crate::output::print_text;
use crate::scenario_input::load_scenario;
use tool_manip::rng::Rng;

/// Fixed so that a failure is reproducible run to run.
const SEED: u64 = 2023;
/// Perturbation half-widths: angles (θ_O, θ_T, θ_G) and forces.
const ANGLE_PERTURBATION_RAD: f64 = 0.05;
const FORCE_PERTURBATION_N: f64 = 0.5;
/// Relative tolerance of Ipopt's derivative checker.
const IPOPT_TOLERANCE: f64 = 1e-4;
/// The finite-difference checks hold dense m×n and n×n matrices: 64 Mi entries (512 MiB) is
/// far above P0 (5.8 M) and stops an oversized `task.knots` from exhausting memory.
const MAX_DENSE_ENTRIES: usize = 64 << 20;
/// Flagged entries of Ipopt's checker printed at most.
const MAX_FLAGGED_SHOWN: usize = 20;

pub fn run(args: &CheckDerivativesArgs) -> Result<ExitCode, CliError> {
    let scenario = load_scenario(&args.scenario)?;
    check_size(&scenario)?;
    // Both checks run (and print) even when the first fails: each names different problems.
    let fd_passed = finite_difference_checks(&scenario, args.points as usize)?;
    let ipopt_passed = ipopt_check(&scenario, args.ipopt_knots as usize)?;
    Ok(if fd_passed && ipopt_passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

/// The guess and `points` perturbations of it, each with its own random λ ∈ [-1, 1].
fn finite_difference_checks(scenario: &Scenario, points: usize) -> Result<bool, CliError> {
    let mut nlp = TrajectoryNlp::new(scenario)?;
    let guess = nlp.initial_point_ref().to_vec();
    let mut rng = Rng::new(SEED);
    let mut all_passed = true;
    for point in 0..=points {
        let x = if point == 0 {
            guess.clone()
        } else {
            perturbed(&guess, &mut rng)
        };
        let lambda: Vec<f64> = (0..nlp.num_constraints())
            .map(|_| rng.uniform(-1.0, 1.0))
            .collect();
        let reports = fd_checks(&mut nlp, &x, &lambda)
            .map_err(|e| CliError::Other(format!("point {point}: {e}")))?;
        all_passed &= reports.iter().all(|(_, r)| r.passed());
        print_text(&point_text(point, &reports))?;
    }
    Ok(all_passed)
}

/// Ipopt's second-order test at the (unperturbed) guess of a `knots`-interval copy.
fn ipopt_check(scenario: &Scenario, knots: usize) -> Result<bool, CliError> {
    let short = shortened(scenario, knots)?;
    let mut nlp = TrajectoryNlp::new(&short)?;
    let verdict = derivative_test::run(&mut nlp, Order::Second, IPOPT_TOLERANCE)
        .map_err(|e| CliError::Other(e.to_string()))?;
    print_text(&verdict_text(&verdict, short.task.knots))?;
    Ok(verdict.passed())
}

/// Refuses horizons whose dense finite-difference matrices would not fit in memory.
fn check_size(scenario: &Scenario) -> Result<(), CliError> {
    // Sizes of MODEL.md §2.10, computed before building anything: NV variables and NR rows per
    // knot, two rate rows per interval.
    let knots = scenario.task.knots.saturating_add(1);
    let n = NV.saturating_mul(knots);
    let m = NR.saturating_mul(knots).saturating_add(2 * (knots - 1));
    let entries = n.saturating_mul(m).saturating_add(n.saturating_mul(n));
    if entries <= MAX_DENSE_ENTRIES {
        return Ok(());
    }
    Err(CliError::InvalidInput(format!(
        "task.knots = {} is too large for check-derivatives: its dense finite-difference \
         matrices would hold {entries} entries (limit {MAX_DENSE_ENTRIES}); use a shorter \
         horizon, e.g. --set task.knots=160",
        scenario.task.knots
    )))
}

/// `scenario` with at most `knots` intervals, for Ipopt's checker: the per-knot and rate rows
/// are the same at any horizon. Δ_O is raised where needed so the goal stays reachable.
fn shortened(scenario: &Scenario, knots: usize) -> Result<Scenario, CliError> {
    let mut short = scenario.clone();
    if knots < scenario.task.knots {
        short.task.knots = knots;
        let needed_rad = scenario.task.goal_theta_o_rad / knots as f64;
        short.task.rate_theta_o_rad = short.task.rate_theta_o_rad.max(needed_rad * (1.0 + 1e-9));
    }
    short.validate().map_err(|e| {
        CliError::InvalidInput(format!("the {knots}-knot copy for Ipopt's checker: {e}"))
    })?;
    Ok(short)
}

/// The guess with angles moved by up to ±0.05 rad and forces by up to ±0.5 N.
fn perturbed(guess: &[f64], rng: &mut Rng) -> Vec<f64> {
    guess
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            // Per knot the first three variables are the angles θ_O, θ_T, θ_G.
            let half_width = if i % NV < 3 {
                ANGLE_PERTURBATION_RAD
            } else {
                FORCE_PERTURBATION_N
            };
            v + half_width * rng.uniform(-1.0, 1.0)
        })
        .collect()
}

/// Gradient, Jacobian and Hessian of the Lagrangian (σ = 1, the given λ) at `x`.
fn fd_checks(
    nlp: &mut TrajectoryNlp,
    x: &[f64],
    lambda: &[f64],
) -> Result<[(&'static str, FdReport); 3], EvalError> {
    let opts = FdOptions::default();
    Ok([
        ("gradient", check_gradient(nlp, x, &opts)?),
        ("jacobian", check_jacobian(nlp, x, &opts)?),
        ("hessian", check_hessian(nlp, x, 1.0, lambda, &opts)?),
    ])
}

fn point_text(point: usize, reports: &[(&str, FdReport)]) -> String {
    let what = if point == 0 {
        "initial guess"
    } else {
        "perturbed guess"
    };
    let mut out = format!("point {point} ({what}), finite differences:\n");
    for (name, r) in reports {
        let _ = writeln!(
            out,
            "  {name:<9} {:>8} entries  max |error| {:.2e}  mismatches {}  outside pattern {}  {}",
            r.entries_checked,
            r.max_abs_error,
            r.mismatches.len(),
            r.outside_pattern.len(),
            if r.passed() { "ok" } else { "FAILED" }
        );
        for m in r.mismatches.iter().chain(&r.outside_pattern).take(5) {
            let _ = writeln!(
                out,
                "      ({}, {}): analytic {:.6e}, finite difference {:.6e}",
                m.row, m.col, m.analytic, m.finite_difference
            );
        }
    }
    out
}

fn verdict_text(report: &DerivativeTestReport, knots: usize) -> String {
    let mut out = format!(
        "Ipopt derivative_test (second-order, tol {IPOPT_TOLERANCE:e}, {knots} knot intervals): "
    );
    if !report.verdict_found {
        out.push_str("FAILED, Ipopt printed no verdict\n");
    } else if report.errors == 0 {
        out.push_str("no errors detected\n");
    } else {
        let _ = writeln!(out, "FAILED, detected {} error(s)", report.errors);
        for line in report.flagged.iter().take(MAX_FLAGGED_SHOWN) {
            let _ = writeln!(out, "  {line}");
        }
    }
    out
}
