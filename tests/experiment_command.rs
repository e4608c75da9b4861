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
    assert_eq!(results.len(), 10, "5 disturbances × open/closed loop");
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
            .filter(|l| l.starts_with("| Disturbance"))
            .count(),
        5,
        "{md}"
    );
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
        assert!(png.len() > 10_000, "{name} has content ({} bytes)", png.len());
    }
}
