//! `tool-manip plan`: the three output files on P0, and the exit status and message of every
//! kind of bad input or infeasible physics.

mod common;

use common::{assert_exit, run_in, stderr, stdout, Scratch};

const J_STAR: f64 = 5050.518902099212;
const CSV_HEADER: &str =
    "k,t_s,theta_o_rad,theta_t_rad,theta_g_rad,f_ax_n,f_ay_n,f_t_n,f_n_n,u_x_n,u_y_n";

#[test]
fn p0_writes_csv_json_and_svg() {
    let dir = Scratch::new("plan-p0");
    let out = run_in(dir.path(), &["plan", "--out", "p0"]);
    assert_exit(&out, 0);
    let summary = stdout(&out);
    assert!(
        summary.contains("SolveSucceeded") && summary.contains("J = 5050.5189"),
        "{summary}"
    );

    let csv = std::fs::read_to_string(dir.path().join("p0/plan.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(CSV_HEADER));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 161);
    assert!(rows.iter().all(|r| r.len() == 11));
    assert_eq!(
        (rows[160][0], rows[160][1]),
        (160.0, 200.0),
        "k and t_s = k · 1.25 s"
    );

    let json = std::fs::read_to_string(dir.path().join("p0/plan.json")).unwrap();
    let record: serde_json::Value = serde_json::from_str(&json).unwrap();
    let objective = record["objective"].as_f64().unwrap();
    assert!((objective - J_STAR).abs() / J_STAR < 1e-6, "{objective}");
    assert_eq!(record["knots"], 161);
    assert_eq!(record["scenario"]["floor"]["mu"], 0.5);

    let svg = std::fs::read_to_string(dir.path().join("p0/plan.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.matches("<polyline").count() >= 10);
}

#[test]
fn upright_goal_is_refused_for_the_friction_at_a() {
    // 210 knots make π/2 reachable at Δ_O = 0.0075, so the physics is what fails.
    let dir = Scratch::new("plan-upright");
    let out = run_in(
        dir.path(),
        &[
            "plan",
            "--set",
            "task.goal_theta_o_rad=1.5707963267948966",
            "--set",
            "task.knots=210",
        ],
    );
    assert_exit(&out, 3);
    let err = stderr(&out);
    assert!(
        err.contains("friction at A") && err.contains("mu_A"),
        "{err}"
    );
    assert!(!dir.path().join("out/plan/plan.csv").exists());
}

#[test]
fn upright_goal_beyond_the_horizon_is_invalid_input() {
    // P0's 160 knots × 0.0075 rad = 1.2 rad cannot reach π/2.
    let dir = Scratch::new("plan-unreachable");
    let out = run_in(
        dir.path(),
        &["plan", "--set", "task.goal_theta_o_rad=1.5707963267948966"],
    );
    assert_exit(&out, 2);
    assert!(stderr(&out).contains("task.knots"), "{}", stderr(&out));
}

#[test]
fn slippery_floor_fails_at_the_start_for_the_friction_at_a() {
    let dir = Scratch::new("plan-slippery");
    let out = run_in(dir.path(), &["plan", "--set", "floor.mu=0.34"]);
    assert_exit(&out, 3);
    let err = stderr(&out);
    assert!(
        err.contains("friction at A") && err.contains("mu_A >= 0.367"),
        "{err}"
    );
}

#[test]
fn negative_tool_friction_is_invalid_input_naming_the_key() {
    let dir = Scratch::new("plan-negative-mu");
    let out = run_in(dir.path(), &["plan", "--set", "tool.mu=-1"]);
    assert_exit(&out, 2);
    assert!(stderr(&out).contains("tool.mu"), "{}", stderr(&out));
}

#[test]
fn unknown_key_is_invalid_input_naming_the_key() {
    let dir = Scratch::new("plan-bogus");
    let out = run_in(dir.path(), &["plan", "--set", "bogus.key=1"]);
    assert_exit(&out, 2);
    assert!(stderr(&out).contains("bogus.key"), "{}", stderr(&out));
}

#[test]
fn malformed_scenario_file_is_invalid_input_naming_the_line() {
    let dir = Scratch::new("plan-malformed");
    let file = dir.path().join("bad.toml");
    std::fs::write(&file, "[floor]\nmu = 0.9\n[task\nknots = 10\n").unwrap();
    let out = run_in(dir.path(), &["plan", "--scenario", "bad.toml"]);
    assert_exit(&out, 2);
    let err = stderr(&out);
    assert!(err.contains("bad.toml") && err.contains("line 3"), "{err}");
}

#[test]
fn missing_scenario_file_is_invalid_input_naming_the_path() {
    let dir = Scratch::new("plan-missing");
    let out = run_in(dir.path(), &["plan", "--scenario", "nowhere.toml"]);
    assert_exit(&out, 2);
    assert!(stderr(&out).contains("nowhere.toml"), "{}", stderr(&out));
}
