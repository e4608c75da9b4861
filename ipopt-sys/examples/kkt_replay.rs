//! Replays dumped KKT systems (`TM_KKT_DUMP=DIR`, plain or .gz) through the
//! native solver: inertia against MUMPS's, backward error of the solve, and
//! the median native factorisation and solve times over `REPS` repetitions.
//!
//!     cargo run --release -p ipopt-sys --example kkt_replay -- DIR [REPS]
//!
//! `KKT_PIVOT_TOL` replaces the pivot test by a fixed relative tolerance;
//! `KKT_ANALYSIS_FROM=FILE` analyses every system with FILE's values (the
//! first factorisation of a solve, as Ipopt runs do) instead of its own.

use ipopt_sys::kkt::{dump::KktDump, KktSolver};
use std::io::Read;
use std::time::Instant;

fn read(path: &std::path::Path) -> String {
    let bytes = std::fs::read(path).expect("readable dump");
    if path.extension().is_some_and(|e| e == "gz") {
        let mut text = String::new();
        flate2::read::GzDecoder::new(&bytes[..])
            .read_to_string(&mut text)
            .expect("gzip");
        text
    } else {
        String::from_utf8(bytes).expect("utf-8")
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let mut args = std::env::args().skip(1);
    let dir = args.next().expect("usage: kkt_replay DIR [REPS]");
    let reps: usize = args.next().map_or(20, |r| r.parse().expect("REPS"));
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .expect("dump directory")
        .map(|e| e.expect("entry").path())
        .collect();
    paths.sort();
    println!("file n nnz_L mumps_neg native_neg factor_ms solve_ms backward_err status");
    for path in paths {
        let dump = KktDump::parse(&read(&path)).expect("valid dump");
        // As in an Ipopt run, the analysis may come from another matrix of
        // the same structure (the first factorisation of the solve).
        let analysed = std::env::var("KKT_ANALYSIS_FROM")
            .map(|p| KktDump::parse(&read(std::path::Path::new(&p))).expect("valid dump"));
        let first = analysed.as_ref().unwrap_or(&dump);
        let t = Instant::now();
        let mut solver =
            KktSolver::analyse(first.n, &first.rows, &first.cols, &first.values).expect("analysis");
        if let Ok(tol) = std::env::var("KKT_PIVOT_TOL") {
            solver.set_pivot_tolerance(tol.parse().expect("KKT_PIVOT_TOL"));
        }
        let analysis_ms = t.elapsed().as_secs_f64() * 1e3;
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let mut factor_ms = Vec::new();
        let mut outcome = None;
        for _ in 0..reps {
            let t = Instant::now();
            outcome = Some(solver.factor(&dump.values));
            factor_ms.push(t.elapsed().as_secs_f64() * 1e3);
        }
        match outcome.unwrap() {
            Err(e) => println!(
                "{name} {} {} {} - - - - fallback:{e:?}",
                dump.n,
                solver.factor_nonzeros(),
                dump.mumps_negative
            ),
            Ok(neg) => {
                let b = dump.rhs.clone().unwrap_or_else(|| vec![1.0; dump.n]);
                let mut solve_ms = Vec::new();
                let mut x = b.clone();
                let mut report = None;
                for _ in 0..reps {
                    x.copy_from_slice(&b);
                    let t = Instant::now();
                    report = Some(solver.solve(&mut x));
                    solve_ms.push(t.elapsed().as_secs_f64() * 1e3);
                }
                let report = report.unwrap();
                println!(
                    "{name} {} {} {} {neg} {:.4} {:.4} {:.2e} {} (analysis {analysis_ms:.2} ms, {} refinement steps)",
                    dump.n,
                    solver.factor_nonzeros(),
                    dump.mumps_negative,
                    median(factor_ms),
                    median(solve_ms),
                    dump.backward_error(&x, &b),
                    if neg == dump.mumps_negative { "ok" } else { "INERTIA-DIFFERS" },
                    report.refinement_steps,
                );
            }
        }
    }
}
