//! Behavioural tests of the whole plant: statics of the box, tipping and sliding onsets, the
//! grasp limit surface, determinism and the P0 start (the numbered tests of the brief).

use std::f64::consts::PI;
use std::time::Instant;

use crate::params::GRAVITY_MPS2;
use crate::scenario::Scenario;

use super::*;

/// Where a tool is parked when it must touch nothing: tip 0.5 m up and 0.4 m right of B.
const PARK_C: Vec2 = [0.5, 0.5];

/// A state with the object flat at the origin and the tool at tool angle `theta_t` with its tip
/// centre at `c`, held without slip (ξ = (0, 0, 0)).
fn state_with_tool(s: &Scenario, c: Vec2, theta_t: f64) -> PlantState {
    let mut state = initial_state(s, theta_t - s.tool.gamma_rad, 0.0);
    let tool = [c[0], c[1], theta_t];
    let g = geometry::to_world(tool, s.tool.grasp_m);
    state.q[TOOL..TOOL + 3].copy_from_slice(&tool);
    state.q[GRIPPER..GRIPPER + 3].copy_from_slice(&[g[0], g[1], theta_t - s.tool.gamma_rad]);
    state
}

/// Hold the gripper at its pose in `start` and carry the tool's weight (and its moment about
/// S, so that the gripper's springs are not loaded at the start).
fn hold_tool(s: &Scenario, start: &PlantState) -> GripperCommand {
    let weight = s.tool.mass_kg * GRAVITY_MPS2;
    let tool = start.tool();
    let arm = geometry::sub(
        geometry::to_world(tool, s.tool.com_m),
        geometry::to_world(tool, s.tool.grasp_m),
    );
    GripperCommand {
        pose: start.gripper(),
        wrench: [0.0, weight, -geometry::cross(arm, [0.0, -weight])],
    }
}

fn floor_normal_sum(report: &StepReport) -> f64 {
    report
        .contacts
        .iter()
        .filter(|c| matches!(c.pair, ContactPair::FloorObject { .. }))
        .map(|c| c.normal_force_n)
        .sum()
}

fn push_object(point: Vec2, force: Vec2) -> ExternalForce {
    ExternalForce {
        body: Body::Object,
        point_body_m: point,
        force_world_n: force,
    }
}

/// (1) A box alone on the floor stays put and the floor carries its weight.
#[test]
fn resting_box_stays_and_floor_carries_its_weight() {
    let s = Scenario::p0();
    let start = state_with_tool(&s, PARK_C, PI);
    let mut plant = Plant::new(&s, &PlantConfig::default(), start).unwrap();
    let weight = s.object.mass_kg * GRAVITY_MPS2;
    for _ in 0..20 {
        let before = plant.state().object();
        let report = plant.step(&hold_tool(&s, &start), &[]).unwrap();
        let after = plant.state().object();
        for k in 0..3 {
            assert!(
                (after[k] - before[k]).abs() < 1e-6,
                "object moved: {before:?} → {after:?}"
            );
        }
        assert_eq!(report.tool_object_normal_n, 0.0, "no tool contact expected");
        let floor_modes = report
            .contacts
            .iter()
            .filter(|c| matches!(c.pair, ContactPair::FloorObject { .. }))
            .map(|c| c.mode);
        assert!(
            floor_modes.clone().count() == 2
                && floor_modes.clone().all(|m| m == ContactMode::Stick)
        );
        let total = floor_normal_sum(&report);
        assert!(
            (total - weight).abs() < 0.01 * weight,
            "floor {total} N vs m_O g {weight} N"
        );
    }
    let report = plant.step(&hold_tool(&s, &start), &[]).unwrap();
    println!(
        "resting box: floor normal sum {:.6} N (m_O g = {weight:.6} N), |Δq_O| < 1e-6, q_O = {:?}",
        floor_normal_sum(&report),
        plant.state().object()
    );
}

/// A force ramp: `first_n + increment_n · k` at step k < `steps`.
struct Ramp {
    first_n: f64,
    increment_n: f64,
    steps: usize,
}

/// Steps `plant` under `hold` and the ramped push `make(F)` until `moved(before, after)` says the
/// box started to move; returns the force of that first moving step.
fn onset_force(
    plant: &mut Plant,
    hold: &GripperCommand,
    ramp: Ramp,
    make: impl Fn(f64) -> ExternalForce,
    moved: impl Fn(&[f64; 3], &[f64; 3]) -> bool,
) -> Option<f64> {
    for k in 0..ramp.steps {
        let force = ramp.first_n + ramp.increment_n * k as f64;
        let before = plant.state().object();
        plant.step(hold, &[make(force)]).unwrap();
        if moved(&before, &plant.state().object()) {
            return Some(force);
        }
    }
    None
}

/// (2) A horizontal push at B tips the box about A once h F > m_O g w/2 (F = 0.981 N for P0)
/// and not before; with μ_A = 0.9 it does not slide.
#[test]
fn tipping_onset_matches_the_gravity_moment() {
    let mut s = Scenario::p0();
    s.floor.mu = 0.9;
    let start = state_with_tool(&s, PARK_C, PI);
    let mut plant = Plant::new(&s, &PlantConfig::default(), start).unwrap();
    let (w, h) = (s.object.width_m, s.object.height_m);
    let expected = s.object.mass_kg * GRAVITY_MPS2 * w / (2.0 * h);
    let ramp = Ramp {
        first_n: 0.90,
        increment_n: 0.001,
        steps: 200,
    };
    let onset = onset_force(
        &mut plant,
        &hold_tool(&s, &start),
        ramp,
        |f| push_object([w, h], [-f, 0.0]),
        |before, after| after[2] - before[2] > 1e-6,
    )
    .expect("the box tips");
    println!("tipping onset {onset:.4} N (m_O g w/(2h) = {expected:.4} N)");
    assert!(
        (onset - expected).abs() < 0.05 * expected,
        "onset {onset} vs {expected}"
    );
    let a = plant.pivot_a_m();
    assert!(a[0].hypot(a[1]) < 1e-6, "A did not slide: {a:?}");
    // A few more steps above the threshold: it keeps tipping.
    let theta = plant.state().object()[2];
    for _ in 0..5 {
        plant
            .step(
                &hold_tool(&s, &start),
                &[push_object([w, h], [-onset, 0.0])],
            )
            .unwrap();
    }
    assert!(plant.state().object()[2] > theta);
}

/// (3) A low horizontal push slides the box at F = μ_A m_O g and does not tip it.
#[test]
fn sliding_onset_matches_coulomb() {
    let mut s = Scenario::p0();
    s.floor.mu = 0.3;
    let start = state_with_tool(&s, PARK_C, PI);
    let mut plant = Plant::new(&s, &PlantConfig::default(), start).unwrap();
    let w = s.object.width_m;
    let expected = s.floor.mu * s.object.mass_kg * GRAVITY_MPS2;
    let ramp = Ramp {
        first_n: 0.80,
        increment_n: 0.001,
        steps: 200,
    };
    let onset = onset_force(
        &mut plant,
        &hold_tool(&s, &start),
        ramp,
        |f| push_object([w, 0.01], [-f, 0.0]),
        |before, after| before[0] - after[0] > 1e-7,
    )
    .expect("the box slides");
    // 2 % above the onset the box keeps sliding (the excess force works against ε M/h² only).
    let mut report = None;
    for _ in 0..10 {
        let push = push_object([w, 0.01], [-1.02 * onset, 0.0]);
        report = Some(plant.step(&hold_tool(&s, &start), &[push]).unwrap());
    }
    // Both bottom corners report sliding, with |f_t| = μ_A f_n and f_t opposing the motion (+x).
    let report = report.unwrap();
    let floor: Vec<_> = report
        .contacts
        .iter()
        .filter(|c| matches!(c.pair, ContactPair::FloorObject { .. }) && c.normal_force_n > 1e-3)
        .collect();
    assert!(!floor.is_empty());
    for c in floor {
        assert_eq!(c.mode, ContactMode::Slip, "{c:?}");
        let ratio = c.tangential_force_n / c.normal_force_n;
        assert!((ratio - s.floor.mu).abs() < 1e-6, "f_t/f_n = {ratio}");
    }
    let object = plant.state().object();
    println!(
        "sliding onset {onset:.4} N (μ_A m_O g = {expected:.4} N); after 10 steps at 1.02 × onset x_A = {:.3e} m, θ_O = {:.2e} rad",
        object[0], object[2]
    );
    assert!(
        (onset - expected).abs() < 0.05 * expected,
        "onset {onset} vs {expected}"
    );
    assert!(object[0] < -1e-5, "it keeps sliding");
    assert!(object[2].abs() < 1e-4, "no tipping: θ_O = {}", object[2]);
}

/// (4a) The grasp carries the tool's weight and moment (0.0245 N·m < m_max) without drift.
#[test]
fn grasp_holds_the_tool_weight_without_drift() {
    let s = Scenario::p0();
    // Tool horizontal (θ_T = π/2: the stick points along +x from its tip).
    let start = state_with_tool(&s, PARK_C, PI / 2.0);
    let mut plant = Plant::new(&s, &PlantConfig::default(), start).unwrap();
    let xi0 = plant.grasp_pose();
    // F_ff carries the weight only; the gripper's rotational spring takes the moment.
    let weight = s.tool.mass_kg * GRAVITY_MPS2;
    let cmd = GripperCommand {
        pose: start.gripper(),
        wrench: [0.0, weight, 0.0],
    };
    let mut last = None;
    for _ in 0..20 {
        let report = plant.step(&cmd, &[]).unwrap();
        assert!(!report.grasp_slipping, "{report:?}");
        last = Some(report);
    }
    let report = last.unwrap();
    let xi = plant.grasp_pose();
    let drift = (0..3).map(|k| (xi[k] - xi0[k]).abs()).fold(0.0, f64::max);
    // The grasp moment cancels the weight's moment about S: −(t − s)_W × (0, −m_T g).
    let tool = plant.state().tool();
    let arm = geometry::rotate(tool[2], geometry::sub(s.tool.com_m, s.tool.grasp_m));
    let expected_moment = -geometry::cross(arm, [0.0, -weight]);
    println!(
        "grasp hold: ξ drift {drift:.2e} over 20 steps, wrench {:?} (expected moment {expected_moment:.5} N·m)",
        report.grasp_wrench
    );
    assert!(drift < 1e-9, "ξ drifted by {drift}");
    // Force in Σ_G: the weight's reaction (0, m_T g) seen from the gripper, which the moment
    // has turned by ~0.5 mrad on its rotational spring.
    let expected_force = geometry::rotate(-plant.state().gripper()[2], [0.0, weight]);
    assert!((report.grasp_wrench[0] - expected_force[0]).abs() < 1e-6 * weight);
    assert!((report.grasp_wrench[1] - expected_force[1]).abs() < 1e-6 * weight);
    assert!((report.grasp_wrench[2] - expected_moment).abs() < 1e-3 * expected_moment.abs());
}

/// (4b) A lateral force at the tip turns the tool in the grasp once its moment about S reaches
/// m_max = 2 μ_C F_N r̄ = 0.089 N·m, and not before.
#[test]
fn grasp_slips_in_rotation_at_the_limit_moment() {
    let s = Scenario::p0();
    let start = state_with_tool(&s, PARK_C, PI);
    let mut plant = Plant::new(&s, &PlantConfig::default(), start).unwrap();
    let m_max = plant.grasp_limit()[2];
    let lever = s.tool.grasp_m[1].abs();
    let theta_s0 = plant.grasp_pose()[2];
    let mut onset = None;
    let mut last_stuck_moment = 0.0;
    for k in 0..200 {
        let force = 0.40 + 0.0005 * k as f64;
        let tip_push = ExternalForce {
            body: Body::Tool,
            point_body_m: [0.0, 0.0],
            force_world_n: [force, 0.0],
        };
        let before = plant.grasp_pose()[2];
        let report = plant.step(&hold_tool(&s, &start), &[tip_push]).unwrap();
        if (report.theta_s_rad - before).abs() > 1e-6 {
            onset = Some((force, report));
            break;
        }
        assert!(
            !report.grasp_slipping,
            "slip flagged at {force} N without rotation"
        );
        last_stuck_moment = report.grasp_wrench[2];
        // Interior-point smoothing lets ~1e-10 rad/step through right at the limit surface.
        assert!(
            (report.theta_s_rad - theta_s0).abs() < 1e-7,
            "creep before the onset: {} at {force} N, step {k}: {:?}",
            report.theta_s_rad - theta_s0,
            report.grasp_wrench
        );
    }
    let (force, report) = onset.expect("the grasp slips");
    let moment = force * lever;
    println!(
        "grasp slip onset: F = {force:.4} N at the tip, F|s| = {moment:.5} N·m, last stuck grasp moment {last_stuck_moment:.5} N·m, m_max = {m_max:.5} N·m; slipping wrench {:?}, flag {}",
        report.grasp_wrench, report.grasp_slipping
    );
    assert!((moment - m_max).abs() < 0.1 * m_max, "{moment} vs {m_max}");
    assert!(report.grasp_slipping);
    // While slipping the wrench is on the limit ellipsoid.
    let d = plant.grasp_limit();
    let level: f64 = (0..3)
        .map(|k| (report.grasp_wrench[k] / d[k]).powi(2))
        .sum();
    assert!(
        (level.sqrt() - 1.0).abs() < 1e-3,
        "ellipsoid level {}",
        level.sqrt()
    );
}

/// The P0 command of knot 0: hold the start pose, push with F_ff = (R(θ_G) u_0, 0).
fn p0_plant(theta_s0: f64) -> (Scenario, Plant, GripperCommand) {
    let s = Scenario::p0();
    let start = initial_state(&s, s.task.start_theta_t_rad, theta_s0);
    let plant = Plant::new(&s, &PlantConfig::default(), start).unwrap();
    let cmd = GripperCommand::from_plan(start.gripper(), [0.36229, 1.15902]);
    (s, plant, cmd)
}

/// (5) The same commands give bit-identical histories.
#[test]
fn replay_is_bit_identical() {
    let run = || {
        let (_, mut plant, cmd) = p0_plant(0.05);
        (0..30)
            .map(|_| {
                let r = plant.step(&cmd, &[]).unwrap();
                (r.q.map(f64::to_bits), r.tool_object_normal_n.to_bits())
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(run(), run());
}

/// (6) The P0 start: c on B, ξ = (0, 0, θ_S0); under the knot-0 command the box starts to
/// rotate or at least keeps the tool contact. Also reports the per-step time.
#[test]
fn p0_start_keeps_contact_and_reports_step_time() {
    for theta_s0 in [0.0, 10f64.to_radians()] {
        let (s, plant, _) = p0_plant(theta_s0);
        assert!(tip_to_b_distance_m(&s, plant.state()) < 1e-9);
        let xi = plant.grasp_pose();
        assert!(xi[0].abs() < 1e-12 && xi[1].abs() < 1e-12);
        assert!((xi[2] - theta_s0).abs() < 1e-12);
    }
    let (s, mut plant, cmd) = p0_plant(0.0);
    let mut times = Vec::with_capacity(40);
    let mut report = None;
    for k in 0..40 {
        let t0 = Instant::now();
        let r = plant.step(&cmd, &[]).unwrap();
        times.push(t0.elapsed().as_secs_f64());
        if k % 10 == 0 || k == 39 {
            println!(
                "P0 t = {:.2} s: θ_O = {:.5} rad, tool–object f_n = {:.4} N, θ_S = {:.2e}, A = {:?}, grasp wrench {:?}, contacts {}",
                r.time_s,
                r.q[OBJECT + 2],
                r.tool_object_normal_n,
                r.theta_s_rad,
                r.pivot_a_m,
                r.grasp_wrench,
                r.contacts.len()
            );
        }
        report = Some(r);
    }
    let report = report.unwrap();
    for c in &report.contacts {
        println!(
            "  {:?}: f_n = {:.4} N, f_t = {:.4} N, gap {:.2e} m, {:?}",
            c.pair, c.normal_force_n, c.tangential_force_n, c.gap_m, c.mode
        );
    }
    times.sort_by(f64::total_cmp);
    println!(
        "per-step time: median {:.3} ms, max {:.3} ms over 40 steps",
        1e3 * times[times.len() / 2],
        1e3 * times[times.len() - 1]
    );
    // Units and signs against the planner's knot 0 (reference data, MODEL.md §2.8): the box
    // is exactly at lift-off, so the plant must carry the same forces.
    let force_of = |pair: ContactPair| {
        let c = report
            .contacts
            .iter()
            .find(|c| c.pair == pair)
            .expect("contact present");
        (c.normal_force_n, c.tangential_force_n)
    };
    let (f_n, f_t) = force_of(ContactPair::ToolObject {
        vertex_body: Body::Object,
        vertex: 2,
        edge: 0,
    });
    let (f_ay, f_ax) = force_of(ContactPair::FloorObject { vertex: 0 });
    for (got, knot0) in [
        (f_n, 1.24419),
        (f_t, -0.12076),
        (f_ax, 1.20432),
        (f_ay, 3.27798),
    ] {
        assert!(
            (got - knot0).abs() < 1e-3 * knot0.abs(),
            "{got} vs knot 0 {knot0}"
        );
    }
    let theta_o = report.q[OBJECT + 2];
    assert!(
        theta_o > 1e-4 || report.tool_object_normal_n > 0.02,
        "θ_O = {theta_o}, f_n = {}",
        report.tool_object_normal_n
    );
    assert!(
        tip_to_b_distance_m(&s, plant.state()) < s.tool.tip_width_m / 2.0,
        "B stays on the tip face"
    );
}

/// The offline P0 plan (MODEL.md §2.8), knots every 1.25 s: (θ_O, θ_T, θ_G, u_x, u_y).
fn p0_plan() -> Vec<[f64; 5]> {
    include_str!("../../tests/data/p0_solution.csv")
        .lines()
        .skip(1)
        .map(|line| {
            let v: Vec<f64> = line.split(',').map(|x| x.trim().parse().unwrap()).collect();
            [v[1], v[2], v[3], v[8], v[9]]
        })
        .collect()
}

/// The plan linearly interpolated at time t (held after its end).
fn plan_at(plan: &[[f64; 5]], period_s: f64, t: f64) -> [f64; 5] {
    let x = (t / period_s).max(0.0);
    let k = (x.floor() as usize).min(plan.len() - 2);
    let a = (x - k as f64).min(1.0);
    [0, 1, 2, 3, 4].map(|i| plan[k][i] + a * (plan[k + 1][i] - plan[k][i]))
}

/// Open-loop replay of the P0 plan for the whole 200 s (§3.6: the open-loop controller replays
/// p_S, θ_G and F of the plan, translated so that the tool touches B at t = 0), for the initial
/// grasp errors of D1. Prints the outcomes next to the prototype's (§3.9); asserts only the
/// nominal case (no mismatch: the plant must follow its own idealisation) and that every step
/// solves.
#[test]
fn p0_open_loop_replay_diagnostic() {
    let nominal = open_loop_replay(0.0);
    assert_eq!(nominal.failure, None);
    assert!(
        (nominal.theta_o_end_rad - Scenario::p0().task.goal_theta_o_rad).abs() < 5f64.to_radians()
    );
    for theta_s0_deg in [5.0f64, 10.0, 15.0, -5.0, -10.0] {
        open_loop_replay(theta_s0_deg.to_radians());
    }
}

struct ReplayOutcome {
    failure: Option<Failure>,
    theta_o_end_rad: f64,
}

fn open_loop_replay(theta_s0: f64) -> ReplayOutcome {
    let s = Scenario::p0();
    let plan = p0_plan();
    let period = s.task.knot_period_s;
    let start = initial_state(&s, plan[0][2], theta_s0);
    let mut plant = Plant::new(&s, &PlantConfig::default(), start).unwrap();
    let mut monitor = FailureMonitor::new(plant.pivot_a_m());
    let h = plant.config().step_s;
    let steps = (period * (plan.len() - 1) as f64 / h).round() as usize;
    let plan_grasp = |theta_o: f64, theta_t: f64| {
        let b = geometry::to_world([0.0, 0.0, theta_o], [s.object.width_m, s.object.height_m]);
        geometry::add(b, geometry::rotate(theta_t, s.tool.grasp_m))
    };
    let g0 = start.gripper();
    let offset = geometry::sub([g0[0], g0[1]], plan_grasp(plan[0][0], plan[0][1]));
    let (mut slip_steps, mut reduced, mut max_iterations) = (0, 0, 0);
    let mut first_failure_line = None;
    for k in 0..steps {
        // The command of the step [t, t + h] is the plan at its end.
        let [theta_o, theta_t, theta_g, ux, uy] = plan_at(&plan, period, (k + 1) as f64 * h);
        let g = geometry::add(plan_grasp(theta_o, theta_t), offset);
        let cmd = GripperCommand::from_plan([g[0], g[1], theta_g], [ux, uy]);
        let report = plant.step(&cmd, &[]).unwrap();
        slip_steps += usize::from(report.grasp_slipping);
        reduced += usize::from(report.solver_reduced_accuracy);
        max_iterations = max_iterations.max(report.solver_iterations);
        let reference = plan_at(&plan, period, report.time_s)[0];
        let had_failed = monitor.failure().is_some();
        monitor.observe(&report, reference, s.task.goal_theta_o_rad);
        if !had_failed && monitor.failure().is_some() {
            first_failure_line = Some(format!(
                "θ_O = {:.2}° (ref {:.2}°), f_n = {:.3} N, θ_S = {:.2}°, |B − c| = {:.1} mm",
                report.q[OBJECT + 2].to_degrees(),
                reference.to_degrees(),
                report.tool_object_normal_n,
                report.theta_s_rad.to_degrees(),
                1e3 * tip_to_b_distance_m(&s, plant.state()),
            ));
        }
    }
    let end = plant.state();
    println!(
        "open loop θ_S0 = {:+.0}°: θ_O(200 s) = {:.2}°, θ_S(200 s) = {:.2}°, A moved {:.2} mm, grasp slipping in {slip_steps} steps, solver: ≤ {max_iterations} iterations, {reduced} reduced-accuracy steps; failure {:?} {}",
        theta_s0.to_degrees(),
        end.object()[2].to_degrees(),
        plant.grasp_pose()[2].to_degrees(),
        1e3 * plant.pivot_a_m()[0].hypot(plant.pivot_a_m()[1]),
        monitor.failure(),
        first_failure_line.unwrap_or_default()
    );
    ReplayOutcome {
        failure: monitor.failure(),
        theta_o_end_rad: end.object()[2],
    }
}

/// Bad inputs are typed errors that leave the state untouched; absurd forces never panic.
#[test]
fn bad_inputs_are_errors_and_never_corrupt_the_state() {
    let (_, mut plant, cmd) = p0_plant(0.0);
    let before = *plant.state();
    let mut bad = cmd;
    bad.wrench[1] = f64::NAN;
    assert!(matches!(
        plant.step(&bad, &[]),
        Err(PlantError::InvalidInput { .. })
    ));
    let nan_push = push_object([f64::INFINITY, 0.0], [1.0, 0.0]);
    assert!(matches!(
        plant.step(&cmd, &[nan_push]),
        Err(PlantError::InvalidInput { .. })
    ));
    assert_eq!(*plant.state(), before);
    for huge in [1e6, 1e30, 1e300] {
        match plant.step(&cmd, &[push_object([0.05, 0.15], [0.0, -huge])]) {
            Ok(report) => assert!(report.q.iter().all(|v| v.is_finite())),
            Err(e) => println!("push of {huge:e} N: {e}"),
        }
        assert!(plant.state().q.iter().all(|v| v.is_finite()));
    }
    let s = Scenario::p0();
    let config = PlantConfig {
        step_s: -1.0,
        ..PlantConfig::default()
    };
    assert!(matches!(
        Plant::new(&s, &config, before),
        Err(PlantError::InvalidConfig {
            field: "step_s",
            ..
        })
    ));
    let mut s_bad = s.clone();
    s_bad.tool.grasp_m = [0.0, 0.0];
    assert!(matches!(
        Plant::new(&s_bad, &PlantConfig::default(), before),
        Err(PlantError::ToolShape(
            crate::tool::ToolShapeError::ZeroGraspVector
        ))
    ));
    let mut nan_state = before;
    nan_state.q[4] = f64::NAN;
    assert!(matches!(
        Plant::new(&s, &PlantConfig::default(), nan_state),
        Err(PlantError::InvalidState { .. })
    ));
}

/// Every catalogue tool (incl. the bevelled T2 and the wide T4) builds, starts with c on B and
/// steps under the P0 knot-0 push.
#[test]
fn catalogue_tools_start_on_b_and_step() {
    for tool in ["T1", "T2", "T3", "T4"] {
        let s = Scenario::from_toml_str(&format!("tool = \"{tool}\"")).unwrap();
        let theta_g0 = s.task.start_theta_t_rad - s.tool.gamma_rad;
        let start = initial_state(&s, theta_g0, 0.0);
        assert!(tip_to_b_distance_m(&s, &start) < 1e-12);
        let mut plant = Plant::new(&s, &PlantConfig::default(), start).unwrap();
        let xi = plant.grasp_pose();
        assert!(xi.iter().all(|v| v.abs() < 1e-12), "{tool}: ξ = {xi:?}");
        let cmd = GripperCommand::from_plan(start.gripper(), [0.36229, 1.15902]);
        for _ in 0..5 {
            let report = plant.step(&cmd, &[]).unwrap();
            assert!(report.q.iter().all(|v| v.is_finite()));
        }
    }
}

/// The tip face the plant collides with is the tip plane the mechanics assume: for every
/// catalogue tool and a tilted box, with the mechanics' knot (θ_O, θ_T) placed in the plant
/// (tip centre c on B), the plant's tool edge 0 passes through the mechanics' B along
/// R(θ_T) x_T with B between its ends, and the plant's grasp point is the mechanics' S.
#[test]
fn plant_tip_face_is_the_mechanics_tip_plane() {
    use crate::mechanics::{knot_points, NV, TH_G, TH_O, TH_T};
    for tool in ["T1", "T2", "T3", "T4"] {
        let s = Scenario::from_toml_str(&format!("tool = \"{tool}\"")).unwrap();
        let p = s.model_params();
        let (theta_o, theta_t) = (0.3, 2.4);
        let mut z = [0.0; NV];
        z[TH_O] = theta_o;
        z[TH_T] = theta_t;
        z[TH_G] = theta_t - p.theta_s_rad - p.tool_gamma_rad;
        assert_eq!(s.object.pivot_m, [0.0, 0.0]); // knot_points puts A at the origin
        let knot = knot_points(&p, &z);
        let object = [s.object.pivot_m[0], s.object.pivot_m[1], theta_o];
        let mut state = initial_state(&s, z[TH_G], p.theta_s_rad);
        state.set_block(OBJECT, object);
        state.set_block(TOOL, [knot.vertex_m[0], knot.vertex_m[1], theta_t]);
        let plant = Plant::new(&s, &PlantConfig::default(), state).unwrap();
        let [v0, v1, ..] = plant.tool_polygon_world();
        let along = geometry::rotate(theta_t, [1.0, 0.0]);
        let (to_v0, to_v1) = (
            geometry::sub(v0, knot.vertex_m),
            geometry::sub(v1, knot.vertex_m),
        );
        // On the line of P through B, on either side of B, centred on it.
        assert!(geometry::cross(along, to_v0).abs() < 1e-15, "{tool}");
        assert!(geometry::cross(along, to_v1).abs() < 1e-15, "{tool}");
        assert!(geometry::dot(along, to_v0) > 0.0 && geometry::dot(along, to_v1) < 0.0);
        assert!(
            geometry::norm(geometry::add(to_v0, to_v1)) < 1e-15,
            "{tool}"
        );
        let tool_pose = plant.state().tool();
        let grasp = geometry::to_world(tool_pose, plant.tool_geometry().grasp_m);
        assert!(
            geometry::norm(geometry::sub(grasp, knot.grasp_m)) < 1e-15,
            "{tool}"
        );
        // The object's B in the plant is the mechanics' B.
        let b_plant = plant.object_polygon_world()[2];
        assert!(
            geometry::norm(geometry::sub(b_plant, knot.vertex_m)) < 1e-15,
            "{tool}"
        );
    }
}
