//! `simulate`: the open-loop P0 run writes its files and succeeds; a 10°
//! initial in-grasp rotation fails; bad disturbance specs are invalid input.

mod common;

use common::{run_in, stderr, Scratch};

fn summary(dir: &std::path::Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).expect("valid JSON")
}

#[test]
fn open_loop_p0_succeeds_and_writes_every_file() {
    let scratch = Scratch::new("simulate-p0");
    let out = run_in(scratch.path(), &["simulate", "--out", "sim"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let dir = scratch.path().join("sim");
    for f in [
        "sim.csv",
        "summary.json",
        "theta_o.svg",
        "theta_s.svg",
        "forces.svg",
    ] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let csv = std::fs::read_to_string(dir.join("sim.csv")).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        tool_manip::report::SIM_CSV_HEADER
    );
    assert_eq!(csv.lines().count(), 4001, "header + 4000 steps of 0.05 s");
    let s = summary(&dir);
    assert_eq!(s["summary"]["success"], true, "{s}");
    assert!(s["summary"]["estimator_rms_error_rad"].as_f64().unwrap() < 1f64.to_radians());
}

#[test]
fn ten_degree_initial_slip_fails_open_loop() {
    let scratch = Scratch::new("simulate-slip");
    let out = run_in(
        scratch.path(),
        &[
            "simulate",
            "--disturbance",
            "slip:10deg",
            "--seed",
            "3",
            "--out",
            "sim",
        ],
    );
    assert!(
        out.status.success(),
        "a failed trial is still a finished simulation: {}",
        stderr(&out)
    );
    let s = summary(&scratch.path().join("sim"));
    assert_eq!(s["summary"]["success"], false, "{s}");
    assert!(s["summary"]["failure"].is_string());
    assert_eq!(s["disturbances"][0], "slip:10deg");
}

#[test]
fn bad_disturbance_is_invalid_input() {
    let scratch = Scratch::new("simulate-bad");
    for spec in ["slip:10", "push:table:t=1:F=1", "knock:tool:F=1"] {
        let out = run_in(scratch.path(), &["simulate", "--disturbance", spec]);
        assert_eq!(out.status.code(), Some(2), "{spec}: {}", stderr(&out));
        assert!(stderr(&out).contains(spec), "{spec}: {}", stderr(&out));
    }
    let out = run_in(scratch.path(), &["simulate", "--tactile-dropout", "1.5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("dropout"), "{}", stderr(&out));
}

#[test]
fn bad_robustification_flags_are_invalid_input_naming_the_flag() {
    let scratch = Scratch::new("simulate-robust-bad");
    for (args, needle) in [
        // The open loop has no closed-loop options: the error names the flag given.
        (
            vec!["--mpc-friction-margin", "0.1"],
            "--mpc-friction-margin",
        ),
        (vec!["--slip-trigger-deg", "1"], "--slip-trigger-deg"),
        // Ranges checked by the options' validation are led by the flag, not the field alone.
        (
            vec!["--controller", "closed-loop", "--slip-trigger-deg", "1e9"],
            "--slip-trigger-deg: ",
        ),
        (
            vec![
                "--controller",
                "closed-loop",
                "--slip-trigger-encoder-mm",
                "1e9",
            ],
            "--slip-trigger-encoder-mm: ",
        ),
        (
            vec![
                "--controller",
                "closed-loop",
                "--mpc-moment-max-nm",
                "1e308",
            ],
            "--mpc-moment-max-nm: ",
        ),
        (
            vec![
                "--controller",
                "closed-loop",
                "--transient-gate-deg",
                "1",
                "--transient-window-s",
                "1e308",
            ],
            "--transient-window-s: ",
        ),
        (
            vec![
                "--controller",
                "closed-loop",
                "--mpc-friction-margin",
                "-0.1",
            ],
            "--mpc-friction-margin",
        ),
        (
            vec!["--controller", "closed-loop", "--transient-settle-s", "1"],
            "--transient-settle-s",
        ),
        (
            vec![
                "--controller",
                "closed-loop",
                "--transient-gate-deg",
                "1",
                "--transient-slow-scale",
                "2",
            ],
            "slow_rate_scale",
        ),
        (
            vec!["--controller", "closed-loop", "--estimator-rate-hz", "100"],
            "--estimator-rate-hz",
        ),
        (vec!["--weight-estimate"], "--weight-estimate"),
        (
            vec![
                "--controller",
                "closed-loop",
                "--estimator-tactile-window-s",
                "0.7",
            ],
            "estimator_tactile_window_s",
        ),
        (
            vec!["--controller", "closed-loop", "--geometry-trust-mm", "10"],
            "--geometry-trust-mm",
        ),
        (
            vec!["--controller", "closed-loop", "--geometry-trust-mm", "4,10"],
            "geometry_trust.nominal_above_std_m",
        ),
        (vec!["--contact-offset"], "--contact-offset"),
        (vec!["--plant-set", "object.mass_kg=-1"], "--plant-set"),
        (vec!["--plant-set", "object.mass_kg=-1"], "object.mass_kg"),
        (vec!["--plant-set", "object.nonsense=1"], "object.nonsense"),
        (vec!["--plant-set", "floor.mu=NaN"], "--plant-set"),
        (vec!["--tactile-dropout", "1.5"], "--tactile-dropout"),
        (vec!["--tactile-nan", "-0.1"], "--tactile-nan"),
        (vec!["--duration", "0"], "--duration"),
    ] {
        let mut all = vec!["simulate", "--duration", "1"];
        all.extend(args.iter().copied());
        let out = run_in(scratch.path(), &all);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(needle), "{args:?}: {}", stderr(&out));
    }
}

/// `--plant-set` changes the simulated plant only: the summary reports the plant's mass, and
/// the closed loop's weight estimate (on by default) is in the summary.
#[test]
fn plant_set_changes_the_plant_not_the_model() {
    let scratch = Scratch::new("simulate-plant-set");
    let out = run_in(
        scratch.path(),
        &[
            "simulate",
            "--controller",
            "closed-loop",
            "--weight-estimate",
            "--plant-set",
            "object.mass_kg=0.45",
            "--duration",
            "1",
            "--out",
            "sim",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let s = summary(&scratch.path().join("sim"));
    assert_eq!(s["summary"]["plant"]["object_mass_kg"], 0.45, "{s}");
    assert_eq!(s["scenario"]["object"]["mass_kg"], 0.3, "{s}");
    assert!(s["summary"]["controller_object_mass_ratio"].is_f64(), "{s}");
}

/// ±10 % on a value at the edge of its range can leave it (floor.mu = 2.0 → 2.016 with seed 2):
/// the error names --randomize and the key, not a --plant-set that was never given.
#[test]
fn a_randomised_plant_out_of_range_names_the_randomisation() {
    let scratch = Scratch::new("simulate-randomize-range");
    let out = run_in(
        scratch.path(),
        &[
            "simulate",
            "--set",
            "floor.mu=2.0",
            "--randomize",
            "--seed",
            "2",
            "--duration",
            "1",
            "--out",
            "sim",
        ],
    );
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let err = stderr(&out);
    assert!(
        err.contains("floor.mu") && err.contains("--randomize"),
        "{err}"
    );
    assert!(!err.contains("--plant-set"), "{err}");
}
