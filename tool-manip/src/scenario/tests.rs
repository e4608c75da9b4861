//! Parsing, catalogue selection, overrides and round trips of [`Scenario`].

use std::f64::consts::{FRAC_PI_3, SQRT_2};

use super::*;

fn parse(text: &str) -> Scenario {
    Scenario::from_toml_str(text).unwrap_or_else(|err| panic!("{err}"))
}

fn parse_err(text: &str) -> String {
    Scenario::from_toml_str(text).unwrap_err().to_string()
}

fn override_err(spec: &str) -> ScenarioError {
    Scenario::p0().apply_override(spec).unwrap_err()
}

#[test]
fn p0_equals_model_md() {
    let s = Scenario::p0();
    let o = &s.object;
    assert_eq!((o.width_m, o.height_m, o.mass_kg), (0.10, 0.15, 0.30));
    assert_eq!(
        (o.com_m, o.vertex_rho, o.pivot_m),
        ([0.05, 0.075], 1.0, [0.0, 0.0])
    );
    let t = &s.tool;
    assert_eq!(
        (t.mass_kg, t.grasp_m, t.com_m),
        (0.05, [0.0, -0.20], [0.0, -0.15])
    );
    assert_eq!((t.gamma_rad, t.mu, t.tip_width_m), (0.0, 0.4, 0.010));
    assert_eq!((t.length_m, t.pad_length_m), (0.30, 0.02));
    assert_eq!(s.floor.mu, 0.5);
    assert_eq!(s.grasp.theta_s_rad, 0.0);
    assert!((s.grasp.u_max_n - 15.0 / SQRT_2).abs() < 1e-15);
    assert_eq!(s.grasp.moment_max_nm, 0.0);
    let k = &s.task;
    assert_eq!(k.knots, 160);
    assert!((k.goal_theta_o_rad - FRAC_PI_3).abs() < 1e-15);
    assert_eq!(
        k.goal_theta_o_rad,
        60f64.to_radians(),
        "same value as catalogue O1"
    );
    assert!((k.start_theta_t_rad - 100f64.to_radians()).abs() < 1e-15);
    assert_eq!((k.rate_theta_o_rad, k.rate_theta_t_rad), (0.0075, 0.03));
    assert_eq!((k.q_o, k.r, k.knot_period_s), (100.0, 0.01, 1.25));
    assert_eq!(k.knots as f64 * k.knot_period_s, 200.0);
    let b = &s.bounds;
    assert_eq!(
        (b.f_max_n, b.f_n_min_n, b.theta_o_margin_rad),
        (50.0, 0.5, 0.05)
    );
    assert!((b.kappa_rad - 10f64.to_radians()).abs() < 1e-15);
    assert_eq!(Scenario::default(), s);
    assert!(!s.goal_is_explicit());
}

#[test]
fn model_params_of_p0_equal_params_p0() {
    assert_eq!(
        Scenario::p0().model_params(),
        crate::params::ModelParams::p0()
    );
    let s = parse("tool = \"T2\"\nfloor = \"S4\"\n[grasp]\ntheta_s_rad = 0.1");
    let p = s.model_params();
    assert_eq!(
        (p.tool_grasp_m, p.tool_gamma_rad),
        (s.tool.grasp_m, s.tool.gamma_rad)
    );
    assert_eq!(
        (p.floor_mu, p.theta_s_rad, p.gravity_mps2),
        (0.9, 0.1, 9.81)
    );
}

#[test]
fn empty_toml_is_p0() {
    assert_eq!(parse(""), Scenario::p0());
    assert_eq!(parse("# only a comment\n[task]\n"), Scenario::p0());
}

#[test]
fn partial_sections_keep_p0_elsewhere() {
    let s = parse("[task]\nknots = 200\ngoal_theta_o_rad = 0.9\n[bounds]\nf_max_n = 20");
    assert_eq!((s.task.knots, s.task.goal_theta_o_rad), (200, 0.9));
    assert_eq!(s.bounds.f_max_n, 20.0);
    assert_eq!(s.object, Scenario::p0().object);
    assert!(s.goal_is_explicit());
    // Integers are accepted for real-valued keys.
    assert_eq!(parse("[bounds]\nf_max_n = 20").bounds.f_max_n, 20.0);
}

#[test]
fn catalogue_defaults_reproduce_p0() {
    assert_eq!(
        parse("object = \"O1\"\ntool = \"T1\"\nfloor = \"S3\""),
        Scenario::p0()
    );
}

#[test]
fn object_entry_picks_its_values_and_recommended_goal() {
    let s = parse("object = \"O3\"");
    let o3 = catalog::object("O3").unwrap();
    assert_eq!(
        (s.object.width_m, s.object.height_m, s.object.mass_kg),
        (0.14, 0.20, 0.60)
    );
    assert_eq!(s.object.com_m, [0.07, 0.10]);
    assert_eq!(s.task.goal_theta_o_rad, o3.goal_theta_o_rad);
    assert_eq!(
        parse("object = \"O4\"").task.goal_theta_o_rad,
        30f64.to_radians()
    );
    assert_eq!(parse("object = \"O11\"").object.com_m, [0.035, 0.045]);
    assert!(!parse("object = \"O4\"").goal_is_explicit());
}

#[test]
fn explicit_goal_wins_over_recommended_goal() {
    let s = parse("object = \"O4\"\n[task]\ngoal_theta_o_rad = 0.9");
    assert_eq!(s.task.goal_theta_o_rad, 0.9);
    // Order in the file does not matter.
    let s = parse("[task]\ngoal_theta_o_rad = 0.9\n[object]\nbase = \"O4\"");
    assert_eq!(s.task.goal_theta_o_rad, 0.9);
}

#[test]
fn tool_and_floor_entries() {
    let s = parse("tool = \"T2\"\nfloor = \"S4\"");
    assert!((s.tool.grasp_m[0] + 0.0347).abs() < 1e-4 && (s.tool.grasp_m[1] + 0.1970).abs() < 1e-4);
    assert_eq!((s.tool.gamma_rad, s.tool.mu), (10f64.to_radians(), 0.6));
    assert_eq!(s.floor.mu, 0.9);
    assert_eq!(
        s.tool.pad_length_m, 0.02,
        "the pad belongs to the gripper, not the tool entry"
    );
}

#[test]
fn base_entry_with_field_overrides() {
    let s = parse("[object]\nbase = \"O3\"\nmass_kg = 0.7\n[tool]\nbase = \"T4\"\nmu = 0.5");
    assert_eq!((s.object.width_m, s.object.mass_kg), (0.14, 0.7));
    assert_eq!(s.object.com_m, [0.07, 0.10]);
    assert_eq!(
        s.task.goal_theta_o_rad,
        catalog::object("O3").unwrap().goal_theta_o_rad
    );
    assert_eq!((s.tool.mass_kg, s.tool.mu), (0.08, 0.5));
}

#[test]
fn resizing_without_com_recentres_it() {
    let s = parse("[object]\nwidth_m = 0.2");
    assert_eq!(s.object.com_m, [0.1, 0.075]);
    let s = parse("[object]\nwidth_m = 0.2\ncom_m = [0.03, 0.04]");
    assert_eq!(s.object.com_m, [0.03, 0.04]);
    let s = parse("[object]\nmass_kg = 1.0");
    assert_eq!(s.object.com_m, [0.05, 0.075]);
}

#[test]
fn unknown_catalogue_entry_lists_valid_ids() {
    let text = parse_err("object = \"O13\"");
    assert!(
        text.contains("O13") && text.contains("O1, O2,") && text.contains("O12"),
        "{text}"
    );
    let text = parse_err("[floor]\nbase = \"S9\"");
    assert!(
        text.contains("S9") && text.contains("S1, S2, S3, S4, S5"),
        "{text}"
    );
    let err = Scenario::from_toml_str("tool = \"X\"").unwrap_err();
    assert!(matches!(
        err,
        ScenarioError::UnknownCatalogEntry { kind: "tool", .. }
    ));
}

#[test]
fn unknown_key_in_toml_names_key_and_line() {
    let text = parse_err("[object]\nwidth_m = 0.1\nwidht_m = 0.2\n");
    assert!(
        text.contains("widht_m") && text.contains("line 3"),
        "{text}"
    );
    assert!(text.contains("width_m"), "lists the valid keys: {text}");
    let text = parse_err("[task]\nknots = 10\n\n[wind]\nspeed = 1\n");
    assert!(text.contains("wind") && text.contains("line 4"), "{text}");
    let text = parse_err("[grasp]\nbase = \"T1\"\n");
    assert!(text.contains("base") && text.contains("line 2"), "{text}");
}

#[test]
fn malformed_toml_names_the_line() {
    let text = parse_err("[object]\nwidth_m = 0.1\nheight_m = \n");
    assert!(text.contains("line 3"), "{text}");
    let text = parse_err("[task]\nknots = \"many\"\n");
    assert!(text.contains("line 2") && text.contains("usize"), "{text}");
    let text = parse_err("\n\nobject = 3\n");
    assert!(
        text.contains("line 3") && text.contains("catalogue id"),
        "{text}"
    );
    let err = Scenario::from_toml_str("[task]\nknots = -1").unwrap_err();
    assert!(matches!(err, ScenarioError::Parse { path: None, .. }));
    assert!(std::error::Error::source(&err).is_some());
}

#[test]
fn from_file_reports_path() {
    let dir = std::env::temp_dir().join(format!("scenario-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("good.toml");
    std::fs::write(&good, "object = \"O2\"\n").unwrap();
    assert_eq!(Scenario::from_file(&good).unwrap().object.mass_kg, 0.10);
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[task\n").unwrap();
    let text = Scenario::from_file(&bad).unwrap_err().to_string();
    assert!(
        text.contains("bad.toml") && text.contains("line 1"),
        "{text}"
    );
    let missing = dir.join("missing.toml");
    let err = Scenario::from_file(&missing).unwrap_err();
    assert!(matches!(err, ScenarioError::Io { .. }) && err.to_string().contains("missing.toml"));
    // Too long (a comment past the cap), and an endless stream: refused, not read whole.
    let long = dir.join("long.toml");
    std::fs::write(&long, "#".repeat(super::MAX_SCENARIO_BYTES as usize + 1)).unwrap();
    let text = Scenario::from_file(&long).unwrap_err().to_string();
    assert!(
        text.contains("long.toml") && text.contains("larger than"),
        "{text}"
    );
    let text = Scenario::from_file(Path::new("/dev/zero"))
        .unwrap_err()
        .to_string();
    assert!(
        text.contains("/dev/zero") && text.contains("larger than"),
        "{text}"
    );
    let not_utf8 = dir.join("latin1.toml");
    std::fs::write(&not_utf8, b"# caf\xe9\n").unwrap();
    let err = Scenario::from_file(&not_utf8).unwrap_err();
    assert!(err.to_string().contains("latin1.toml"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A value toml cannot read without a message of its own still gets a reason.
#[test]
fn an_override_without_a_value_says_what_a_value_is() {
    for spec in ["floor.mu=", "floor.mu=0.9 # c"] {
        let e = Scenario::p0().apply_override(spec).unwrap_err().to_string();
        assert!(e.contains(spec) && e.contains("TOML value"), "{e}");
    }
}

#[test]
fn override_numbers_and_arrays() {
    let mut s = Scenario::p0();
    s.apply_override("task.goal_theta_o_rad=0.9").unwrap();
    s.apply_override(" task.knots = 200 ").unwrap();
    s.apply_override("object.com_m=[0.04,0.07]").unwrap();
    s.apply_override("bounds.f_max_n=20").unwrap();
    assert_eq!((s.task.goal_theta_o_rad, s.task.knots), (0.9, 200));
    assert_eq!((s.object.com_m, s.bounds.f_max_n), ([0.04, 0.07], 20.0));
    assert!(s.goal_is_explicit());
}

#[test]
fn override_catalogue_names() {
    let mut s = Scenario::p0();
    s.apply_override("object=\"O4\"").unwrap();
    assert_eq!(s.object.height_m, 0.16);
    assert_eq!(s.task.goal_theta_o_rad, 30f64.to_radians());
    s.apply_override("object=O3").unwrap(); // quotes eaten by the shell
    assert_eq!(
        (s.object.height_m, s.task.goal_theta_o_rad),
        (0.20, 60f64.to_radians())
    );
    s.apply_override("tool.base=T3").unwrap();
    assert_eq!(s.tool.grasp_m, [0.0, -0.10]);
    s.apply_override("floor=S5").unwrap();
    assert_eq!(s.floor.mu, 1.0);
    s.apply_override("object={base=\"O2\", mass_kg=0.2}")
        .unwrap();
    assert_eq!((s.object.width_m, s.object.mass_kg), (0.06, 0.2));
}

#[test]
fn override_keeps_explicit_goal_when_object_changes() {
    let mut s = Scenario::p0();
    s.apply_override("task.goal_theta_o_rad=0.7").unwrap();
    s.apply_override("object=O4").unwrap();
    assert_eq!(s.task.goal_theta_o_rad, 0.7);
    let mut s = parse("[task]\ngoal_theta_o_rad = 0.8");
    s.apply_override("object=O3").unwrap();
    assert_eq!(s.task.goal_theta_o_rad, 0.8);
}

#[test]
fn override_unknown_key_names_key_and_lists_section_keys() {
    let err = override_err("object.widht_m=0.2");
    let text = err.to_string();
    assert_eq!(err.field(), Some("object.widht_m"));
    assert!(
        text.contains("object.width_m") && text.contains("object.base"),
        "{text}"
    );
    assert!(
        !text.contains("task.knots"),
        "only this section's keys: {text}"
    );
    let text = override_err("grasp.base=T1").to_string();
    assert!(
        text.contains("grasp.base") && text.contains("grasp.u_max_n"),
        "{text}"
    );
    let text = override_err("wind.speed=1").to_string();
    assert!(
        text.contains("wind.speed") && text.contains("object, tool, floor"),
        "{text}"
    );
    let text = override_err("task.knots.x=1").to_string();
    assert!(text.contains("task.knots.x"), "{text}");
}

#[test]
fn override_malformed_values_are_errors() {
    for spec in [
        "task.knots",
        "task.knots=",
        "object.com_m=[0.04,",
        "task.goal_theta_o_rad=1e",
        "task.knots=1.5",
        "task.knots=-3",
        "object.com_m=[0.04]",
        "object.width_m=\"wide\"",
        "grasp=3",
        "object=O42",
    ] {
        let mut s = Scenario::p0();
        let err = s.apply_override(spec).unwrap_err();
        assert_eq!(
            s,
            Scenario::p0(),
            "{spec} must leave the scenario unchanged"
        );
        assert!(!err.to_string().is_empty());
        if !spec.starts_with("object=") {
            assert!(
                matches!(err, ScenarioError::BadOverride { .. }),
                "{spec}: {err}"
            );
            assert!(err.to_string().contains(spec), "{err}");
        }
    }
}

#[test]
fn round_trip_through_toml() {
    let mut s = parse("object = \"O11\"\ntool = \"T2\"\nfloor = \"S1\"");
    s.apply_override("grasp.moment_max_nm=0.045").unwrap();
    s.apply_override("task.start_theta_t_rad=2.0").unwrap();
    for scenario in [Scenario::p0(), s] {
        let text = scenario.to_toml_string();
        let back = parse(&text);
        assert_eq!(back, scenario, "{text}");
        assert_eq!(back.to_toml_string(), text);
        assert_eq!(
            back.resolved_keys().len(),
            keys().count(),
            "every key explicit"
        );
    }
}

#[test]
fn resolved_text_lists_every_key() {
    let text = Scenario::p0().to_toml_string();
    for doc in keys() {
        assert!(
            text.contains(&format!("{} = ", doc.field())),
            "{} missing:\n{text}",
            doc.key()
        );
    }
    assert!(text.contains("[object]") && text.contains("[bounds]"));
}

#[test]
fn serde_deserialize_accepts_the_same_input() {
    let value: toml::Value = toml::from_str("object = \"O5\"\n[task]\nknots = 170").unwrap();
    let s: Scenario = value.try_into().unwrap();
    assert_eq!((s.object.width_m, s.task.knots), (0.12, 170));
}
