//! The finite-difference checkers and Ipopt's own derivative test find a
//! planted error and a missing pattern entry, and pass a correct problem.

mod common;

use common::forward_to_inner;

use ipopt::derivative_test::{self, Order};
use ipopt::fd::{check_hessian, check_jacobian, FdOptions};
use ipopt::test_problems::Hs071;
use ipopt::{EvalError, Nlp, Sparsity};

/// HS071 with a wrong Jacobian entry or a Jacobian pattern missing (1, 3).
struct Wrong {
    inner: Hs071,
    bad_value: bool,
    drop_entry: bool,
    bad_hessian: bool,
}

impl Nlp for Wrong {
    forward_to_inner!(inner: variable_bounds, constraint_bounds, hessian_sparsity, objective, gradient, constraints);
    fn num_variables(&self) -> usize {
        4
    }
    fn num_constraints(&self) -> usize {
        2
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&[1.5, 4.0, 3.5, 1.2]);
    }
    fn jacobian_sparsity(&self) -> Sparsity {
        let n = if self.drop_entry { 7 } else { 8 };
        let entries: Vec<_> = (0..n).map(|k| (k / 4, k % 4)).collect();
        Sparsity::new(2, 4, &entries).unwrap()
    }
    fn jacobian_values(&mut self, x: &[f64], n: bool, v: &mut [f64]) -> Result<(), EvalError> {
        let mut full = [0.0; 8];
        self.inner.jacobian_values(x, n, &mut full)?;
        if self.bad_value {
            full[5] *= 1.1;
        }
        v.copy_from_slice(&full[..v.len()]);
        Ok(())
    }
    fn hessian_values(
        &mut self,
        x: &[f64],
        n: bool,
        s: f64,
        l: &[f64],
        v: &mut [f64],
    ) -> Result<(), EvalError> {
        self.inner.hessian_values(x, n, s, l, v)?;
        if self.bad_hessian {
            v[4] += 0.5;
        }
        Ok(())
    }
}

fn wrong(bad_value: bool, drop_entry: bool, bad_hessian: bool) -> Wrong {
    Wrong {
        inner: Hs071::default(),
        bad_value,
        drop_entry,
        bad_hessian,
    }
}

const X: [f64; 4] = [1.5, 4.0, 3.5, 1.2];

#[test]
fn fd_finds_wrong_value_and_missing_entry() {
    let opts = FdOptions::default();
    assert!(check_jacobian(&mut wrong(false, false, false), &X, &opts)
        .unwrap()
        .passed());
    let r = check_jacobian(&mut wrong(true, false, false), &X, &opts).unwrap();
    assert_eq!(r.mismatches.len(), 1);
    assert_eq!((r.mismatches[0].row, r.mismatches[0].col), (1, 1));
    let r = check_jacobian(&mut wrong(false, true, false), &X, &opts).unwrap();
    assert!(r.mismatches.is_empty());
    assert_eq!(r.outside_pattern.len(), 1);
    assert_eq!((r.outside_pattern[0].row, r.outside_pattern[0].col), (1, 3));
    let r = check_hessian(&mut wrong(false, false, true), &X, 1.0, &[0.5, 0.2], &opts).unwrap();
    assert_eq!(r.mismatches.len(), 1);
    assert_eq!((r.mismatches[0].row, r.mismatches[0].col), (2, 1));
}

#[test]
fn ipopt_derivative_test_verdicts() {
    let good = derivative_test::run(&mut wrong(false, false, false), Order::Second, 1e-4).unwrap();
    assert!(good.passed(), "{good:?}");
    let bad = derivative_test::run(&mut wrong(true, false, false), Order::First, 1e-4).unwrap();
    assert!(bad.verdict_found && bad.errors >= 1, "{bad:?}");
    let bad = derivative_test::run(&mut wrong(false, false, true), Order::Second, 1e-4).unwrap();
    assert!(bad.errors >= 1, "{bad:?}");
}

#[test]
fn ipopt_derivative_test_with_options_and_at_chosen_points() {
    use ipopt::derivative_test::{DerivativeTest, DerivativeTestError};
    let test = DerivativeTest::new(Order::First, 1e-4)
        .option("point_perturbation_radius", 0.0)
        .option("derivative_test_perturbation", 1e-7);
    assert!(test.run(&mut wrong(false, false, false)).unwrap().passed());
    // The planted error scales the ∂g₂/∂x₂ = 2x₂ entry: it vanishes at x₂ = 0
    // (with x₂ ≥ 1 relaxed: from a start outside the bounds Ipopt checked another point).
    let mut x_at_zero = X.to_vec();
    x_at_zero[1] = 0.0;
    let mut p = ipopt::test_problems::Rebound::new(wrong(true, false, false));
    p.x_l[1] = Some(-10.0);
    let reports = test.run_at(&mut p, &[X.to_vec(), x_at_zero]).unwrap();
    assert_eq!(reports.len(), 2);
    assert!(
        !reports[0].passed() && reports[0].errors >= 1,
        "{:?}",
        reports[0]
    );
    assert!(reports[1].passed(), "{:?}", reports[1]);
    // A point of the wrong length, and a bad option, are typed errors.
    let e = test.run_at(&mut wrong(false, false, false), &[vec![1.0; 3]]);
    assert!(matches!(e, Err(DerivativeTestError::Solve(_))), "{e:?}");
    let e = DerivativeTest::new(Order::First, 1e-4)
        .option("point_perturbation_radius", -1.0)
        .run(&mut wrong(false, false, false));
    assert!(matches!(e, Err(DerivativeTestError::Option(_))), "{e:?}");
}
