//! `experiment table2 --trials 2` and `experiment figures --trials 1` run end
//! to end and write valid outputs (the CI requirement).

mod common;

use common::{run_in, stderr, stdout, Scratch};

#[test]
fn table2_with_two_trials_writes_json_and_markdown() {
    let scratch = Scratch::new("table2");
    let out = run_in(
        scratch.path(),
        &["experiment", "table2", "--trials", "2", "--out", "t2"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let dir = scratch.path().join("t2");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("table2.json")).unwrap()).unwrap();
    let results = json["results"].as_array().unwrap();
    assert_eq!(
        results.len(),
        24,
        "7 disturbances and the nominal row × open loop, paper, closed loop"
    );
    for r in results {
        assert_eq!(r["trials"], 2);
        let successes = r["successes"].as_u64().unwrap();
        assert!(successes <= 2);
        let outcomes = r["outcomes"].as_array().unwrap();
        assert_eq!(outcomes.len(), 2);
        assert_eq!(
            outcomes.iter().filter(|o| o["success"] == true).count() as u64,
            successes
        );
        assert!(
            outcomes.iter().all(|o| o["error"].is_null()),
            "no trial errored: {r}"
        );
    }
    let md = std::fs::read_to_string(dir.join("table2.md")).unwrap();
    assert_eq!(
        md.lines()
            .filter(|l| l.starts_with("| Disturbance") && l.contains('/'))
            .count(),
        7,
        "{md}"
    );
    // The nominal row: the randomised plant alone, which the open loop and the closed loop
    // must win. The paper's loop plans with its estimate from the first sample on and
    // loses seed 1 (docs/table2.md), so its cell is only checked to be there.
    let nominal = md
        .lines()
        .find(|l| l.starts_with("| No disturbance"))
        .expect("the nominal row");
    let cells: Vec<&str> = nominal.split('|').map(str::trim).collect();
    assert_eq!(cells.len(), 6, "{nominal}");
    assert!(cells[2].starts_with("2/2"), "open loop: {nominal}");
    assert!(cells[3].contains("/2"), "paper: {nominal}");
    assert!(cells[4].starts_with("2/2"), "closed loop: {nominal}");
    assert!(stdout(&out).contains("closed loop"));
}

#[test]
fn figures_with_one_trial_write_both_figures() {
    let scratch = Scratch::new("figures");
    let out = run_in(
        scratch.path(),
        &["experiment", "figures", "--trials", "1", "--out", "figs"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    for name in ["fig4.svg", "fig5.svg"] {
        let svg = std::fs::read_to_string(scratch.path().join("figs").join(name)).unwrap();
        assert!(
            svg.starts_with("<svg") || svg.starts_with("<?xml"),
            "{name}"
        );
        assert!(
            svg.contains("<polyline") || svg.contains("<path"),
            "{name} has data"
        );
    }
    // scripts/install-deps and CI install rsvg-convert; without it the figures are SVG only.
    if std::process::Command::new("rsvg-convert")
        .arg("--version")
        .output()
        .is_err()
    {
        eprintln!("rsvg-convert not installed: PNG copies not checked");
        return;
    }
    for name in ["fig4.png", "fig5.png"] {
        let png = std::fs::read(scratch.path().join("figs").join(name)).unwrap();
        assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "{name} is a PNG");
        assert!(
            png.len() > 10_000,
            "{name} has content ({} bytes)",
            png.len()
        );
    }
}

#[test]
fn table2_robustification_flags_are_checked_before_running() {
    let scratch = Scratch::new("table2-bad");
    for (args, needle) in [
        (vec!["--cells", "d3-7"], "--cells"),
        // The rows write the knock to 0.01 N: a finer one would be rounded, not used.
        (vec!["--d2-knock-n=1.234"], "--d2-knock-n"),
        (vec!["--d2-knock-n=0.001"], "--d2-knock-n"),
        (vec!["--d2-knock-n=1e308"], "--d2-knock-n"),
        (vec!["--d2-knock-n=nan"], "--d2-knock-n"),
        (vec!["--workers", "0"], "--workers"),
        (vec!["--controllers", "closed-loop,closed-loop"], "twice"),
        // The flags change the closed-loop column only: without it they are refused.
        (
            vec![
                "--controllers",
                "open-loop,paper",
                "--mpc-moment-max-nm",
                "0.02",
            ],
            "closed-loop",
        ),
        (
            vec!["--controllers", "closed-loop", "--mpc-moment-max-nm", "-1"],
            "--mpc-moment-max-nm",
        ),
        (
            vec![
                "--controllers",
                "closed-loop",
                "--mpc-friction-margin",
                "0.5",
            ],
            "friction_margin",
        ),
        (
            vec!["--controllers", "closed-loop", "--mpc-rate-hz", "0"],
            "--mpc-rate-hz",
        ),
        (
            vec!["--controllers", "closed-loop", "--transient-press-mm", "50"],
            "--transient-press-mm",
        ),
        (vec!["--mpc-deadline-ms", "0"], "--mpc-deadline-ms"),
    ] {
        let mut all = vec!["experiment", "table2", "--trials", "1"];
        all.extend(args.iter().copied());
        let out = run_in(scratch.path(), &all);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(needle), "{args:?}: {}", stderr(&out));
    }
}

#[test]
fn table2_runs_a_chosen_row_with_the_paper_and_closed_loop_columns() {
    let scratch = Scratch::new("table2-robust");
    let out = run_in(
        scratch.path(),
        &[
            "experiment",
            "table2",
            "--trials",
            "1",
            "--cells",
            "d1-10",
            "--controllers",
            "paper,closed-loop",
            "--out",
            "t2",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let dir = scratch.path().join("t2");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("table2.json")).unwrap()).unwrap();
    let results = json["results"].as_array().unwrap();
    assert_eq!(results.len(), 2, "one row × two columns");
    assert_eq!(results[0]["controller"], "paper");
    assert_eq!(results[1]["controller"], "closed-loop");
    assert!(json["closed_loop_options"][1]
        .as_str()
        .unwrap()
        .contains("MPC"));
    let md = std::fs::read_to_string(dir.join("table2.md")).unwrap();
    assert!(md.contains("| disturbance | paper | closed loop |"), "{md}");
}

/// `--plant-set` gives every trial a plant the model does not know: a box 1.5× the model's
/// is never lifted by `closed-loop --no-weight-estimate`, and is by `closed-loop`; the override is in the
/// table and its journal header, and a bad one is refused before any trial runs.
#[test]
fn table2_plant_set_runs_a_plant_the_model_does_not_know() {
    let scratch = Scratch::new("table2-plant-set");
    let successes = |extra: &[&str], dir: &str| {
        let mut args = vec![
            "experiment",
            "table2",
            "--trials",
            "1",
            "--cells",
            "nominal",
            "--controllers",
            "closed-loop",
            "--plant-set",
            "object.mass_kg=0.45",
            "--out",
            dir,
        ];
        args.extend_from_slice(extra);
        let out = run_in(scratch.path(), &args);
        assert!(out.status.success(), "{}", stderr(&out));
        let dir = scratch.path().join(dir);
        let text = std::fs::read_to_string(dir.join("table2.json")).unwrap();
        let json: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(json["plant_set"][0], "object.mass_kg=0.45", "{json}");
        let md = std::fs::read_to_string(dir.join("table2.md")).unwrap();
        assert!(md.contains("object.mass_kg=0.45"), "{md}");
        json["results"][0]["successes"].as_u64().unwrap()
    };
    assert_eq!(successes(&["--no-weight-estimate"], "model"), 0);
    assert_eq!(successes(&[], "weighed"), 1);
    for (bad, needle) in [
        ("object.mass_kg=-1", "object.mass_kg"),
        ("object.nonsense=1", "object.nonsense"),
    ] {
        let out = run_in(
            scratch.path(),
            &[
                "experiment",
                "table2",
                "--trials",
                "1",
                "--plant-set",
                bad,
                "--out",
                "bad",
            ],
        );
        assert_eq!(out.status.code(), Some(2), "{bad}: {}", stderr(&out));
        assert!(stderr(&out).contains("--plant-set"), "{}", stderr(&out));
        assert!(stderr(&out).contains(needle), "{}", stderr(&out));
    }
}

/// A knock that would end after the run is refused before the sweep (it used to draw a full
/// "calibrated" bar, then fail), and --at is named.
#[test]
fn calibrate_d2_refuses_a_knock_past_the_run() {
    let scratch = Scratch::new("calibrate-late");
    for at in ["1e308", "199.6", "-1"] {
        let out = run_in(scratch.path(), &["experiment", "calibrate-d2", "--at", at]);
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        assert!(stderr(&out).contains("--at"), "{}", stderr(&out));
        assert!(!stderr(&out).contains("calibrated"), "{}", stderr(&out));
    }
}
