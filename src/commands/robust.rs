//! The closed-loop robustification flags (`RobustArgs`) as [`ClosedLoopOptions`].

use tool_manip::experiments::{
    check_closed_loop, ControllerKind, CLOSED_LOOP_RATE_HZ, MAX_MPC_HORIZON_KNOTS,
};
use tool_manip::mpc::MpcError;
use tool_manip::simulation::{
    ClosedLoopError, ClosedLoopOptions, GeometryTrust, SlipTrigger, TransientGate, TrialError,
    MAX_COMMAND_DELAY_STEPS,
};

use crate::cli::{Controller, RobustArgs};
use crate::error::CliError;

pub fn kind(c: Controller) -> ControllerKind {
    match c {
        Controller::OpenLoop => ControllerKind::OpenLoop,
        Controller::Paper => ControllerKind::Paper,
        Controller::ClosedLoop => ControllerKind::ClosedLoop,
        Controller::Oracle => ControllerKind::Oracle,
        Controller::OracleSensed => ControllerKind::OracleSensed,
    }
}

/// Whether any robustification flag was given.
pub fn any(a: &RobustArgs) -> bool {
    first_given(a).is_some()
}

/// The first robustification flag given, to name in an error.
pub fn first_given(a: &RobustArgs) -> Option<&'static str> {
    let given = [
        ("--mpc-rate-hz", a.mpc_rate_hz.is_some()),
        ("--estimator-rate-hz", a.estimator_rate_hz.is_some()),
        ("--mpc-horizon-knots", a.mpc_horizon_knots.is_some()),
        ("--mpc-friction-margin", a.mpc_friction_margin.is_some()),
        ("--mpc-moment-max-nm", a.mpc_moment_max_nm.is_some()),
        (
            "--mpc-restoring-moment-max-nm",
            a.mpc_restoring_moment_max_nm.is_some(),
        ),
        ("--transient-gate-deg", a.transient_gate_deg.is_some()),
        ("--transient-window-s", a.transient_window_s.is_some()),
        ("--transient-settle-s", a.transient_settle_s.is_some()),
        ("--transient-no-replan", a.transient_no_replan),
        ("--transient-slow-scale", a.transient_slow_scale.is_some()),
        ("--transient-slow-steps", a.transient_slow_steps.is_some()),
        ("--transient-press-mm", a.transient_press_mm.is_some()),
        ("--slip-trigger-deg", a.slip_trigger_deg.is_some()),
        (
            "--slip-trigger-interval-s",
            a.slip_trigger_interval_s.is_some(),
        ),
        ("--slip-trigger-no-estimate", a.slip_trigger_no_estimate),
        (
            "--slip-trigger-encoder-mm",
            a.slip_trigger_encoder_mm.is_some(),
        ),
        (
            "--slip-trigger-unload-mm",
            a.slip_trigger_unload_mm.is_some(),
        ),
        ("--command-delay-steps", a.command_delay_steps.is_some()),
        ("--contact-offset", a.contact_offset),
        ("--weight-estimate", a.weight_estimate),
        ("--no-weight-estimate", a.no_weight_estimate),
        (
            "--estimator-tactile-window-s",
            a.estimator_tactile_window_s.is_some(),
        ),
        ("--geometry-trust-mm", a.geometry_trust_mm.is_some()),
    ];
    given
        .into_iter()
        .find_map(|(flag, given)| given.then_some(flag))
}

fn invalid(flag: &str, value: impl std::fmt::Debug, why: &str) -> CliError {
    CliError::InvalidInput(format!("{flag} {value:?}: {why}"))
}

/// Largest per-solve budget: an hour, far above any solve, and a deadline the clock can add.
const MAX_DEADLINE_MS: u64 = 3_600_000;

/// `o` with the per-solve budget of `--mpc-deadline-ms` (applied after the rate flags).
pub fn with_deadline(
    mut o: ClosedLoopOptions,
    deadline_ms: Option<u64>,
) -> Result<ClosedLoopOptions, CliError> {
    if let Some(ms) = deadline_ms {
        if !(1..=MAX_DEADLINE_MS).contains(&ms) {
            return Err(invalid(
                "--mpc-deadline-ms",
                ms,
                &format!("must be in [1, {MAX_DEADLINE_MS}] (an hour)"),
            ));
        }
        o.mpc.deadline = Some(std::time::Duration::from_millis(ms));
    }
    Ok(o)
}

/// `base` changed by the flags; every value is range-checked and a bad one names its flag.
pub fn apply(base: ClosedLoopOptions, a: &RobustArgs) -> Result<ClosedLoopOptions, CliError> {
    let mut o = base;
    if let Some(hz) = a.mpc_rate_hz {
        check_rate("--mpc-rate-hz", hz)?;
        let period = 1.0 / hz;
        o.mpc.period_s = period;
        // A wall-clock budget, if any, stays below the period.
        o.mpc.deadline = o
            .mpc
            .deadline
            .map(|d| d.min(std::time::Duration::from_secs_f64(0.8 * period)));
    }
    if let Some(hz) = a.estimator_rate_hz {
        check_rate("--estimator-rate-hz", hz)?;
        o.estimator_period_s = 1.0 / hz;
    }
    if let Some(n) = a.mpc_horizon_knots {
        if !(2..=MAX_MPC_HORIZON_KNOTS).contains(&n) {
            return Err(invalid(
                "--mpc-horizon-knots",
                n,
                &format!("must be in [2, {MAX_MPC_HORIZON_KNOTS}]"),
            ));
        }
        o.mpc.horizon_knots = n;
    }
    if let Some(dmu) = a.mpc_friction_margin {
        if !(dmu.is_finite() && dmu >= 0.0) {
            return Err(invalid(
                "--mpc-friction-margin",
                dmu,
                "must be finite and ≥ 0",
            ));
        }
        o.mpc.friction_margin = dmu;
    }
    if let Some(m) = a.mpc_moment_max_nm {
        if !(m.is_finite() && m >= 0.0) {
            return Err(invalid("--mpc-moment-max-nm", m, "must be finite and ≥ 0"));
        }
        o.mpc.moment_max_nm = Some(m);
        // The preset's restoring-phase bound never exceeds a bound the user lowers.
        o.mpc.restoring_moment_max_nm = o
            .mpc
            .restoring_moment_max_nm
            .map(|r| r.min(m))
            .filter(|&r| r > 0.0);
    }
    if let Some(m) = a.mpc_restoring_moment_max_nm {
        o.mpc.restoring_moment_max_nm = Some(m);
    }
    if let Some(deg) = a.transient_gate_deg {
        if !(deg.is_finite() && deg >= 0.0) {
            return Err(invalid(
                "--transient-gate-deg",
                deg,
                "must be finite and ≥ 0",
            ));
        }
        o.transient_gate = (deg > 0.0).then(|| TransientGate {
            threshold_rad: deg.to_radians(),
            ..o.transient_gate.unwrap_or_default()
        });
    }
    let gate_flags = [
        ("--transient-window-s", a.transient_window_s.is_some()),
        ("--transient-settle-s", a.transient_settle_s.is_some()),
        ("--transient-no-replan", a.transient_no_replan),
        ("--transient-slow-scale", a.transient_slow_scale.is_some()),
        ("--transient-slow-steps", a.transient_slow_steps.is_some()),
        ("--transient-press-mm", a.transient_press_mm.is_some()),
    ];
    if let Some(g) = o.transient_gate.as_mut() {
        if let Some(w) = a.transient_window_s {
            g.window_s = w;
        }
        if let Some(s) = a.transient_settle_s {
            g.settle_s = s;
        }
        if a.transient_no_replan {
            g.replan_on_settle = false;
        }
        if let Some(f) = a.transient_slow_scale {
            g.slow_rate_scale = f;
        }
        if let Some(n) = a.transient_slow_steps {
            g.slow_steps = n;
        }
        if let Some(mm) = a.transient_press_mm {
            if !(mm.is_finite() && (0.0..=20.0).contains(&mm)) {
                return Err(invalid("--transient-press-mm", mm, "must be in [0, 20]"));
            }
            g.press_m = mm * 1e-3;
        }
    } else if let Some((flag, _)) = gate_flags.iter().find(|(_, given)| *given) {
        return Err(CliError::InvalidInput(format!(
            "{flag} needs the transient gate (--transient-gate-deg > 0)"
        )));
    }
    apply_slip_trigger(&mut o, a)?;
    if let Some(n) = a.command_delay_steps {
        if n > MAX_COMMAND_DELAY_STEPS {
            return Err(invalid(
                "--command-delay-steps",
                n,
                &format!("must be at most {MAX_COMMAND_DELAY_STEPS} (0.5 s)"),
            ));
        }
        o.command_delay_steps = n;
    }
    o.contact_offset |= a.contact_offset;
    o.weight_estimate = (o.weight_estimate || a.weight_estimate) && !a.no_weight_estimate;
    if let Some(w) = a.estimator_tactile_window_s {
        o.estimator_tactile_window_s = w;
    }
    if let Some(spec) = &a.geometry_trust_mm {
        o.geometry_trust = geometry_trust(spec)?;
    }
    check_closed_loop(&o).map_err(|e| CliError::InvalidInput(naming_the_flag(&e)))?;
    Ok(o)
}

/// The flag behind each field the options' validation can name (the presets are valid, so a
/// bad field came from its flag).
const FLAG_OF_FIELD: [(&str, &str); 19] = [
    ("period_s", "--mpc-rate-hz"),
    ("horizon_knots", "--mpc-horizon-knots"),
    ("friction_margin", "--mpc-friction-margin"),
    ("moment_max_nm", "--mpc-moment-max-nm"),
    ("restoring_moment_max_nm", "--mpc-restoring-moment-max-nm"),
    ("estimator_period_s", "--estimator-rate-hz"),
    ("estimator_tactile_window_s", "--estimator-tactile-window-s"),
    ("command_delay_steps", "--command-delay-steps"),
    ("transient_gate.threshold_rad", "--transient-gate-deg"),
    ("transient_gate.window_s", "--transient-window-s"),
    ("transient_gate.settle_s", "--transient-settle-s"),
    ("transient_gate.slow_rate_scale", "--transient-slow-scale"),
    ("transient_gate.press_m", "--transient-press-mm"),
    ("slip_trigger.threshold_rad", "--slip-trigger-deg"),
    ("slip_trigger.min_interval_s", "--slip-trigger-interval-s"),
    ("slip_trigger.encoder_move_m", "--slip-trigger-encoder-mm"),
    ("slip_trigger.unload_move_m", "--slip-trigger-unload-mm"),
    ("geometry_trust.nominal_above_std_m", "--geometry-trust-mm"),
    ("geometry_trust.estimate_below_std_m", "--geometry-trust-mm"),
];

/// The validation error, led by the flag that set the field (it names the field in the
/// library's units: rad, m, s).
fn naming_the_flag(e: &TrialError) -> String {
    let field = match e {
        TrialError::ClosedLoop(ClosedLoopError::Invalid { field, .. })
        | TrialError::ClosedLoop(ClosedLoopError::Mpc(MpcError::Invalid { field, .. })) => {
            Some(*field)
        }
        _ => None,
    };
    match field.and_then(|f| FLAG_OF_FIELD.iter().find(|(name, _)| *name == f)) {
        Some((_, flag)) => format!("{flag}: {e}"),
        None => e.to_string(),
    }
}

/// `--geometry-trust-mm HI,LO` or `off` (the values are range-checked with the options).
fn geometry_trust(spec: &str) -> Result<Option<GeometryTrust>, CliError> {
    if spec == "off" {
        return Ok(None);
    }
    let bad = || {
        invalid(
            "--geometry-trust-mm",
            spec,
            "must be `HI,LO` in mm or `off`",
        )
    };
    let (hi, lo) = spec.split_once(',').ok_or_else(bad)?;
    let mm = |v: &str| v.trim().parse::<f64>().map_err(|_| bad());
    Ok(Some(GeometryTrust {
        nominal_above_std_m: mm(hi)? * 1e-3,
        estimate_below_std_m: mm(lo)? * 1e-3,
    }))
}

/// A gripper move of `mm` millimetres as metres, 0 = off (the range is checked with the
/// options).
fn optional_move_m(flag: &str, mm: f64) -> Result<Option<f64>, CliError> {
    if !(mm.is_finite() && mm >= 0.0) {
        return Err(invalid(flag, mm, "must be finite and ≥ 0"));
    }
    Ok((mm > 0.0).then_some(mm * 1e-3))
}

/// The `--slip-trigger-*` flags (validated with the options; the library names the field).
fn apply_slip_trigger(o: &mut ClosedLoopOptions, a: &RobustArgs) -> Result<(), CliError> {
    if let Some(deg) = a.slip_trigger_deg {
        if !(deg.is_finite() && deg >= 0.0) {
            return Err(invalid("--slip-trigger-deg", deg, "must be finite and ≥ 0"));
        }
        o.slip_trigger = (deg > 0.0).then(|| SlipTrigger {
            threshold_rad: deg.to_radians(),
            ..o.slip_trigger.unwrap_or_default()
        });
    }
    let given = a.slip_trigger_interval_s.is_some()
        || a.slip_trigger_no_estimate
        || a.slip_trigger_encoder_mm.is_some()
        || a.slip_trigger_unload_mm.is_some();
    match o.slip_trigger.as_mut() {
        Some(t) => {
            if let Some(s) = a.slip_trigger_interval_s {
                t.min_interval_s = s;
            }
            if a.slip_trigger_no_estimate {
                t.refresh_estimate = false;
            }
            if let Some(mm) = a.slip_trigger_encoder_mm {
                t.encoder_move_m = optional_move_m("--slip-trigger-encoder-mm", mm)?;
            }
            if let Some(mm) = a.slip_trigger_unload_mm {
                t.unload_move_m = optional_move_m("--slip-trigger-unload-mm", mm)?;
            }
        }
        None if given => {
            return Err(CliError::InvalidInput(
                "--slip-trigger-interval-s, --slip-trigger-no-estimate, --slip-trigger-encoder-mm and --slip-trigger-unload-mm need the slip trigger (--slip-trigger-deg > 0)".to_owned(),
            ))
        }
        None => {}
    }
    Ok(())
}

/// A rate flag inside the library's [`CLOSED_LOOP_RATE_HZ`] (checked here first because the
/// period it gives sets a solve budget).
fn check_rate(flag: &str, hz: f64) -> Result<(), CliError> {
    if CLOSED_LOOP_RATE_HZ.contains(&hz) {
        return Ok(());
    }
    Err(invalid(
        flag,
        hz,
        &format!(
            "must be in [{}, {}] Hz (the plant steps at 20 Hz)",
            CLOSED_LOOP_RATE_HZ.start(),
            CLOSED_LOOP_RATE_HZ.end()
        ),
    ))
}

/// The checks that need the scenario: the friction margin must leave friction at B.
pub fn check_scenario(
    o: &ClosedLoopOptions,
    scenario: &tool_manip::scenario::Scenario,
) -> Result<(), CliError> {
    let mu = scenario.tool.mu;
    if o.mpc.friction_margin >= mu {
        return Err(CliError::InvalidInput(format!(
            "--mpc-friction-margin {}: invalid MPC option friction_margin: must be below the tool's μ_B = {mu}",
            o.mpc.friction_margin
        )));
    }
    Ok(())
}
