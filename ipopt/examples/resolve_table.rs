//! The re-solve sequences of issue 13 as a table: one solver solving A then B, against a
//! fresh solver solving B. Each sequence runs in a child process so that a crash is a
//! row of the table (exit code), not the end of it.
//!
//! `cargo run --release -p ipopt --example resolve_table`

use std::process::Command;

use ipopt::test_problems::{hessian_switch_sequences, same_structure_sequences, Sequence};
use ipopt::{Solution, SolveError, Solver};

fn all() -> Vec<Sequence> {
    let mut v = same_structure_sequences();
    v.extend(hessian_switch_sequences());
    v
}

fn solver(options: &[(&str, &str)]) -> Solver {
    let mut s = Solver::new().expect("solver");
    s.set_option("tol", 1e-9).expect("tol");
    for (name, value) in options {
        s.set_option(name, *value).expect("option");
    }
    s
}

fn reason(stats: &ipopt::SolveStats) -> String {
    stats
        .fresh_reason
        .as_ref()
        .map_or(String::new(), |r| format!(" [fresh: {r}]"))
}

fn describe(r: &Result<Solution, SolveError>) -> (String, usize, bool, Vec<f64>, f64) {
    match r {
        Ok(s) => (
            format!("Ok({}){}", s.status, reason(&s.stats)),
            s.stats.iterations,
            s.stats.reoptimized,
            s.x().to_vec(),
            s.objective(),
        ),
        Err(SolveError::Failed(f)) => {
            let (x, obj) = f
                .last_iterate
                .as_ref()
                .map_or((vec![], f64::NAN), |it| (it.x.clone(), it.objective));
            (
                format!("Err({})", f.status),
                f.stats.iterations,
                f.stats.reoptimized,
                x,
                obj,
            )
        }
        Err(e) => (format!("Err({e})"), 0, false, vec![], f64::NAN),
    }
}

fn run_one(seq: &mut Sequence) {
    let mut shared = solver(&seq.before);
    let _ = shared.solve(&mut *seq.first);
    for (name, value) in &seq.between {
        shared.set_option(name, *value).expect("option");
    }
    let again = describe(&shared.solve(&mut *seq.second));
    let mut options = seq.before.clone();
    options.extend(seq.between.iter().copied());
    let fresh = describe(&solver(&options).solve(&mut *seq.second));
    let status = |s: &str| s.split(" [").next().unwrap_or("").to_owned();
    let same = status(&again.0) == status(&fresh.0)
        && again.1 == fresh.1
        && again
            .3
            .iter()
            .map(|v| v.to_bits())
            .eq(fresh.3.iter().map(|v| v.to_bits()));
    let dx = again
        .3
        .iter()
        .zip(&fresh.3)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "| {} | {} it {} reopt {} f {:.6e} | {} it {} f {:.6e} | max|Δx| {:.3e} | {} |",
        seq.name,
        again.0,
        again.1,
        again.2,
        again.4,
        fresh.0,
        fresh.1,
        fresh.4,
        dx,
        if same { "same" } else { "DIFFERENT" }
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(k) = args.get(1).and_then(|a| a.parse::<usize>().ok()) {
        run_one(&mut all().swap_remove(k));
        return;
    }
    println!("| sequence | re-used solver | fresh solver | difference | verdict |");
    println!("|---|---|---|---|---|");
    for (k, seq) in all().iter().enumerate() {
        let out = Command::new(&args[0])
            .arg(k.to_string())
            .output()
            .expect("child");
        let text = String::from_utf8_lossy(&out.stdout);
        let row = text.lines().find(|l| l.starts_with('|'));
        match (row, out.status.code()) {
            (Some(row), Some(0)) => println!("{row}"),
            (_, code) => println!(
                "| {} | CRASH (exit {:?}, signal {:?}) | | | CRASH |",
                seq.name,
                code,
                std::os::unix::process::ExitStatusExt::signal(&out.status)
            ),
        }
    }
}
