//! The native KKT solver (ipopt's `kkt_solver native`) gives the same answers
//! as MUMPS on the project's problems: P0's trajectory optimisation and a
//! sequence of warm MPC steps, with every fallback to MUMPS counted.

use ipopt::{KktSolver, OptionValue};
use tool_manip::mechanics::{TH_G, TH_O};
use tool_manip::mpc::{MpcController, MpcMeasurement, MpcOptions, MpcStep};
use tool_manip::planner::{plan, Plan, PlannerOptions, Reference};
use tool_manip::rng::Rng;
use tool_manip::scenario::Scenario;

fn kkt(name: &str) -> Vec<(String, OptionValue)> {
    vec![("kkt_solver".to_owned(), name.into())]
}

fn p0_with(name: &str) -> Plan {
    let options = PlannerOptions {
        extra: kkt(name),
        ..PlannerOptions::default()
    };
    plan(&Scenario::p0(), &options).expect("P0 plans")
}

#[test]
fn p0_same_optimum_and_iterations_on_both_solvers() {
    let mumps = p0_with("mumps");
    let native = p0_with("native");
    let rel = (native.objective - mumps.objective).abs() / mumps.objective;
    assert!(
        rel <= 1e-9,
        "J* {} vs {} ({rel:e})",
        native.objective,
        mumps.objective
    );
    assert_eq!(native.iterations, mumps.iterations);
    assert_eq!(mumps.iterations, 17);
    assert!(
        (mumps.objective - 5050.518902100).abs() < 1e-6,
        "{}",
        mumps.objective
    );
    let (m, n) = (&mumps.stats, &native.stats);
    assert_eq!(m.kkt.solver, KktSolver::Mumps);
    assert_eq!(m.kkt.factorizations, 0);
    assert_eq!(n.kkt.solver, KktSolver::Native);
    assert_eq!(n.kkt.analyses, 1, "{:?}", n.kkt);
    // Every factorisation is native (iteration 1's zero primal rows take
    // a 2×2 pivot): MUMPS neither analyses nor factorises.
    assert_eq!(n.kkt.fallbacks(), 0, "{:?}", n.kkt);
    assert_eq!((n.mumps_analyses, n.mumps_factorizations), (0, 0), "{n:?}");
    assert_eq!(n.kkt.factorizations, m.mumps_factorizations, "{n:?}");
    assert_eq!(n.kkt.inertia_mismatches, 0);
    for (a, b) in mumps.knots.iter().zip(&native.knots) {
        for (x, y) in a.iter().zip(b) {
            assert!((x - y).abs() <= 1e-7 * (1.0 + x.abs()), "{x} vs {y}");
        }
    }
}

/// `steps` warm MPC steps along the plan, measured at the previous first knot
/// plus sensor-sized noise (as benches/mpc.rs).
fn mpc_steps(s: &Scenario, p: &Plan, name: &str, steps: usize) -> Vec<MpcStep> {
    let mut options = MpcOptions::default();
    options.solver.extra = kkt(name);
    let mut mpc = MpcController::new(s, Reference::new(p), options).expect("MPC builds");
    let mut rng = Rng::new(7);
    let mut z = p.knots[0];
    let mut out = Vec::new();
    for k in 0..steps {
        let measured = MpcMeasurement::from_sensors(
            z[TH_O] + rng.gaussian(1e-3),
            z[TH_G] + rng.gaussian(1e-3),
            rng.gaussian(2e-3),
            s.tool.gamma_rad,
            [s.object.width_m, s.object.height_m],
            s.object.pivot_m,
        );
        let step = mpc.step(k as f64 * 0.5, measured);
        if let Some(knot) = step.knot {
            z = knot;
        }
        out.push(step);
    }
    out
}

#[test]
fn mpc_steps_same_objectives_on_both_solvers() {
    let s = Scenario::p0();
    let p = p0_with("mumps");
    let mumps = mpc_steps(&s, &p, "mumps", 8);
    let native = mpc_steps(&s, &p, "native", 8);
    let mut reused = 0;
    for (k, (a, b)) in mumps.iter().zip(&native).enumerate() {
        assert!(!a.fallback && !b.fallback, "step {k}");
        let (ja, jb) = (a.objective.unwrap(), b.objective.unwrap());
        assert!(
            (ja - jb).abs() <= 1e-8 * ja.abs().max(1.0),
            "step {k}: {ja} vs {jb}"
        );
        assert_eq!(a.iterations, b.iterations, "step {k}");
        let kkt = &b.stats.as_ref().unwrap().kkt;
        assert_eq!(kkt.solver, KktSolver::Native);
        assert_eq!(kkt.inertia_mismatches, 0, "step {k}");
        // The cold first step meets a pivot lost to cancellation; it takes
        // a 2×2 block with its constraint row (it went to MUMPS before).
        assert_eq!(kkt.fallbacks(), 0, "step {k}: {kkt:?}");
        reused += kkt.analyses_reused;
    }
    // The warm steps re-solve the same structure: its analysis is kept.
    assert!(reused >= 6, "native analyses reused {reused}");
}
