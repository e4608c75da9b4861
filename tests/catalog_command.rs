//! `tool-manip catalog` on a 1 × 2 × 2 selection: files, rows, classification and counts.

mod common;

use common::{assert_exit, run_in, stderr, stdout, Scratch};

#[test]
fn small_selection_writes_csv_and_markdown_with_counts() {
    let dir = Scratch::new("catalog-small");
    let out = run_in(
        dir.path(),
        &[
            "catalog",
            "--objects",
            "O1",
            "--tools",
            "T1,T3",
            "--floors",
            "S1,S3",
        ],
    );
    assert_exit(&out, 0);
    // O1 needs μ_A ≥ 0.35 at the start: S1 (0.35) is refused by the screen, S3 (0.5) plans.
    let counts = "4 combinations: 2 planned / 2 refused / 0 infeasible / 0 failed";
    assert!(stdout(&out).contains(counts), "{}", stdout(&out));
    assert!(
        stderr(&out).contains("4/4"),
        "progress bar: {}",
        stderr(&out)
    );

    let csv = std::fs::read_to_string(dir.path().join("out/catalog/catalog.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "object,tool,floor,goal_deg,outcome,objective,iterations,time_ms,reason"
    );
    assert_eq!(lines.len(), 5, "{csv}");
    let s1: Vec<&&str> = lines.iter().filter(|l| l.contains(",S1,")).collect();
    assert!(s1
        .iter()
        .all(|l| l.contains(",refused,") && l.contains("friction at A")));
    let s3: Vec<&&str> = lines.iter().filter(|l| l.contains(",S3,")).collect();
    assert!(s3.iter().all(|l| l.contains(",60.000,planned,")), "{s3:?}");

    let md = std::fs::read_to_string(dir.path().join("out/catalog/catalog.md")).unwrap();
    assert!(md.contains(counts), "{md}");
    assert!(md.contains("| S1 | 0 | 2 | 0 | 0 |") && md.contains("| T3 | 1 | 1 | 0 | 0 |"));
}

#[test]
fn explicit_goal_overrides_the_recommended_one() {
    let dir = Scratch::new("catalog-goal");
    let out = run_in(
        dir.path(),
        &[
            "catalog",
            "--objects",
            "o4",
            "--tools",
            "T1",
            "--floors",
            "S3",
            "--set",
            "task.goal_theta_o_rad=0.5",
            "--out",
            "sweep",
        ],
    );
    assert_exit(&out, 0);
    let csv = std::fs::read_to_string(dir.path().join("sweep/catalog.csv")).unwrap();
    assert!(
        csv.lines().nth(1).unwrap().starts_with("O4,T1,S3,28.648,"),
        "{csv}"
    );
}

#[test]
fn unknown_ids_and_keys_are_invalid_input() {
    let dir = Scratch::new("catalog-bad");
    let out = run_in(dir.path(), &["catalog", "--tools", "T9"]);
    assert_exit(&out, 2);
    assert!(stderr(&out).contains("T9"), "{}", stderr(&out));
    let out = run_in(
        dir.path(),
        &["catalog", "--objects", "O1", "--set", "bogus.key=1"],
    );
    assert_exit(&out, 2);
    assert!(stderr(&out).contains("bogus.key"), "{}", stderr(&out));
    // A whole swept entry would replace every row's (labelled O1 but planned as O3).
    for (spec, flag) in [
        ("object=O3", "--objects"),
        (" tool = \"T2\"", "--tools"),
        ("floor=S1", "--floors"),
    ] {
        let out = run_in(dir.path(), &["catalog", "--objects", "O1", "--set", spec]);
        assert_exit(&out, 2);
        assert!(stderr(&out).contains(flag), "{}", stderr(&out));
    }
}
