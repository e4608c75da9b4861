//! The hostile-user reproductions of issue 12: every one is an exit-2 error naming the value
//! before any work, or a correct result; outputs appear whole; an interrupted experiment keeps
//! its finished trials and resumes without redoing them; shards merge into one table.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};

use common::{assert_exit, run_in, stderr, stdout, Scratch, BIN};

/// Each probe of the issue, and a word its error must contain.
const REJECTED_BEFORE_WORK: &[(&[&str], &str)] = &[
    (
        &["simulate", "--set", "task.knot_period_s=1e300"],
        "task.knot_period_s",
    ),
    (
        &["simulate", "--set", "task.knot_period_s=1e-300"],
        "task.knot_period_s",
    ),
    (&["simulate", "--duration", "1e12"], "duration_s"),
    (
        &[
            "simulate",
            "--controller",
            "closed-loop",
            "--mpc-horizon-knots",
            "18446744073709551615",
        ],
        "--mpc-horizon-knots",
    ),
    (
        &[
            "simulate",
            "--controller",
            "closed-loop",
            "--mpc-rate-hz",
            "1e-300",
        ],
        "--mpc-rate-hz",
    ),
    (
        &[
            "simulate",
            "--disturbance",
            "push:object:t=10:F=1:at=nan,nan",
        ],
        "`at`",
    ),
    (
        &["simulate", "--disturbance", "push:object:t=10:F=1:at=inf,0"],
        "`at`",
    ),
    (
        &["simulate", "--disturbance", "knock:tool:t=10:F=-1:at=nan"],
        "`at`",
    ),
    (&["simulate", "--disturbance", "slip:1e9deg"], "60°"),
    (
        &["simulate", "--disturbance", "push:object:t=10:F=1e300"],
        "F = 1e300",
    ),
    (
        &["simulate", "--set", "tool.tip_width_m=1e9"],
        "tool.tip_width_m",
    ),
    (
        &["simulate", "--disturbance", "push:object:t=1e9:F=1"],
        "ends after the run",
    ),
    (
        &["simulate", "--disturbance", "push:object:t=-5:F=1"],
        "t = -5",
    ),
    (
        &["simulate", "--disturbance", "push:object:t=10:F=1:T=1e-300"],
        "T = 1e-300",
    ),
    (&["simulate", "--disturbance", "slip:10deg:junk"], ":junk"),
    (&["plan", "--set", "task.r=1e300"], "task.r"),
    (
        &["simulate", "--set", "object.pivot_m=[1e5,0]"],
        "object.pivot_m",
    ),
    (
        &[
            "experiment",
            "table2",
            "--seed",
            "18446744073709551615",
            "--trials",
            "2",
        ],
        "--seed 18446744073709551615",
    ),
    (
        &[
            "experiment",
            "figures",
            "--seed",
            "18446744073709551615",
            "--trials",
            "2",
        ],
        "seed",
    ),
    (
        &["experiment", "table2", "--shard", "2/2"],
        "I must be below N",
    ),
];

#[test]
fn every_reproduction_is_an_input_error_before_any_work() {
    let scratch = Scratch::new("probes");
    for (args, needle) in REJECTED_BEFORE_WORK {
        let mut all = args.to_vec();
        all.extend(["--out", "never"]);
        let out = run_in(scratch.path(), &all);
        assert_exit(&out, 2);
        let err = stderr(&out);
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        // Nothing was planned or written: no output, no journal, no staging directory.
        let left: Vec<_> = std::fs::read_dir(scratch.path()).unwrap().collect();
        assert!(left.is_empty(), "{args:?} left {left:?}");
    }
}

#[test]
fn out_must_be_a_directory_of_ours_and_is_checked_before_work() {
    let scratch = Scratch::new("out-check");
    std::fs::write(scratch.path().join("FILE"), "x").unwrap();
    let table2 = [
        "experiment",
        "table2",
        "--controllers",
        "open-loop",
        "--cells",
        "d1-5",
        "--trials",
        "1",
        "--d2-knock-n",
        "-1",
        "--out",
        "FILE",
    ];
    let out = run_in(scratch.path(), &table2);
    assert_exit(&out, 2);
    assert!(stderr(&out).contains("FILE exists and is not a directory"));
    assert!(
        !stderr(&out).contains("1/1"),
        "no trial ran: {}",
        stderr(&out)
    );
    let foreign = scratch.path().join("mine");
    std::fs::create_dir(&foreign).unwrap();
    std::fs::write(foreign.join("notes.txt"), "keep me").unwrap();
    let out = run_in(scratch.path(), &["simulate", "--out", "mine"]);
    assert_exit(&out, 2);
    assert!(
        stderr(&out).contains("no manifest.json"),
        "{}",
        stderr(&out)
    );
    assert_eq!(
        std::fs::read_to_string(foreign.join("notes.txt")).unwrap(),
        "keep me"
    );
}

fn summary_seed(dir: &Path) -> u64 {
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["seed"].as_u64().unwrap()
}

#[test]
fn a_new_run_replaces_the_old_one_whole_with_a_manifest() {
    let scratch = Scratch::new("replace");
    let out = run_in(scratch.path(), &["simulate", "--out", "D", "--seed", "7"]);
    assert_exit(&out, 0);
    let dir = scratch.path().join("D");
    assert_eq!(summary_seed(&dir), 7);
    // A failed run (its disturbance ends after the run) leaves seed 7's files untouched.
    let bad = [
        "simulate",
        "--out",
        "D",
        "--seed",
        "8",
        "--disturbance",
        "push:object:t=500:F=1",
    ];
    assert_exit(&run_in(scratch.path(), &bad), 2);
    assert_eq!(summary_seed(&dir), 7);
    let out = run_in(
        scratch.path(),
        &[
            "simulate",
            "--out",
            "D",
            "--seed",
            "8",
            "--disturbance",
            "slip:3deg",
        ],
    );
    assert_exit(&out, 0);
    assert_eq!(summary_seed(&dir), 8);
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
    assert!(manifest["run"]
        .as_str()
        .unwrap()
        .ends_with("--seed 8 --disturbance slip:3deg"));
    let names: Vec<&str> = manifest["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "sim.csv",
            "summary.json",
            "theta_o.svg",
            "theta_s.svg",
            "forces.svg",
            "timing.csv"
        ]
    );
    for name in &names {
        assert!(dir.join(name).is_file(), "{name}");
    }
    let entries: Vec<String> = std::fs::read_dir(scratch.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(entries, ["D"], "no staging directory is left");
}

/// A small open-loop Table II (fast; its outcomes are the same bytes run to run).
fn table2_args(trials: &str, out: &str) -> Vec<String> {
    [
        "experiment",
        "table2",
        "--controllers",
        "open-loop",
        "--cells",
        "d1-5,d1-10",
        "--trials",
        trials,
        "--d2-knock-n",
        "-1",
        "--out",
        out,
    ]
    .map(str::to_owned)
    .to_vec()
}

fn journal_records(path: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

#[test]
fn shards_merge_into_the_table_of_one_run() {
    let scratch = Scratch::new("shards");
    for shard in ["0/2", "1/2"] {
        let mut args = table2_args("3", &format!("s{}", &shard[..1]));
        args.extend(["--shard".into(), shard.into()]);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = run_in(scratch.path(), &args);
        assert_exit(&out, 0);
        assert!(
            stdout(&out).contains(&format!("shard {shard}: 3 trials")),
            "{}",
            stdout(&out)
        );
    }
    let jobs = |dir: &str| -> Vec<u64> {
        journal_records(&scratch.path().join(dir).join("journal.jsonl"))
            .iter()
            .map(|r| r["job"].as_u64().unwrap())
            .collect()
    };
    let mut s0 = jobs("s0");
    s0.sort();
    assert_eq!(s0, [0, 2, 4], "shard 0/2 runs the even jobs");
    // Merging a shard twice, or one shard alone, is refused: a table needs every trial once.
    let out = run_in(scratch.path(), &["experiment", "merge", "s0", "--out", "m"]);
    assert_exit(&out, 2);
    assert!(
        stderr(&out).contains("3 of 6 trials have no outcome"),
        "{}",
        stderr(&out)
    );
    let out = run_in(
        scratch.path(),
        &["experiment", "merge", "s0", "s1", "--out", "m"],
    );
    assert_exit(&out, 0);
    let merged: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(scratch.path().join("m/table2.json")).unwrap(),
    )
    .unwrap();
    let results = merged["results"].as_array().unwrap();
    assert_eq!(results.len(), 2);
    for r in results {
        let seeds: Vec<u64> = r["outcomes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|o| o["seed"].as_u64().unwrap())
            .collect();
        assert_eq!(seeds, [0, 1, 2], "every seed once, in order");
    }
    let md = std::fs::read_to_string(scratch.path().join("m/table2.md")).unwrap();
    assert!(
        md.contains("| Disturbance 1: initial in-grasp rotation 10° |"),
        "{md}"
    );
    // A shard of another configuration is named, not merged.
    let args = table2_args("2", "other");
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    assert_exit(&run_in(scratch.path(), &args), 0);
    let out = run_in(
        scratch.path(),
        &["experiment", "merge", "s0", "other", "--out", "m2"],
    );
    assert_exit(&out, 2);
    assert!(
        stderr(&out).contains("trials_per_cell = 2, this run has 3"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn sigint_keeps_finished_trials_and_resume_does_not_redo_them() {
    let scratch = Scratch::new("sigint");
    let args = table2_args("150", "t");
    let journal = scratch.path().join("t.journal.jsonl");
    let child = Command::new(BIN)
        .args(&args)
        .current_dir(scratch.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait (by polling, not by time) until some trials are journaled, then interrupt.
    while !journal.exists() || journal_records(&journal).len() < 3 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    assert_exit(&out, 130);
    let err = stderr(&out);
    assert!(
        err.contains("interrupted: ") && err.contains("--resume"),
        "{err}"
    );
    assert!(!scratch.path().join("t").exists(), "no half-written output");
    let before = journal_records(&journal);
    assert!(before.len() >= 3 && before.len() < 300, "{}", before.len());

    // Without --resume the journal is not started over.
    let plain: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = run_in(scratch.path(), &plain);
    assert_exit(&out, 2);
    assert!(stderr(&out).contains("add --resume"), "{}", stderr(&out));

    let mut resume = plain.clone();
    resume.push("--resume");
    let out = run_in(scratch.path(), &resume);
    assert_exit(&out, 0);
    assert!(!journal.exists(), "the journal moved into the output");
    let after = journal_records(&scratch.path().join("t/journal.jsonl"));
    assert_eq!(after.len(), 300);
    // The trials finished before the interrupt are kept as they were, not rerun.
    assert_eq!(&after[..before.len()], &before[..]);
    let mut jobs: Vec<u64> = after.iter().map(|r| r["job"].as_u64().unwrap()).collect();
    jobs.sort();
    assert_eq!(jobs, (0..300).collect::<Vec<u64>>());
}

#[test]
fn catalog_shards_merge_into_the_rows_of_one_sweep() {
    let scratch = Scratch::new("catalog-shards");
    let sweep = [
        "catalog",
        "--objects",
        "O1,O2",
        "--tools",
        "T1",
        "--floors",
        "S1,S3",
    ];
    let run = |extra: &[&str]| {
        let mut args = sweep.to_vec();
        args.extend(extra);
        let out = run_in(scratch.path(), &args);
        assert_exit(&out, 0);
    };
    run(&["--out", "whole"]);
    run(&["--shard", "0/2", "--out", "a"]);
    run(&["--shard", "1/2", "--out", "b"]);
    let out = run_in(
        scratch.path(),
        &["experiment", "merge", "a", "b", "--out", "m"],
    );
    assert_exit(&out, 0);
    assert!(
        stdout(&out).contains("4 combinations: 1 planned / 3 refused"),
        "{}",
        stdout(&out)
    );
    // Everything but the wall time of each plan (column 8) is the same.
    let rows = |dir: &str| -> Vec<String> {
        std::fs::read_to_string(scratch.path().join(dir).join("catalog.csv"))
            .unwrap()
            .lines()
            .map(|l| {
                let mut f: Vec<&str> = l.splitn(9, ',').collect();
                f.remove(7);
                f.join(",")
            })
            .collect()
    };
    assert_eq!(rows("whole"), rows("m"));
    assert_eq!(rows("m").len(), 5, "header and four combinations");
}

#[test]
fn exit_codes_are_documented_in_help_and_readme_alike() {
    let scratch = Scratch::new("help");
    let out = run_in(scratch.path(), &["--help"]);
    assert_exit(&out, 0);
    let help = stdout(&out);
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    for code in ["0", "1", "2", "3", "130"] {
        assert!(
            help.contains(&format!("\n  {code:<5}")),
            "--help lacks {code}: {help}"
        );
        assert!(
            readme.contains(&format!("\n| {code} | ")),
            "README lacks {code}"
        );
    }
    assert!(help.contains("rerun the same command with --resume"));
}
