//! The same command twice gives the same bytes in every result file, in two processes (so
//! neither thread timing nor a clock-seeded ordering can leak in); only `timing.csv`, the
//! wall time of each solve, may differ, and `manifest.json`, which names the run (its command
//! line holds the two runs' different --out).

mod common;

use common::{run_in, stderr, Scratch};

fn files_of(dir: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .expect("output directory")
        .map(|e| e.unwrap().path())
        .filter(|p| {
            !["timing.csv", "manifest.json"].contains(&p.file_name().unwrap().to_str().unwrap())
        })
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).unwrap())
        })
        .collect();
    files.sort();
    files
}

fn assert_same_bytes_twice(name: &str, args: &[&str]) {
    let scratch = Scratch::new(name);
    for out in ["a", "b"] {
        let mut full = args.to_vec();
        full.extend(["--out", out]);
        let run = run_in(scratch.path(), &full);
        assert!(run.status.success(), "{}", stderr(&run));
    }
    let (a, b) = (
        files_of(&scratch.path().join("a")),
        files_of(&scratch.path().join("b")),
    );
    assert!(
        a.len() >= 3,
        "{:?}",
        a.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    for ((name_a, bytes_a), (name_b, bytes_b)) in a.iter().zip(&b) {
        assert_eq!(name_a, name_b);
        assert!(bytes_a == bytes_b, "{name_a} differs between two runs");
    }
}

#[test]
fn plan_twice_gives_the_same_bytes() {
    assert_same_bytes_twice("det-plan", &["plan"]);
}

#[test]
fn a_knocked_closed_loop_trial_twice_gives_the_same_bytes() {
    assert_same_bytes_twice(
        "det-closed",
        &[
            "simulate",
            "--controller",
            "closed-loop",
            "--randomize",
            "--seed",
            "3",
            "--duration",
            "50",
            "--disturbance",
            "knock:tool:t=40:F=-1.20:T=0.5",
        ],
    );
}
