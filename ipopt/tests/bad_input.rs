//! Bad problem data is a typed error before Ipopt runs, and never spoils a
//! later solve.

mod common;

use common::forward_to_inner;

use ipopt::test_problems::Hs071;
use ipopt::{Nlp, ProblemError, SolveControl, SolveError, Solver, Sparsity, WarmStart};

/// HS071 with one thing broken.
#[derive(Clone, Default)]
struct Broken {
    inner: Hs071,
    x_l: Option<(usize, f64)>,
    x_u: Option<(usize, f64)>,
    g_l: Option<(usize, f64)>,
    x0: Option<(usize, f64)>,
    n: Option<usize>,
    jac: Option<Vec<(usize, usize)>>,
    hess: Option<Vec<(usize, usize)>>,
    skip_bounds: bool,
}

impl Nlp for Broken {
    forward_to_inner!(inner: objective, gradient, constraints, jacobian_values, hessian_values);
    fn num_variables(&self) -> usize {
        self.n.unwrap_or(4)
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn variable_bounds(&self, l: &mut [f64], u: &mut [f64]) {
        if self.skip_bounds {
            return;
        }
        if l.len() == 4 {
            self.inner.variable_bounds(l, u);
        }
        if let Some((i, v)) = self.x_l {
            l[i] = v;
        }
        if let Some((i, v)) = self.x_u {
            u[i] = v;
        }
    }
    fn constraint_bounds(&self, l: &mut [f64], u: &mut [f64]) {
        self.inner.constraint_bounds(l, u);
        if let Some((i, v)) = self.g_l {
            l[i] = v;
        }
    }
    fn initial_point(&self, x: &mut [f64]) {
        if x.len() == 4 {
            self.inner.initial_point(x);
        }
        if let Some((i, v)) = self.x0 {
            x[i] = v;
        }
    }
    fn jacobian_sparsity(&self) -> Sparsity {
        match &self.jac {
            Some(e) => Sparsity::new(2, 4, e).unwrap_or_else(|_| Sparsity::empty(3, 4)),
            None => self.inner.jacobian_sparsity(),
        }
    }
    fn hessian_sparsity(&self) -> Option<Sparsity> {
        match &self.hess {
            Some(e) => Some(Sparsity::lower_triangular(5, e).unwrap()),
            None => self.inner.hessian_sparsity(),
        }
    }
}

fn problem_error(mut p: Broken) -> ProblemError {
    let mut solver = Solver::new().unwrap();
    let err = match solver.solve(&mut p) {
        Err(SolveError::Problem(e)) => e,
        other => panic!("expected a problem error, got {other:?}"),
    };
    // The same solver still solves a good problem afterwards.
    let sol = solver.solve(&mut Hs071::default()).unwrap();
    assert!((sol.objective() - Hs071::OPTIMUM).abs() < 1e-6);
    err
}

#[test]
fn nan_bounds_and_start_points() {
    let e = problem_error(Broken {
        x_l: Some((2, f64::NAN)),
        ..Default::default()
    });
    assert!(
        matches!(
            e,
            ProblemError::NotFinite {
                what: "variable bounds",
                index: 2,
                ..
            }
        ),
        "{e}"
    );
    let e = problem_error(Broken {
        g_l: Some((1, f64::NAN)),
        ..Default::default()
    });
    assert!(
        matches!(
            e,
            ProblemError::NotFinite {
                what: "constraint bounds",
                index: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = problem_error(Broken {
        x0: Some((3, f64::NAN)),
        ..Default::default()
    });
    assert!(
        matches!(
            e,
            ProblemError::NotFinite {
                what: "initial point",
                index: 3,
                ..
            }
        ),
        "{e}"
    );
    let e = problem_error(Broken {
        x0: Some((0, f64::INFINITY)),
        ..Default::default()
    });
    assert!(
        matches!(
            e,
            ProblemError::NotFinite {
                what: "initial point",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn infinite_bounds_on_the_wrong_side() {
    let e = problem_error(Broken {
        x_l: Some((1, f64::INFINITY)),
        ..Default::default()
    });
    assert!(
        matches!(e, ProblemError::InfiniteBound { index: 1, .. }),
        "{e}"
    );
    let e = problem_error(Broken {
        x_u: Some((1, f64::NEG_INFINITY)),
        ..Default::default()
    });
    assert!(
        matches!(e, ProblemError::InfiniteBound { index: 1, .. }),
        "{e}"
    );
}

#[test]
fn unwritten_bounds_are_caught() {
    let e = problem_error(Broken {
        skip_bounds: true,
        ..Default::default()
    });
    assert!(
        matches!(
            e,
            ProblemError::NotFinite {
                what: "variable bounds",
                index: 0,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn inverted_bounds() {
    let e = problem_error(Broken {
        x_l: Some((0, 6.0)),
        ..Default::default()
    });
    assert!(
        matches!(e, ProblemError::InvertedBounds { index: 0, .. }),
        "{e}"
    );
    let e = problem_error(Broken {
        g_l: Some((1, 41.0)),
        ..Default::default()
    });
    assert!(
        matches!(
            e,
            ProblemError::InvertedBounds {
                what: "constraint bounds",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn wrong_pattern_shape() {
    // A Jacobian pattern declared for 3 rows while m = 2.
    let e = problem_error(Broken {
        jac: Some(vec![(5, 0)]),
        ..Default::default()
    });
    assert!(matches!(e, ProblemError::Length { .. }), "{e}");
    let e = problem_error(Broken {
        hess: Some(vec![(0, 0)]),
        ..Default::default()
    });
    assert!(matches!(e, ProblemError::Length { .. }), "{e}");
}

#[test]
fn no_variables() {
    let e = problem_error(Broken {
        n: Some(0),
        ..Default::default()
    });
    assert_eq!(e, ProblemError::NoVariables);
}

#[test]
fn out_of_range_negative_and_upper_triangle_indices() {
    assert!(Sparsity::new(2, 4, &[(0, 4)]).is_err());
    assert!(Sparsity::new(2, 4, &[(2, 0)]).is_err());
    assert!(Sparsity::from_i32(2, 4, &[-1], &[0], false).is_err());
    assert!(Sparsity::from_i32(4, 4, &[0], &[-3], true).is_err());
    let e = Sparsity::lower_triangular(4, &[(1, 2)]).unwrap_err();
    assert!(e.to_string().contains("upper triangle"), "{e}");
}

#[test]
fn bad_warm_starts() {
    let mut solver = Solver::new().unwrap();
    let mut p = Hs071::default();
    let good = solver.solve(&mut p).unwrap().warm_start();
    let cases = [
        WarmStart {
            x: vec![1.0; 3],
            ..good.clone()
        },
        WarmStart {
            lambda: vec![f64::NAN, 0.0],
            ..good.clone()
        },
        WarmStart {
            z_l: vec![-1.0, 0.0, 0.0, 0.0],
            ..good.clone()
        },
    ];
    for ws in &cases {
        let r = solver.solve_with(&mut p, SolveControl::new().warm_start(ws));
        assert!(matches!(r, Err(SolveError::Problem(_))), "{r:?}");
    }
    assert!(solver
        .solve_with(&mut p, SolveControl::new().warm_start(&good))
        .is_ok());
}

/// One variable declared too many. Its patterns (built for 4 columns) say so
/// first; with patterns sized for 5, the bounds written for 4 do.
#[test]
fn one_variable_too_many_is_a_length_error() {
    let e = problem_error(Broken {
        n: Some(5),
        ..Default::default()
    });
    assert!(
        matches!(&e, ProblemError::Length { expected: 5, actual: 4, what } if what.contains("jacobian")),
        "{e}"
    );

    /// Patterns for n = 5, bounds and start point still written for 4.
    struct Wide {
        inner: Hs071,
    }
    impl Nlp for Wide {
        forward_to_inner!(inner: objective, gradient, constraints, jacobian_values, hessian_values);
        fn num_variables(&self) -> usize {
            5
        }
        fn num_constraints(&self) -> usize {
            2
        }
        fn variable_bounds(&self, l: &mut [f64], u: &mut [f64]) {
            self.inner.variable_bounds(&mut l[..4], &mut u[..4])
        }
        fn constraint_bounds(&self, l: &mut [f64], u: &mut [f64]) {
            self.inner.constraint_bounds(l, u)
        }
        fn initial_point(&self, x: &mut [f64]) {
            self.inner.initial_point(&mut x[..4])
        }
        fn jacobian_sparsity(&self) -> Sparsity {
            let entries: Vec<_> = (0..8).map(|k| (k / 4, k % 4)).collect();
            Sparsity::new(2, 5, &entries).unwrap()
        }
        fn hessian_sparsity(&self) -> Option<Sparsity> {
            Sparsity::lower_triangular(5, &[(0, 0)]).ok()
        }
    }
    let mut solver = Solver::new().unwrap();
    let e = match solver.solve(&mut Wide {
        inner: Hs071::default(),
    }) {
        Err(SolveError::Problem(e)) => e,
        other => panic!("expected a problem error, got {other:?}"),
    };
    assert!(
        matches!(&e, ProblemError::Length { expected: 5, actual: 4, what } if what.contains("variable bounds")),
        "{e}"
    );
}
