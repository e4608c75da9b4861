//! Solves Hock-Schittkowski problem 71 with Debian's Ipopt through the safe
//! layer, then re-solves it warm-started.

use ipopt::test_problems::Hs071;
use ipopt::{SolveControl, Solver};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut solver = Solver::new()?;
    solver.set_option("tol", 1e-9)?;
    let mut problem = Hs071::default();
    let cold = solver.solve(&mut problem)?;
    report("cold", &cold);
    solver.set_option("mu_init", 1e-6)?;
    solver.set_option("warm_start_bound_push", 1e-9)?;
    solver.set_option("warm_start_mult_bound_push", 1e-9)?;
    let warm_start = cold.warm_start();
    let warm = solver.solve_with(&mut problem, SolveControl::new().warm_start(&warm_start))?;
    report("warm", &warm);
    Ok(())
}

fn report(label: &str, s: &ipopt::Solution) {
    println!(
        "{label}: status {}, iterations {}, objective {:.7}, x = {:?}, re-optimised {}",
        s.status,
        s.stats.iterations,
        s.objective(),
        s.x().iter().map(|v| format!("{v:.4}")).collect::<Vec<_>>(),
        s.stats.reoptimized
    );
}
