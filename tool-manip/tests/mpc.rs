//! The MPC (9) on P0: fixed structure and exact derivatives, the first step against the plan,
//! warm against cold, a closed-loop-like sequence, faults and the 10° in-grasp rotation.

use std::time::Duration;

use ipopt::fd::{check_gradient, check_hessian, check_jacobian, FdOptions};
use ipopt::Nlp;
use tool_manip::mechanics::{balance_residuals, NR, NV, TH_G, TH_O, TH_T, U_X, U_Y};
use tool_manip::mpc::{
    CommandSource, MpcController, MpcMeasurement, MpcNlp, MpcOptions, MpcParameters, MpcStatus,
    MpcStep, SLACKS,
};
use tool_manip::planar::{add, rotate};
use tool_manip::planner::Reference;
use tool_manip::planner::{plan, Plan, PlannerOptions};
use tool_manip::rng::Rng;
use tool_manip::scenario::Scenario;

const PERIOD_S: f64 = 0.5;

fn p0_plan() -> (Scenario, Plan) {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).expect("P0 plans");
    (s, p)
}

/// `options` on MUMPS, whatever the process default: the tests that count MUMPS's analyses.
fn on_mumps(mut options: MpcOptions) -> MpcOptions {
    options
        .solver
        .extra
        .push(("kkt_solver".to_owned(), "mumps".into()));
    options
}

fn controller(s: &Scenario, p: &Plan, options: MpcOptions) -> MpcController {
    MpcController::new(s, Reference::new(p), options).expect("MPC builds")
}

/// The measurement of a knot: the object where the knot has it, the gripper at θ_G.
fn measurement_of(s: &Scenario, z: &[f64], theta_s_rad: f64) -> MpcMeasurement {
    MpcMeasurement::from_sensors(
        z[TH_O],
        z[TH_G],
        theta_s_rad,
        s.tool.gamma_rad,
        [s.object.width_m, s.object.height_m],
        s.object.pivot_m,
    )
}

fn assert_command_ok(s: &Scenario, step: &MpcStep) {
    let c = &step.command;
    assert!(
        c.pose.iter().chain(&c.wrench).all(|v| v.is_finite()),
        "{step:?}"
    );
    // |R(θ_G) u| ≤ √2 u_max when |u_x|, |u_y| ≤ u_max.
    let force = c.wrench[0].hypot(c.wrench[1]);
    assert!(
        force <= std::f64::consts::SQRT_2 * s.grasp.u_max_n + 1e-9,
        "{step:?}"
    );
    assert_eq!(c.wrench[2], 0.0);
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

#[test]
fn structure_is_fixed_and_derivatives_match_finite_differences() {
    let s = Scenario::p0();
    let with_offset = MpcOptions {
        contact_offset: true,
        ..MpcOptions::default()
    };
    let nominal = MpcNlp::new(&s, &MpcOptions::default()).unwrap();
    assert_eq!(nominal.jacobian_sparsity().nnz(), 46 * 160 + 6 + 4 * 159);
    let mut nlp = MpcNlp::new(&s, &with_offset).unwrap();
    assert_eq!(nlp.num_variables(), 1444);
    assert_eq!(nlp.num_constraints(), 2560);
    let (jac, hess) = (nlp.jacobian_sparsity(), nlp.hessian_sparsity());
    // 47 per knot: E6's f_n entry (s_x − d̂) stays in the pattern for the contact offset d̂,
    // which MODEL.md's T1 count (46, s_x = 0) drops.
    assert_eq!(jac.nnz(), 47 * 160 + 6 + 4 * 159);
    assert_eq!(hess.as_ref().map(|h| h.nnz()), Some(12 * 160));
    let mut rng = Rng::new(11);
    for _ in 0..3 {
        nlp.set_parameters(&random_parameters(&mut rng, 160))
            .unwrap();
        assert_eq!(nlp.jacobian_sparsity(), jac);
        assert_eq!(nlp.hessian_sparsity(), hess);
    }

    let short = MpcOptions {
        horizon_knots: 10,
        ..with_offset.clone()
    };
    let mut nlp = MpcNlp::new(&s, &short).unwrap();
    let opts = FdOptions::default();
    for _ in 0..3 {
        nlp.set_parameters(&random_parameters(&mut rng, 10))
            .unwrap();
        let x = random_point(&mut rng, 10);
        let lambda: Vec<f64> = (0..nlp.num_constraints())
            .map(|_| rng.uniform(-2.0, 2.0))
            .collect();
        let grad = check_gradient(&mut nlp, &x, &opts).unwrap();
        let jac = check_jacobian(&mut nlp, &x, &opts).unwrap();
        let hess = check_hessian(&mut nlp, &x, 0.7, &lambda, &opts).unwrap();
        for (what, r) in [("gradient", &grad), ("jacobian", &jac), ("hessian", &hess)] {
            assert!(r.passed(), "{what}: {r:?}");
            println!(
                "FD {what}: {} entries, max error {:.2e}, {} outside the pattern",
                r.entries_checked,
                r.max_abs_error,
                r.outside_pattern.len()
            );
        }
    }
}

fn random_parameters(rng: &mut Rng, knots: usize) -> MpcParameters {
    let theta_g = rng.uniform(1.5, 4.0);
    let theta_s = rng.uniform(-0.2, 0.2);
    MpcParameters {
        measurement: MpcMeasurement::from_sensors(
            rng.uniform(-0.05, 1.0),
            theta_g,
            theta_s,
            0.0,
            [rng.uniform(0.08, 0.12), rng.uniform(0.13, 0.17)],
            [rng.uniform(-0.01, 0.01), 0.0],
        )
        .with_contact_offset(rng.uniform(-5e-3, 5e-3))
        .with_object_mass_ratio(rng.uniform(0.5, 1.8)),
        reference_theta_o_rad: (0..knots).map(|_| rng.uniform(0.0, 1.0)).collect(),
    }
}

fn random_point(rng: &mut Rng, knots: usize) -> Vec<f64> {
    let mut x = Vec::with_capacity(NV * knots + SLACKS);
    for _ in 0..knots {
        let theta_o = rng.uniform(-0.1, 1.1);
        let theta_t = theta_o + rng.uniform(1.6, 3.0);
        x.extend([
            theta_o,
            theta_t,
            theta_t - rng.uniform(-0.3, 0.3),
            rng.uniform(-3.0, 3.0),
            rng.uniform(0.0, 5.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(0.5, 3.0),
            rng.uniform(-3.0, 3.0),
            rng.uniform(-3.0, 3.0),
        ]);
    }
    x.extend((0..SLACKS).map(|_| rng.uniform(0.0, 0.1)));
    x
}

#[test]
fn first_step_on_the_plan_follows_the_plan() {
    let (s, p) = p0_plan();
    let mut mpc = controller(&s, &p, MpcOptions::default());
    let step = mpc.step(0.0, measurement_of(&s, &p.knots[0], 0.0));
    println!(
        "t = 0: {:?}, {} iterations, {:.1} ms, cost {:?}",
        step.status,
        step.iterations,
        step.solve_time_s * 1e3,
        step.cost
    );
    assert!(matches!(step.status, MpcStatus::Solved(_)), "{step:?}");
    assert!(!step.fallback && step.source == CommandSource::Solution);
    let knot = step.knot.unwrap();
    let planned = Reference::new(&p).at(PERIOD_S);
    assert!(
        (knot[TH_O] - planned[TH_O]).abs() < 1e-3,
        "{knot:?} vs {planned:?}"
    );
    assert!(step.slacks_rad.iter().all(|&v| v < 1e-6), "{step:?}");
    assert_command_ok(&s, &step);
    assert!((step.command.pose[2] - knot[TH_G]).abs() < 1e-12);
    assert!(knot[U_X].abs() <= s.grasp.u_max_n && knot[U_Y].abs() <= s.grasp.u_max_n);
}

/// Step t = 0.5 s solved warm (after the step at t = 0) and cold (a fresh controller).
fn warm_and_cold(s: &Scenario, p: &Plan, options: MpcOptions) -> (MpcStep, MpcStep) {
    let mut warm = controller(s, p, options.clone());
    let first = warm.step(0.0, measurement_of(s, &p.knots[0], 0.0));
    assert!(!first.fallback, "{first:?}");
    let measured = measurement_of(s, &first.knot.unwrap(), 0.0);
    let w = warm.step(PERIOD_S, measured);
    let c = controller(s, p, options).step(PERIOD_S, measured);
    assert!(w.warm_started && !c.warm_started);
    assert!(!w.fallback && !c.fallback, "{w:?}\n{c:?}");
    (w, c)
}

#[test]
fn warm_start_reaches_the_cold_optimum_in_fewer_iterations_and_reuses_mumps() {
    let (s, p) = p0_plan();
    // To a tight tolerance both reach the same point, so the objectives agree.
    let mut tight = on_mumps(MpcOptions::default());
    tight.solver.tol = 1e-10;
    let (w, c) = warm_and_cold(&s, &p, tight);
    let (jw, j_star) = (w.objective.unwrap(), c.objective.unwrap());
    println!(
        "tol 1e-10: warm {} iterations J {jw:.12}, cold {} iterations J {j_star:.12}, rel {:.1e}",
        w.iterations,
        c.iterations,
        (jw - j_star).abs() / j_star
    );
    assert!((jw - j_star).abs() <= 1e-6 * j_star, "{jw} vs {j_star}");
    assert!(w.iterations < c.iterations);

    // With the defaults (tol 1e-6) each stops at its own barrier parameter: the objective
    // is biased by ~μ per active bound, more for the cold solve (μ ends near 1e-6) than for
    // the warm one (μ starts at 1e-8). Both are within 2e-4 of J*; the warm one is closer.
    let (w, c) = warm_and_cold(&s, &p, on_mumps(MpcOptions::default()));
    let (jw, jc) = (w.objective.unwrap(), c.objective.unwrap());
    println!(
        "defaults: warm {} iterations {:.1} ms J {jw:.10} (rel to J* {:.1e}); cold {} iterations {:.1} ms J {jc:.10} (rel {:.1e}); MUMPS analyses reused (warm) {}",
        w.iterations,
        w.solve_time_s * 1e3,
        (jw - j_star) / j_star,
        c.iterations,
        c.solve_time_s * 1e3,
        (jc - j_star) / j_star,
        w.mumps_analyses_reused()
    );
    assert!((jc - j_star).abs() < 2e-4 * j_star, "cold {jc} vs {j_star}");
    assert!(
        (jw - j_star).abs() <= (jc - j_star).abs(),
        "warm {jw} vs {j_star}"
    );
    assert!(w.iterations < c.iterations, "{w:?}\n{c:?}");
    let stats = w.stats.as_ref().unwrap();
    assert!(stats.reoptimized);
    assert!(w.mumps_analyses_reused() >= 1, "{stats:?}");
    assert_eq!(stats.mumps_analyses, 0, "{stats:?}");
}

#[test]
fn twenty_steps_along_the_plan_all_succeed() {
    let (s, p) = p0_plan();
    let mut mpc = controller(&s, &p, on_mumps(MpcOptions::default()));
    let mut rng = Rng::new(2023);
    let mut measured = measurement_of(&s, &p.knots[0], 0.0);
    let (mut times, mut iterations) = (Vec::new(), Vec::new());
    for k in 0..20 {
        let step = mpc.step(k as f64 * PERIOD_S, measured);
        assert!(
            !step.fallback && matches!(step.status, MpcStatus::Solved(_)),
            "step {k}: {step:?}"
        );
        assert_command_ok(&s, &step);
        if k > 0 {
            assert!(step.warm_started && step.mumps_analyses_reused() >= 1);
        }
        times.push(step.solve_time_s * 1e3);
        iterations.push(step.iterations as f64);
        let z = step.knot.unwrap();
        measured = MpcMeasurement::from_sensors(
            z[TH_O] + rng.gaussian(1e-3),
            z[TH_G] + rng.gaussian(1e-3),
            rng.gaussian(2e-3),
            s.tool.gamma_rad,
            [0.1 + rng.gaussian(1e-3), 0.15 + rng.gaussian(1e-3)],
            [rng.gaussian(5e-4), 0.0],
        );
    }
    let max = |v: &[f64]| v.iter().copied().fold(f64::MIN, f64::max);
    println!(
        "20 steps: solve time median {:.1} ms, max {:.1} ms (first, cold: {:.1} ms); iterations median {}, max {} (first: {})",
        median(times[1..].to_vec()),
        max(&times[1..]),
        times[0],
        median(iterations[1..].to_vec()),
        max(&iterations[1..]),
        iterations[0]
    );
}

#[test]
fn faults_fall_back_to_finite_commands() {
    let (s, p) = p0_plan();
    let mut mpc = controller(&s, &p, MpcOptions::default());
    let good = measurement_of(&s, &p.knots[0], 0.0);

    // Nothing solved yet, NaN measurement: hold the plan's pose.
    let nan = MpcMeasurement {
        theta_o_rad: f64::NAN,
        ..good
    };
    let step = mpc.step(0.0, nan);
    assert!(step.fallback && step.source == CommandSource::HoldReferencePose);
    assert_eq!(step.status, MpcStatus::InvalidMeasurement("theta_o_rad"));
    assert_command_ok(&s, &step);

    // Nothing solved yet, deadline: hold the measured pose with zero feed-forward.
    mpc.set_deadline(Some(Duration::from_micros(1))).unwrap();
    let step = mpc.step(0.0, good);
    assert_eq!(step.status, MpcStatus::DeadlineExceeded, "{step:?}");
    assert!(step.fallback && step.source == CommandSource::HoldMeasuredPose);
    assert_eq!(step.command.wrench, [0.0; 3]);
    assert_command_ok(&s, &step);

    mpc.set_deadline(MpcOptions::default().deadline).unwrap();
    let solved = mpc.step(0.0, good);
    assert!(!solved.fallback, "{solved:?}");
    let (previous, _) = mpc.last_solution().unwrap();
    let previous = previous.to_vec();
    let measured = measurement_of(&s, &solved.knot.unwrap(), 0.0);

    // Deadline after a solution: the previous solution shifted by one knot.
    mpc.set_deadline(Some(Duration::from_micros(1))).unwrap();
    let step = mpc.step(PERIOD_S, measured);
    assert_eq!(step.status, MpcStatus::DeadlineExceeded);
    assert_eq!(
        step.source,
        CommandSource::PreviousSolution { knots_shifted: 1 }
    );
    assert_eq!(step.knot.unwrap()[..], previous[NV..2 * NV]);
    assert_command_ok(&s, &step);
    mpc.set_deadline(MpcOptions::default().deadline).unwrap();

    // Iteration budget: the previous solution shifted by two knots.
    mpc.set_max_iterations(1).unwrap();
    let step = mpc.step(2.0 * PERIOD_S, measured);
    assert_eq!(step.status, MpcStatus::IterationBudgetExceeded, "{step:?}");
    assert_eq!(step.iterations, 1, "{step:?}");
    // One iteration from a shifted start leaves rows violated, and they are named.
    assert!(
        step.worst_rows
            .iter()
            .all(|r| r.row.contains(" at knot ") || r.row.starts_with("rate of")),
        "{:?}",
        step.worst_rows
    );
    assert!(step.fallback);
    assert_eq!(
        step.source,
        CommandSource::PreviousSolution { knots_shifted: 2 }
    );
    assert_eq!(step.knot.unwrap()[..], previous[2 * NV..3 * NV]);
    assert_command_ok(&s, &step);

    // NaN after a solution: the previous solution, never a NaN command.
    let step = mpc.step(
        3.0 * PERIOD_S,
        MpcMeasurement {
            size_m: [f64::NAN, 0.15],
            ..measured
        },
    );
    assert_eq!(step.status, MpcStatus::InvalidMeasurement("size_m"));
    assert!(matches!(
        step.source,
        CommandSource::PreviousSolution { .. }
    ));
    assert_command_ok(&s, &step);
    let step = mpc.step(f64::NAN, measured);
    assert_eq!(step.status, MpcStatus::InvalidMeasurement("time_s"));
    assert_command_ok(&s, &step);
    for ratio in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let step = mpc.step(3.0 * PERIOD_S, measured.with_object_mass_ratio(ratio));
        assert_eq!(
            step.status,
            MpcStatus::InvalidMeasurement("object_mass_ratio"),
            "{ratio}"
        );
        assert_command_ok(&s, &step);
    }

    // Recovery: the limit lifted, the next step solves warm from the old solution.
    mpc.set_max_iterations(MpcOptions::default().solver.max_iter)
        .unwrap();
    let z3 = previous[3 * NV..4 * NV].to_vec();
    let step = mpc.step(4.0 * PERIOD_S, measurement_of(&s, &z3, 0.0));
    assert!(!step.fallback && step.warm_started, "{step:?}");
    assert!(mpc.set_max_iterations(0).is_err());
}

#[test]
fn ten_degree_in_grasp_rotation_is_compensated_by_the_gripper() {
    let (s, p) = p0_plan();
    let reference = Reference::new(&p);
    let theta_s = 10f64.to_radians();
    let start = p.knots[0];
    for sign in [1.0, -1.0] {
        let slip = sign * theta_s;
        let mut mpc = controller(&s, &p, MpcOptions::default());
        // The gripper is where the plan put it; the tool turned by θ_S in the grasp.
        let mut measured = measurement_of(&s, &start, slip);
        let mut t = 0.0;
        let mut steps = Vec::new();
        for _ in 0..12 {
            let step = mpc.step(t, measured);
            assert!(!step.fallback, "θ_S = {slip}: {step:?}");
            assert_command_ok(&s, &step);
            let z = step.knot.unwrap();
            measured = measurement_of(&s, &z, slip);
            steps.push(step);
            t += PERIOD_S;
        }
        let planned = |k: usize| reference.at((k + 1) as f64 * PERIOD_S)[TH_T];
        for (k, step) in steps.iter().enumerate().take(4) {
            println!(
                "θ_S = {slip:+.4}: step {k}: θ_G,cmd {:.4}, θ_T,plan − θ_S {:.4}, slacks {:?}, {} iterations",
                step.command.pose[2],
                planned(k) - slip,
                step.slacks_rad,
                step.iterations
            );
        }
        let first = &steps[0];
        let delta_t = mpc.nlp().rate_bounds_rad()[1];
        if sign > 0.0 {
            // δ = 110° is inside G1: no slack; θ_T returns to the plan at the rate bound.
            assert!(first.slacks_rad.iter().all(|&v| v < 1e-6), "{first:?}");
            let moved = first.command.pose[2] - start[TH_G];
            assert!((moved + delta_t).abs() < 1e-3, "moved {moved}");
        } else {
            // δ = 90° is outside G1: the elastic first step is what keeps this feasible.
            let sigma_t = first.slacks_rad[2] + first.slacks_rad[3];
            assert!(sigma_t > 0.1, "{first:?}");
            let error = first.command.pose[2] - (planned(0) - slip);
            assert!(error.abs() < 0.02, "first step off by {error}");
        }
        let last = steps.len() - 1;
        let error = steps[last].command.pose[2] - (planned(last) - slip);
        assert!(error.abs() < 0.02, "θ_S = {slip}: still off by {error} rad");
    }
}

#[test]
fn row_and_variable_counts_per_knot_match_the_layout() {
    let s = Scenario::p0();
    let nlp = MpcNlp::new(&s, &MpcOptions::default()).unwrap();
    let layout = nlp.layout();
    assert_eq!(layout.rate_row(0, 0), NR * 160);
    assert_eq!(layout.slack_var(0), NV * 160);
    assert_eq!(layout.knot_var(1, U_Y), NV + U_Y);
    assert_eq!(layout.knot_row(2, 0), 2 * NR);
    let (lo, up) = nlp.row_bounds();
    let rate = nlp.rate_bounds_rad();
    assert!((rate[0] - 0.006).abs() < 1e-15 && (rate[1] - 0.024).abs() < 1e-15);
    assert_eq!(
        (lo[layout.rate_row(5, 1)], up[layout.rate_row(5, 1)]),
        (-rate[1], rate[1])
    );
}

/// MODEL.md §2.12's ρ_σ = 1e3 is below the first θ_O rate row's multiplier once the object
/// lags by more than ~0.17 rad (2 q_M Σ_k |θ_O,k − θ̄_O,k| with the lag closing at
/// 0.003 rad per knot): the elastic row then "moves" θ_O faster than the object can, and
/// the command jumps. A large ρ_σ keeps the slack for infeasible measurements only.
#[test]
fn a_large_lag_is_cut_short_through_the_slack_unless_rho_sigma_is_large() {
    let (s, p) = p0_plan();
    let reference = Reference::new(&p);
    let t = 60.0;
    let mut lagging = measurement_of(&s, &reference.at(t), 0.0);
    lagging.theta_o_rad -= 0.3;
    for (rho, slack_used) in [(1e3, true), (1e5, false)] {
        let options = MpcOptions {
            slack_weight: rho,
            ..MpcOptions::default()
        };
        let mut mpc = controller(&s, &p, options);
        let rate = mpc.nlp().rate_bounds_rad()[0];
        let step = mpc.step(t, lagging);
        let advance = step.knot.unwrap()[TH_O] - lagging.theta_o_rad;
        println!(
            "ρ_σ = {rho:e}: θ_O,t+1 − θ̂_O = {advance:.4} rad (rate bound {rate}), slacks {:?}",
            step.slacks_rad
        );
        assert!(!step.fallback, "{step:?}");
        assert_eq!(step.slacks_rad[1] > 0.01, slack_used, "{step:?}");
        assert_eq!(advance > 2.0 * rate, slack_used);
    }
}

/// Before any solution exists, a solve stopped by its iteration budget leaves its last
/// iterate as the next warm start: with budgets too small to converge in one step, the MPC
/// keeps converging across steps (never restarting cold) to the optimum an unlimited solve
/// finds. Once a solution exists, a stopped step falls back to it and the next starts from it.
#[test]
fn a_budget_stopped_solve_is_continued_warm_by_the_next_step() {
    let (s, p) = p0_plan();
    let start = p.knots[0];
    // A 10° jump of θ_S from the plan: more than 3 iterations from the plan's knots.
    let jumped = measurement_of(&s, &start, 10f64.to_radians());
    let mut tight = MpcOptions::default();
    tight.solver.cold_max_iter = 3;
    tight.solver.max_iter = 3;
    let mut mpc = controller(&s, &p, tight);
    let first = mpc.step(0.0, jumped);
    assert_eq!(
        first.status,
        MpcStatus::IterationBudgetExceeded,
        "{first:?}"
    );
    assert!(!first.warm_started && first.fallback);
    println!("worst rows after 3 iterations: {:?}", first.worst_rows);
    let names_a_row = |r: &tool_manip::horizon::RowViolation| {
        r.row.contains(" at knot ") || r.row.starts_with("rate of")
    };
    assert!(!first.worst_rows.is_empty());
    assert!(first.worst_rows.iter().all(names_a_row));
    let mut stopped = 1;
    let mut solved = None;
    for _ in 0..60 {
        // Re-solves of the same time: each continues from the previous iterate.
        let step = mpc.step(0.0, jumped);
        assert!(step.warm_started, "{step:?}");
        assert!(step.iterations <= 3, "{step:?}");
        assert_command_ok(&s, &step);
        if step.status != MpcStatus::IterationBudgetExceeded {
            solved = Some(step);
            break;
        }
        stopped += 1;
    }
    let solved = solved.expect("converges within 60 steps of 3 iterations");
    println!("{stopped} budget-stopped steps, then {:?}", solved.status);
    assert!(matches!(solved.status, MpcStatus::Solved(_)), "{solved:?}");
    let mut fresh = controller(&s, &p, MpcOptions::default());
    let direct = fresh.step(0.0, jumped);
    let (a, b) = (solved.objective.unwrap(), direct.objective.unwrap());
    assert!((a - b).abs() <= 1e-3 * b.abs().max(1.0), "{a} vs {b}");

    // With a solution, a stopped step falls back to it, shifted.
    let step = mpc.step(PERIOD_S, measurement_of(&s, &start, 0.0));
    if step.status == MpcStatus::IterationBudgetExceeded {
        assert_eq!(
            step.source,
            CommandSource::PreviousSolution { knots_shifted: 1 }
        );
    }
}

/// The restoring-phase bound: knots whose reference is past the balance angle atan(ŵ/ĥ)
/// get |m_G| ≤ restoring_moment_max_nm, the others moment_max_nm; without a tipping bound
/// it is refused, naming the field.
#[test]
fn restoring_moment_bound_applies_past_the_balance_angle_only() {
    let s = Scenario::p0();
    let options = MpcOptions {
        horizon_knots: 10,
        moment_max_nm: Some(0.04),
        restoring_moment_max_nm: Some(0.002),
        ..MpcOptions::default()
    };
    let mut nlp = MpcNlp::new(&s, &options).unwrap();
    let mut rng = Rng::new(3);
    let mut p = random_parameters(&mut rng, 10);
    p.measurement.size_m = [0.1, 0.15];
    p.measurement.contact_offset_m = 0.0;
    let balance = (0.1f64 / 0.15).atan();
    p.reference_theta_o_rad = (0..10).map(|k| balance + 0.1 * (k as f64 - 4.5)).collect();
    nlp.set_parameters(&p).unwrap();
    let (lo, up) = nlp.row_bounds();
    for k in 0..10 {
        let row = NR * k + tool_manip::mechanics::ROW_E6;
        let m = if p.reference_theta_o_rad[k] > balance {
            0.002
        } else {
            0.04
        };
        assert_eq!((lo[row], up[row]), (-m, m), "knot {k}");
    }
    let bad = MpcOptions {
        moment_max_nm: None,
        ..options.clone()
    };
    let e = MpcNlp::new(&s, &bad).err().unwrap().to_string();
    assert!(e.contains("restoring_moment_max_nm"), "{e}");
    let too_big = MpcOptions {
        restoring_moment_max_nm: Some(0.05),
        ..options
    };
    assert!(MpcNlp::new(&s, &too_big).is_err());
}

/// B 4 mm along the tip face from c (x_T): the MPC's knots balance the tool as it now sits,
/// S and T 4 mm further along −x_T from B, which the nominal tool does not; the command puts
/// the grasp centre there; and a later step with B back at c re-optimises the same problem.
#[test]
fn a_contact_offset_is_planned_with_and_commanded() {
    let (s, p) = p0_plan();
    let offset_m = 4e-3;
    let refused = MpcNlp::new(&s, &MpcOptions::default())
        .unwrap()
        .set_parameters(&MpcParameters {
            measurement: measurement_of(&s, &p.knots[0], 0.0).with_contact_offset(offset_m),
            reference_theta_o_rad: vec![0.0; 160],
        })
        .unwrap_err();
    assert!(
        refused.to_string().contains("contact_offset_m"),
        "{refused}"
    );
    let options = MpcOptions {
        contact_offset: true,
        ..MpcOptions::default()
    };
    let mut mpc = controller(&s, &p, options);
    let measured = measurement_of(&s, &p.knots[0], 0.0).with_contact_offset(offset_m);
    let step = mpc.step(0.0, measured);
    assert!(!step.fallback, "{step:?}");
    let z: [f64; NV] = step.knot.unwrap();
    let mut shifted = s.model_params();
    shifted.tool_grasp_m[0] -= offset_m;
    shifted.tool_com_m[0] -= offset_m;
    let with = balance_residuals(&shifted, &z).max_abs();
    let without = balance_residuals(&s.model_params(), &z).max_abs();
    assert!(with < 1e-6 && without > 1e-3, "{with} vs {without}");

    let b = add(
        s.object.pivot_m,
        rotate(z[TH_O], [s.object.width_m, s.object.height_m]),
    );
    let grasp = add(b, rotate(z[TH_T], shifted.tool_grasp_m));
    let c = &step.command.pose;
    assert!((c[0] - grasp[0]).abs() < 1e-12 && (c[1] - grasp[1]).abs() < 1e-12);

    let back = mpc.step(PERIOD_S, measurement_of(&s, &z, 0.0));
    assert!(!back.fallback && back.warm_started, "{back:?}");
}
