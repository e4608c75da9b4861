//! The open-loop P0 run in the plant: no disturbance succeeds, a 10°
//! initial in-grasp rotation breaks the contact (the paper's Table II).

use tool_manip::planner::{plan, PlannerOptions};
use tool_manip::scenario::Scenario;
use tool_manip::simulation::{parse_disturbance, run_open_loop, TrialConfig};

fn run(disturbances: &[&str]) -> tool_manip::simulation::TrialResult {
    let s = Scenario::p0();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let mut c = TrialConfig::new(&s);
    c.disturbances = disturbances
        .iter()
        .map(|d| parse_disturbance(d, &s).unwrap())
        .collect();
    let t0 = std::time::Instant::now();
    let r = run_open_loop(&s, &p, &c).unwrap();
    println!(
        "{disturbances:?}: {:?} in {:.1} s wall, {} steps",
        r.summary,
        t0.elapsed().as_secs_f64(),
        r.rows.len()
    );
    r
}

#[test]
fn p0_open_loop_without_disturbance_succeeds() {
    let r = run(&[]);
    assert!(r.summary.success, "{:?}", r.summary);
    assert!((r.summary.final_theta_o_rad - r.summary.goal_theta_o_rad).abs() < 5f64.to_radians());
    assert!(
        r.summary.estimator_rms_error_rad < 1f64.to_radians(),
        "{:?}",
        r.summary
    );
    // An honest σ: the 95 % band holds the truth at about 95 % of the updates.
    let coverage = r.summary.estimator_band_coverage;
    assert!((0.85..=1.0).contains(&coverage), "{:?}", r.summary);
    assert!(!r.summary.estimator_slip_flagged, "{:?}", r.summary);
    assert!(r
        .rows
        .iter()
        .all(|row| row.theta_o_est_rad.is_finite() || row.t_s < 0.6));
}

#[test]
fn p0_open_loop_with_10_degree_initial_slip_loses_contact() {
    let r = run(&["slip:10deg"]);
    assert!(!r.summary.success, "{:?}", r.summary);
    // B slides along the tip face until the contact breaks; the box then falls
    // back within one step, so the first flag raised is "object fallen" (the
    // contact-lost flag needs 0.5 s). Either way the contact is gone.
    let last = r.rows.last().unwrap();
    assert!(last.f_b_normal_n < 0.02, "{last:?}");
    assert!(
        r.rows.iter().any(|row| row.mode_b == "slip"),
        "B slid before the loss"
    );
    let failure = r.summary.failure.as_deref();
    assert!(
        matches!(failure, Some("contact lost") | Some("object fallen")),
        "{:?}",
        r.summary
    );
}

/// Time from A's first 1 mm of sliding to the estimator's slip flag.
fn slip_flag_delay_s(push_n: f64) -> f64 {
    let mut s = Scenario::p0();
    s.apply_override("floor.mu=0.4").unwrap();
    let p = plan(&s, &PlannerOptions::default()).unwrap();
    let mut c = TrialConfig::new(&s);
    let spec = format!("push:object:t=40:F={push_n}:T=3:at=0.1,0.01");
    c.disturbances = vec![parse_disturbance(&spec, &s).unwrap()];
    c.duration_s = Some(60.0);
    let r = run_open_loop(&s, &p, &c).unwrap();
    assert_eq!(
        r.summary.failure.as_deref(),
        Some("pivot slipped"),
        "{:?}",
        r.summary
    );
    let x0 = r.rows[0].pivot_x_m;
    let moved = r
        .rows
        .iter()
        .find(|row| (row.pivot_x_m - x0).abs() > 1e-3)
        .unwrap()
        .t_s;
    let flagged = r
        .rows
        .iter()
        .find(|row| row.slip_flag)
        .expect("slip is flagged")
        .t_s;
    assert!(
        r.rows
            .iter()
            .filter(|row| row.t_s < moved)
            .all(|row| !row.slip_flag),
        "no false flag before the slide"
    );
    flagged - moved
}

#[test]
fn estimator_flags_the_pivot_sliding() {
    // A push low on the box slides A along the floor (μ_A = 0.4).
    let moderate = slip_flag_delay_s(-2.0);
    assert!(
        moderate <= 1.0,
        "flagged {moderate:.2} s after A moved 1 mm"
    );
    // A harder push slides faster; the 2 Hz residual test then needs longer.
    let hard = slip_flag_delay_s(-4.0);
    assert!(hard <= 2.5, "flagged {hard:.2} s after A moved 1 mm");
}

/// A push on the object's top corner knocks the box below 1° for a moment (the plant gives
/// it back as the push ends): that transient is not "object fallen", which must hold 0.5 s.
#[test]
fn a_box_knocked_down_for_a_moment_has_not_fallen() {
    let r = run(&["push:object:t=40:F=6.0:T=0.5:dir=0:at=0.1,0.15"]);
    let down: Vec<f64> = r
        .rows
        .iter()
        .filter(|row| row.theta_o_rad < 1f64.to_radians() && row.t_s > 39.0)
        .map(|row| row.t_s)
        .collect();
    assert!(!down.is_empty(), "the push knocks the box below 1°");
    let span = down.last().unwrap() - down.first().unwrap();
    assert!(span <= 0.5, "down for {span} s");
    assert!(r.summary.success, "{:?}", r.summary);
}

/// The contact columns: undisturbed, B stays on the tip face (`O2/T0`) at its centre, and
/// the summary reports the plant's parameters.
#[test]
fn undisturbed_b_stays_at_the_tip_centre_and_the_plant_is_reported() {
    let r = run(&[]);
    let lifting: Vec<_> = r.rows.iter().filter(|row| row.t_s > 20.0).collect();
    assert!(!lifting.is_empty());
    for row in &lifting {
        assert!(
            row.tool_contact.split('+').any(|c| c == "O2/T0"),
            "t = {}: {}",
            row.t_s,
            row.tool_contact
        );
        assert!(row.b_tip_offset_m.abs() < 1e-3, "t = {}", row.t_s);
    }
    let s = Scenario::p0();
    assert_eq!(r.summary.plant.tool_mu, s.tool.mu);
    assert_eq!(r.summary.plant.object_mass_kg, s.object.mass_kg);
    assert!(r.summary.plant.grip_force_n > 0.0);
}
