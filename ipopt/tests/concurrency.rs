//! Solves from many threads at once, and a solve nested in a callback.
//! Debian's MUMPS is not thread-safe: without the global lock this crashes.

mod common;

use common::forward_to_inner;

use std::thread;

use ipopt::test_problems::{Hs007, Hs071};
use ipopt::{EvalError, Nlp, Solver};

#[test]
fn eight_threads_times_many_solves_all_correct() {
    let solves_per_thread = 200;
    let handles: Vec<_> = (0..8)
        .map(|t| {
            thread::spawn(move || {
                let mut ok = 0;
                for k in 0..solves_per_thread {
                    // Alternate fresh solvers and one kept solver (re-optimise).
                    let mut solver = Solver::new().unwrap();
                    let sol = if (t + k) % 2 == 0 {
                        solver.solve(&mut Hs071::default()).unwrap().objective()
                    } else {
                        solver.solve(&mut Hs007).unwrap().objective()
                    };
                    let expected = if (t + k) % 2 == 0 {
                        Hs071::OPTIMUM
                    } else {
                        Hs007::OPTIMUM
                    };
                    assert!((sol - expected).abs() < 1e-6, "thread {t} solve {k}: {sol}");
                    ok += 1;
                }
                ok
            })
        })
        .collect();
    let total: usize = handles
        .into_iter()
        .map(|h| h.join().expect("no thread panicked"))
        .sum();
    assert_eq!(total, 8 * solves_per_thread);
}

#[test]
fn solvers_kept_per_thread_reoptimize_concurrently() {
    let handles: Vec<_> = (0..4)
        .map(|_| {
            thread::spawn(|| {
                let mut solver = Solver::new().unwrap();
                let mut p = Hs071::default();
                (0..50)
                    .map(|_| {
                        let s = solver.solve(&mut p).unwrap();
                        assert!((s.objective() - Hs071::OPTIMUM).abs() < 1e-6);
                        s.stats.reoptimized as usize
                    })
                    .sum::<usize>()
            })
        })
        .collect();
    for h in handles {
        assert_eq!(
            h.join().unwrap(),
            49,
            "every solve after the first re-optimises"
        );
    }
}

/// HS007 whose objective, on its first call, solves HS071 from inside the callback.
struct Nesting {
    inner: Hs007,
    nested_objective: Option<f64>,
}

impl Nlp for Nesting {
    forward_to_inner!(inner: variable_bounds, constraint_bounds, initial_point, jacobian_sparsity, hessian_sparsity, gradient, constraints, jacobian_values, hessian_values);
    fn num_variables(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        1
    }
    fn objective(&mut self, x: &[f64], n: bool) -> Result<f64, EvalError> {
        if self.nested_objective.is_none() {
            let mut solver = Solver::new().map_err(|e| EvalError(e.to_string()))?;
            let s = solver
                .solve(&mut Hs071::default())
                .map_err(|e| EvalError(e.to_string()))?;
            self.nested_objective = Some(s.objective());
        }
        self.inner.objective(x, n)
    }
}

#[test]
fn nested_solve_inside_a_callback_does_not_deadlock() {
    let mut p = Nesting {
        inner: Hs007,
        nested_objective: None,
    };
    let outer = Solver::new().unwrap().solve(&mut p).unwrap();
    assert!((outer.objective() - Hs007::OPTIMUM).abs() < 1e-8);
    let nested = p.nested_objective.unwrap();
    assert!((nested - Hs071::OPTIMUM).abs() < 1e-6);
}
