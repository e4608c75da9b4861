//! The closed loop's robustification options (not in the paper, MODEL.md §4 items 4 and
//! 10): bad values are refused with the field named, the defaults are the paper's
//! controller, and the robust variant survives a Disturbance 2 trial that the paper's
//! closed loop loses.

use tool_manip::experiments::{run_closed_loop, run_controller, ControllerKind};
use tool_manip::mpc::{MpcNlp, MpcOptions};
use tool_manip::planner::{plan, PlannerOptions};
use tool_manip::plant::randomized;
use tool_manip::scenario::Scenario;
use tool_manip::simulation::{ClosedLoopOptions, SlipTrigger, TransientGate, TrialConfig};

fn mpc_error(options: MpcOptions) -> String {
    match MpcNlp::new(&Scenario::p0(), &options) {
        Ok(_) => panic!("{options:?} was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_mpc_margins_name_the_field() {
    for (options, field) in [
        (
            MpcOptions {
                friction_margin: -0.1,
                ..MpcOptions::default()
            },
            "friction_margin",
        ),
        (
            MpcOptions {
                friction_margin: f64::NAN,
                ..MpcOptions::default()
            },
            "friction_margin",
        ),
        // P0's μ_B is 0.4: a margin that leaves no friction is refused.
        (
            MpcOptions {
                friction_margin: 0.4,
                ..MpcOptions::default()
            },
            "friction_margin",
        ),
        (
            MpcOptions {
                moment_max_nm: Some(-0.01),
                ..MpcOptions::default()
            },
            "moment_max_nm",
        ),
        (
            MpcOptions {
                moment_max_nm: Some(f64::INFINITY),
                ..MpcOptions::default()
            },
            "moment_max_nm",
        ),
        // The scenario's grasp.moment_max_nm stops at 10 N·m; so does the MPC's.
        (
            MpcOptions {
                moment_max_nm: Some(1e308),
                ..MpcOptions::default()
            },
            "moment_max_nm",
        ),
    ] {
        let e = mpc_error(options);
        assert!(e.contains(field), "{field}: {e}");
    }
}

#[test]
fn mpc_margins_change_the_rows_only_when_asked() {
    let s = Scenario::p0();
    let paper = MpcNlp::new(&s, &MpcOptions::default()).unwrap();
    assert_eq!(paper.moment_max_nm(), 0.0);
    let bounded = MpcNlp::new(
        &s,
        &MpcOptions {
            moment_max_nm: Some(0.03),
            ..MpcOptions::default()
        },
    )
    .unwrap();
    assert_eq!(bounded.moment_max_nm(), 0.03);
    let (lo, up) = bounded.row_bounds();
    let (lo0, up0) = paper.row_bounds();
    let changed = lo
        .iter()
        .zip(lo0)
        .chain(up.iter().zip(up0))
        .filter(|(a, b)| a != b)
        .count();
    assert_eq!(changed, 2 * 160, "E6 of every knot, both sides");
    let mut first = MpcNlp::new(&s, &MpcOptions::default()).unwrap();
    assert!(first.set_first_rate_scale(0.0).is_err());
    assert!(first.set_first_rate_scale(1.5).is_err());
    let e = first
        .set_first_rate_scale(f64::NAN)
        .unwrap_err()
        .to_string();
    assert!(e.contains("first_rate_scale"), "{e}");
}

#[test]
fn bad_closed_loop_options_name_the_field() {
    let gate = TransientGate::default();
    let cases: [(ClosedLoopOptions, &str); 8] = [
        (
            ClosedLoopOptions {
                transient_gate: Some(TransientGate {
                    threshold_rad: 0.0,
                    ..gate
                }),
                ..ClosedLoopOptions::default()
            },
            "threshold_rad",
        ),
        (
            ClosedLoopOptions {
                transient_gate: Some(TransientGate {
                    window_s: 0.01,
                    ..gate
                }),
                ..ClosedLoopOptions::default()
            },
            "window_s",
        ),
        (
            ClosedLoopOptions {
                transient_gate: Some(TransientGate {
                    settle_s: -1.0,
                    ..gate
                }),
                ..ClosedLoopOptions::default()
            },
            "settle_s",
        ),
        // A gate held for more than 10 s would hold for most of a trial.
        (
            ClosedLoopOptions {
                transient_gate: Some(TransientGate {
                    window_s: 1e308,
                    ..gate
                }),
                ..ClosedLoopOptions::default()
            },
            "window_s",
        ),
        (
            ClosedLoopOptions {
                transient_gate: Some(TransientGate {
                    settle_s: 1e308,
                    ..gate
                }),
                ..ClosedLoopOptions::default()
            },
            "settle_s",
        ),
        (
            ClosedLoopOptions {
                transient_gate: Some(TransientGate {
                    slow_rate_scale: 0.0,
                    ..gate
                }),
                ..ClosedLoopOptions::default()
            },
            "slow_rate_scale",
        ),
        (
            ClosedLoopOptions {
                estimator_period_s: 0.0,
                ..ClosedLoopOptions::default()
            },
            "estimator_period_s",
        ),
        (
            ClosedLoopOptions {
                mpc: MpcOptions {
                    period_s: -0.1,
                    ..MpcOptions::default()
                },
                ..ClosedLoopOptions::default()
            },
            "period_s",
        ),
    ];
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let c = TrialConfig::new(&s);
    for (options, field) in cases {
        let e = options.validate().unwrap_err().to_string();
        assert!(e.contains(field), "{field}: {e}");
        // A trial refuses them before simulating anything.
        let e = run_closed_loop(&s, &p, &c, &options)
            .unwrap_err()
            .to_string();
        assert!(e.contains(field), "{field}: {e}");
    }
}

#[test]
fn defaults_are_the_papers_closed_loop() {
    let o = ClosedLoopOptions::default();
    assert_eq!(o.mpc, MpcOptions::default());
    assert_eq!(o.mpc.period_s, 0.5);
    assert_eq!(o.mpc.friction_margin, 0.0);
    assert_eq!(o.mpc.moment_max_nm, None);
    assert!(o.transient_gate.is_none());
    assert_eq!(
        ControllerKind::Paper.closed_loop_options(),
        Some(ClosedLoopOptions::default())
    );
    assert!(ClosedLoopOptions::recommended().validate().is_ok());
    assert_ne!(
        ClosedLoopOptions::recommended(),
        ClosedLoopOptions::default()
    );
}

/// Table II's Disturbance 2 at 40 s (the calibrated −1.20 N knock), trial seed 2 (μ_B
/// randomised to 0.367): the knock makes B slide and the grasp slip by 8.6°; the paper's
/// closed loop then loses the box at 41.85 s (the estimate is 3° off after the slide and
/// the MPC's next commands overload the grasp), the robust variant keeps it and reaches
/// the goal. Found in the 20-trial screen; deterministic (seeded noise and randomisation).
#[test]
fn robust_variant_survives_a_d2_knock_that_the_paper_closed_loop_loses() {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let c = tool_manip::experiments::d2_knock_trial(&s, 2, 40.0, -1.20).unwrap();
    assert!(
        (randomized(&s, 2).scenario.tool.mu - 0.367).abs() < 1e-3,
        "the trial's μ_B"
    );
    let paper = run_controller(&s, &p, &c, ControllerKind::Paper).unwrap();
    assert!(!paper.summary.success, "{:?}", paper.summary);
    let failed_at = paper.summary.failure_time_s.unwrap();
    assert!((40.0..45.0).contains(&failed_at), "{:?}", paper.summary);
    let robust = run_controller(&s, &p, &c, ControllerKind::ClosedLoop).unwrap();
    assert!(robust.summary.success, "{:?}", robust.summary);
    // It is the knock that it survives: the in-grasp rotation stays small.
    let max_theta_s = max_in_grasp_rotation_rad(&robust);
    assert!(
        max_theta_s < 3f64.to_radians(),
        "{}",
        max_theta_s.to_degrees()
    );
}

/// The oracle (the closed loop fed the plant's true state, re-planning whenever it moves)
/// on Table II's Disturbance 2 at 40 s, seed 3: the knock slips the grasp by about 6°, as
/// in the trials the paper's loop loses, and the oracle still reaches the goal, so that
/// trial is recoverable in principle. Its rows re-plan more often than every 0.5 s.
#[test]
fn oracle_recovers_a_d2_knock_that_slips_the_grasp() {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let c = tool_manip::experiments::d2_knock_trial(&s, 3, 40.0, -1.20).unwrap();
    assert!(
        c.oracle_truth_delay_s.is_none(),
        "only the oracle's own runs see the truth"
    );
    let oracle = run_controller(&s, &p, &c, ControllerKind::Oracle).unwrap();
    assert!(oracle.summary.success, "{:?}", oracle.summary);
    let max_theta_s = max_in_grasp_rotation_rad(&oracle);
    assert!(
        max_theta_s > 4f64.to_radians(),
        "{}",
        max_theta_s.to_degrees()
    );
    let solves = |from: f64, to: f64| {
        oracle
            .rows
            .iter()
            .filter(|r| r.t_s > from && r.t_s <= to && r.ctrl_iterations.is_some())
            .count()
    };
    assert!(solves(40.0, 41.0) > 2, "re-plans during the knock");
}

/// The largest |θ_S| over a trial's rows.
fn max_in_grasp_rotation_rad(r: &tool_manip::simulation::TrialResult) -> f64 {
    r.rows
        .iter()
        .map(|row| row.theta_s_rad.abs())
        .fold(0.0, f64::max)
}

/// Table II's Disturbance 2 at 150 s (the calibrated −1.10 N knock), seed 6: the box is
/// past its balance angle and the tool holds it back; the knock slips the grasp and B.
/// Without the slip trigger the 2 Hz loop's next solve comes too late and the pivot slips
/// at 150.75 s; with it the loop re-plans within 0.1-0.2 s of the slip showing on the
/// GelSlim, off the 0.5 s grid, and reaches the goal.
#[test]
fn slip_trigger_replans_at_once_and_saves_a_late_knock() {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let c = tool_manip::experiments::d2_knock_trial(&s, 6, 150.0, -1.10).unwrap();
    let recommended = ClosedLoopOptions::recommended();
    assert_eq!(recommended.slip_trigger, Some(SlipTrigger::default()));
    let untriggered = ClosedLoopOptions {
        slip_trigger: None,
        ..recommended.clone()
    };
    let late = run_closed_loop(&s, &p, &c, &untriggered).unwrap();
    assert!(!late.summary.success, "{:?}", late.summary);
    let failed_at = late.summary.failure_time_s.unwrap();
    assert!((150.0..151.0).contains(&failed_at), "{:?}", late.summary);
    let triggered = run_closed_loop(&s, &p, &c, &recommended).unwrap();
    assert!(triggered.summary.success, "{:?}", triggered.summary);
    let off_grid: Vec<f64> = triggered
        .rows
        .iter()
        .filter(|r| r.ctrl_iterations.is_some())
        // A row ends its plant step; the solve was made at the step's start.
        .map(|r| r.t_s - c.plant.step_s)
        .filter(|t| (t * 2.0 - (t * 2.0).round()).abs() > 1e-6)
        .collect();
    assert!(
        off_grid.iter().any(|t| (150.0..150.6).contains(t)),
        "a triggered re-plan during the knock: {off_grid:?}"
    );
    // Quiet stretches trigger rarely (the gripper settling after a large move, the
    // sensors' noise: about 16 re-plans in 150 s); the knock's second crowds them.
    let before = off_grid.iter().filter(|&&t| t < 150.0).count();
    let during = off_grid
        .iter()
        .filter(|&&t| (150.0..151.0).contains(&t))
        .count();
    assert!(before as f64 / 150.0 < 0.2, "{off_grid:?}");
    assert!(during >= 4, "{off_grid:?}");
}

/// The same knock, seed 4: the box is lost 0.4 s after the GelSlim shows the slip even
/// with the tactile trigger, since θ_S moves only once the grasp gives. The stiffness
/// controller's gripper is pushed first (1 N against 300 N/m): with the encoder trigger
/// (past the balance angle) the loop re-plans before the grasp slips and keeps the box.
#[test]
fn encoder_trigger_reacts_before_the_grasp_slips() {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let c = tool_manip::experiments::d2_knock_trial(&s, 4, 150.0, -1.10).unwrap();
    let recommended = ClosedLoopOptions::recommended();
    let tactile_only = ClosedLoopOptions {
        slip_trigger: Some(SlipTrigger {
            encoder_move_m: None,
            ..SlipTrigger::default()
        }),
        ..recommended.clone()
    };
    let first_off_grid = |r: &tool_manip::simulation::TrialResult| {
        r.rows
            .iter()
            .filter(|row| row.ctrl_iterations.is_some())
            .map(|row| row.t_s - c.plant.step_s)
            .find(|t| *t > 150.0 && (t * 2.0 - (t * 2.0).round()).abs() > 1e-6)
    };
    let late = run_closed_loop(&s, &p, &c, &tactile_only).unwrap();
    assert!(!late.summary.success, "{:?}", late.summary);
    let early = run_closed_loop(&s, &p, &c, &recommended).unwrap();
    assert!(early.summary.success, "{:?}", early.summary);
    let (t_late, t_early) = (
        first_off_grid(&late).unwrap(),
        first_off_grid(&early).unwrap(),
    );
    assert!(t_early < t_late, "encoder {t_early} s, tactile {t_late} s");
}

/// The unload trigger (off by default; docs/table2.md) re-plans during a push that takes
/// the box away from the tool (the 40 s object push of Table II, seed 16: at 40.20 s, two
/// steps before the contact opens), and not during a knock on the tool (D2 40 s, seed 4),
/// which moves the gripper back from the box: there every solve of the knock's 0.5 s is at
/// the same time as without it (it does fire at 40.75 s, as the gripper settles back).
#[test]
fn unload_trigger_fires_on_a_push_away_from_the_tool_not_on_a_knock() {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let recommended = ClosedLoopOptions::recommended();
    let unload = ClosedLoopOptions {
        slip_trigger: recommended.slip_trigger.map(|t| SlipTrigger {
            unload_move_m: Some(0.5e-3),
            ..t
        }),
        ..recommended.clone()
    };
    let solve_times = |c: &TrialConfig, o: &ClosedLoopOptions| -> Vec<f64> {
        let r = run_closed_loop(&s, &p, c, o).unwrap();
        r.rows
            .iter()
            .filter(|row| row.ctrl_iterations.is_some() && row.t_s > 40.0)
            .map(|row| row.t_s - c.plant.step_s)
            .collect()
    };
    let push = tool_manip::experiments::object_push_spec(40.0, 0.95);
    let mut c = tool_manip::experiments::trial_config(&s, 16, &[push]).unwrap();
    c.duration_s = Some(40.6);
    let first_after = |times: &[f64]| times.iter().copied().find(|&t| t > 40.0 + 1e-9);
    let with = first_after(&solve_times(&c, &unload)).unwrap();
    let without = first_after(&solve_times(&c, &recommended)).unwrap();
    assert!(
        (with - 40.2).abs() < 1e-6,
        "unload trigger re-planned at {with} s"
    );
    assert!(
        without > 40.45,
        "without it the first re-plan is at {without} s"
    );

    let mut c = tool_manip::experiments::d2_knock_trial(&s, 4, 40.0, -1.20).unwrap();
    c.duration_s = Some(40.6);
    assert_eq!(solve_times(&c, &unload), solve_times(&c, &recommended));
}

#[test]
fn bad_slip_trigger_options_name_the_field() {
    let base = SlipTrigger::default();
    for (trigger, field) in [
        (
            SlipTrigger {
                threshold_rad: 0.0,
                ..base
            },
            "slip_trigger.threshold_rad",
        ),
        (
            SlipTrigger {
                window_s: f64::NAN,
                ..base
            },
            "slip_trigger.window_s",
        ),
        (
            SlipTrigger {
                min_interval_s: 1.0,
                ..base
            },
            "slip_trigger.min_interval_s",
        ),
        (
            SlipTrigger {
                encoder_move_m: Some(-1.0),
                ..base
            },
            "slip_trigger.encoder_move_m",
        ),
        (
            SlipTrigger {
                unload_move_m: Some(f64::INFINITY),
                ..base
            },
            "slip_trigger.unload_move_m",
        ),
    ] {
        let options = ClosedLoopOptions {
            slip_trigger: Some(trigger),
            ..ClosedLoopOptions::recommended()
        };
        let e = options.validate().unwrap_err().to_string();
        assert!(e.contains(field), "{field}: {e}");
    }
}

/// The modelled solve latency: a command solved from the sample at step k acts from step
/// k + d. With d = 1 (50 ms, above the MPC's measured p99 of ~20 ms) the trigger still
/// saves seed 3's 150 s knock, which the loop without a trigger loses (on seeds 0-9 the
/// trigger saves 3, 4 and 6; with the latency only 3); the gripper follows each new
/// command one plant step later than without the latency.
#[test]
fn a_one_step_command_latency_delays_every_command_and_still_saves_the_late_knock() {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let too_long = ClosedLoopOptions {
        command_delay_steps: tool_manip::simulation::MAX_COMMAND_DELAY_STEPS + 1,
        ..ClosedLoopOptions::recommended()
    };
    let e = too_long.validate().unwrap_err().to_string();
    assert!(e.contains("command_delay_steps"), "{e}");
    let c = tool_manip::experiments::d2_knock_trial(&s, 3, 150.0, -1.10).unwrap();
    let delayed = ClosedLoopOptions {
        command_delay_steps: 1,
        ..ClosedLoopOptions::recommended()
    };
    let late = run_closed_loop(&s, &p, &c, &delayed).unwrap();
    assert!(late.summary.success, "{:?}", late.summary);
    let untriggered = ClosedLoopOptions {
        slip_trigger: None,
        ..ClosedLoopOptions::recommended()
    };
    let lost = run_closed_loop(&s, &p, &c, &untriggered).unwrap();
    assert!(!lost.summary.success, "{:?}", lost.summary);
    let now = run_closed_loop(&s, &p, &c, &ClosedLoopOptions::recommended()).unwrap();
    // The delayed gripper starts towards each new command one plant step later. At 20 s
    // (before the balance angle, no trigger) only the periodic solve moves it.
    let x = |r: &tool_manip::simulation::TrialResult, t: f64| {
        r.rows
            .iter()
            .find(|row| (row.t_s - t).abs() < 1e-6)
            .map(|row| row.gripper_m[0])
            .unwrap()
    };
    let step = |r: &tool_manip::simulation::TrialResult, t: f64| (x(r, t + 0.05) - x(r, t)).abs();
    assert!(step(&now, 20.0) > 1e-5, "a command at 20 s moves it");
    assert!(step(&late, 20.0) < 1e-6, "not yet with the latency");
    assert!(step(&late, 20.05) > 1e-5, "one step later it does");
}

/// Offset-free action on the object's weight: a box 1.5× (and 0.5×) the model's mass.
/// With the nominal mass the MPC never lifts the heavy box (its lift force is the light
/// model's; the box is declared fallen at 15 s) and leaves the light one 7° short of the
/// goal; with the weight estimate both reach it, and the estimated ratio is within 12 % of
/// the truth.
#[test]
fn the_weight_estimate_tracks_a_heavier_and_a_lighter_box() {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let weighed = ClosedLoopOptions::recommended();
    assert!(weighed.weight_estimate, "on in the recommended closed loop");
    let model_mass = ClosedLoopOptions {
        weight_estimate: false,
        ..ClosedLoopOptions::recommended()
    };
    for factor in [1.5, 0.5] {
        let mut c = TrialConfig::new(&s);
        c.plant_scenario.object.mass_kg *= factor;
        let nominal = run_closed_loop(&s, &p, &c, &model_mass).unwrap();
        assert!(!nominal.summary.success, "{factor}: {:?}", nominal.summary);
        assert_eq!(nominal.summary.controller_object_mass_ratio, None);
        let r = run_closed_loop(&s, &p, &c, &weighed).unwrap();
        assert!(r.summary.success, "{factor}: {:?}", r.summary);
        let ratio = r.summary.controller_object_mass_ratio.unwrap();
        assert!((ratio / factor - 1.0).abs() < 0.12, "{factor}: {ratio}");
    }
}
