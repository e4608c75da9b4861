//! What each oracle feed hands the MPC.

use super::*;
use crate::planner::{plan, PlannerOptions};
use crate::simulation::Truth;

/// The oracle of `feed` on P0, and a truth whose θ_S and θ_G differ from what the GelSlim
/// (0.5°, three readings) and the encoders (truth + 0.6°) read.
fn oracle_and_readings(feed: OracleFeed) -> (ClosedLoopController, Truth, EncoderSample) {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let reference = Reference::new(&p);
    let start = crate::simulation::knot_gripper_pose(&s, &p.knots[0]);
    let options = ClosedLoopOptions {
        oracle: Some(feed),
        ..ClosedLoopOptions::recommended()
    };
    let mut ctl = ClosedLoopController::with_options(&s, reference, start, options).unwrap();
    for k in 0..3 {
        ctl.record_tactile(Some(TactileSample {
            time_s: 0.1 + 0.033 * k as f64,
            theta_s_rad: 0.5f64.to_radians(),
        }));
    }
    let truth = Truth {
        theta_o_rad: 0.2,
        pivot_m: [0.0, 0.0],
        size_m: [s.object.width_m, s.object.height_m],
        theta_g_rad: 1.9,
        theta_s_rad: 3f64.to_radians(),
        contact_offset_m: 0.0,
        object_mass_kg: s.object.mass_kg,
    };
    let encoder = EncoderSample {
        time_s: 0.2,
        pose: [0.1, 0.2, truth.theta_g_rad + 0.6f64.to_radians()],
    };
    (ctl, truth, encoder)
}

fn measured(feed: OracleFeed) -> (MpcMeasurement, Truth, EncoderSample) {
    let (mut ctl, truth, encoder) = oracle_and_readings(feed);
    let sensed = Sensed {
        encoder: Some(encoder),
        truth: Some(truth),
        ..Sensed::default()
    };
    (ctl.measurement(&sensed).unwrap(), truth, encoder)
}

#[test]
fn the_instant_oracle_plans_from_the_true_grasp() {
    let (m, truth, _) = measured(OracleFeed::Instant);
    assert_eq!(m.theta_o_rad, truth.theta_o_rad);
    assert_eq!(m.theta_s_rad, truth.theta_s_rad);
    assert_eq!(m.theta_g_rad, truth.theta_g_rad);
}

#[test]
fn the_sensor_limited_oracle_plans_from_the_sensed_grasp_and_the_true_box() {
    let (m, truth, encoder) = measured(OracleFeed::SensorLimited);
    assert_eq!(m.theta_o_rad, truth.theta_o_rad);
    assert_eq!(m.size_m, truth.size_m);
    assert_eq!(m.theta_s_rad, 0.5f64.to_radians(), "the GelSlim's median");
    assert_eq!(m.theta_g_rad, encoder.pose[2], "the encoders'");
}

#[test]
fn the_sensor_limited_oracle_waits_for_an_encoder_reading() {
    let (mut ctl, truth, _) = oracle_and_readings(OracleFeed::SensorLimited);
    let sensed = Sensed {
        truth: Some(truth),
        ..Sensed::default()
    };
    assert!(ctl.measurement(&sensed).is_none());
}

#[test]
fn only_the_sensor_limited_truth_is_late() {
    let tactile = TactileConfig::default();
    let faults = FaultConfig {
        extra_delay_s: 0.02,
        ..FaultConfig::default()
    };
    assert_eq!(OracleFeed::Instant.truth_delay_s(&tactile, &faults), 0.0);
    let late = OracleFeed::SensorLimited.truth_delay_s(&tactile, &faults);
    assert_eq!(late, tactile.latency_s + 0.02);
}
