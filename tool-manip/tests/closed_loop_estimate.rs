//! What the closed loop's estimator is fed and how far its MPC trusts it: the gauge
//! reading taken at rest before the first command, the GelSlim median of each sample, and
//! the scenario's geometry until the pivot is pinned. Each test runs whole trials.

use tool_manip::experiments::{d2_knock_trial, run_closed_loop, trial_config};
use tool_manip::planner::{plan, Plan, PlannerOptions};
use tool_manip::scenario::Scenario;
use tool_manip::simulation::{ClosedLoopOptions, GeometryTrust, TrialConfig};

fn p0() -> (Scenario, Plan) {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    (s, p)
}

/// A box half the model's mass lifts 0.4° in the first 50 ms step under the start's force.
/// The estimator's gauge θ_O,0 = 0 is read at rest at t = 0, before that step, so no bias
/// follows from it: the closed loop's band covers the truth (0.11-0.14 when the gauge was
/// the first step's reading). (The paper's loop keeps pushing as hard, B slides 12 mm
/// along the tip face, which its estimator does not model, and the contact is lost.)
#[test]
fn the_gauge_reading_is_taken_at_rest_before_the_first_command() {
    let (s, p) = p0();
    let mut c = TrialConfig::new(&s);
    c.plant_scenario.object.mass_kg *= 0.5;
    for options in [ClosedLoopOptions::paper(), ClosedLoopOptions::recommended()] {
        let r = run_closed_loop(&s, &p, &c, &options).unwrap();
        // The first row is after the first step: the box has lifted, the t = 0 estimate
        // is the gauge.
        assert!(
            r.rows[0].theta_o_rad > 0.3f64.to_radians(),
            "{:?}",
            r.rows[0]
        );
        assert_eq!(r.rows[0].theta_o_est_rad, 0.0, "the gauge: {:?}", r.rows[0]);
    }
    let r = run_closed_loop(&s, &p, &c, &ClosedLoopOptions::recommended()).unwrap();
    assert!(r.summary.estimator_band_coverage > 0.9, "{:?}", r.summary);
}

/// Nominal trial seed 8 (randomised plant, no disturbance): after 4 s of a 0.7° arc the
/// estimate puts the pivot 3 cm off (2σ of its still wide posterior). Planned with as if
/// exact, the push misses B's circle, the box sinks back and is declared fallen; with the
/// scenario's geometry until σ(p̂_A,x) < 10 mm the box lifts and the estimate converges.
#[test]
fn the_mpc_plans_with_the_scenario_geometry_until_the_pivot_is_pinned() {
    let (s, p) = p0();
    let c = trial_config(&s, 8, &[]).unwrap();
    // Without the weight estimate, whose stuck-box integrator also lifts this box.
    let trusted = ClosedLoopOptions {
        weight_estimate: false,
        ..ClosedLoopOptions::recommended()
    };
    let trusting = ClosedLoopOptions {
        geometry_trust: None,
        ..trusted.clone()
    };
    let lost = run_closed_loop(&s, &p, &c, &trusting).unwrap();
    assert!(!lost.summary.success, "{:?}", lost.summary);
    let r = run_closed_loop(&s, &p, &c, &trusted).unwrap();
    assert!(r.summary.success, "{:?}", r.summary);
}

/// The 40 s knock of seed 6 slides B 1.5 mm along the tip face while θ_S steps 0.72°,
/// below the 0.75° that a single GelSlim reading needs. The median of 0.25 s of readings
/// has half the noise, so its step test (at the same σ multiple) declares the event and
/// widens the band: the coverage stays above 0.9 (0.51 without the event). (With the
/// weight estimate too, the path after the knock differs and the event comes at 42.5 s.)
#[test]
fn a_gelslim_median_sees_the_step_of_a_sliding_contact() {
    let (s, p) = p0();
    let c = d2_knock_trial(&s, 6, 40.0, -1.20).unwrap();
    let options = ClosedLoopOptions {
        weight_estimate: false,
        ..ClosedLoopOptions::recommended()
    };
    let r = run_closed_loop(&s, &p, &c, &options).unwrap();
    let event = r
        .summary
        .estimator_contact_event_s
        .expect("a contact event");
    assert!((40.0..41.5).contains(&event), "{event}");
    assert!(r.summary.estimator_band_coverage > 0.9, "{:?}", r.summary);
}

/// Undisturbed trials declare no contact event with the median's lower step threshold.
#[test]
fn no_contact_event_without_a_disturbance() {
    let (s, p) = p0();
    for seed in [0, 2, 5] {
        let c = trial_config(&s, seed, &[]).unwrap();
        let r = run_closed_loop(&s, &p, &c, &ClosedLoopOptions::recommended()).unwrap();
        assert_eq!(r.summary.estimator_contact_event_s, None, "seed {seed}");
    }
}

#[test]
fn bad_estimate_options_name_the_field() {
    let (s, p) = p0();
    for w in [-0.1, 0.6, f64::NAN] {
        let options = ClosedLoopOptions {
            estimator_tactile_window_s: w,
            ..ClosedLoopOptions::recommended()
        };
        let e = options.validate().unwrap_err().to_string();
        assert!(e.contains("estimator_tactile_window_s"), "{w}: {e}");
    }
    let options = ClosedLoopOptions {
        geometry_trust: Some(GeometryTrust {
            nominal_above_std_m: 0.002,
            estimate_below_std_m: 0.004,
        }),
        ..ClosedLoopOptions::recommended()
    };
    let e = options.validate().unwrap_err().to_string();
    assert!(e.contains("geometry_trust.nominal_above_std_m"), "{e}");
    // The trial's own window may not exceed the estimator's period.
    let mut c = TrialConfig::new(&s);
    c.tactile_window_s = 0.75;
    let e = tool_manip::simulation::run_open_loop(&s, &p, &c)
        .unwrap_err()
        .to_string();
    assert!(e.contains("tactile_window_s"), "{e}");
}
