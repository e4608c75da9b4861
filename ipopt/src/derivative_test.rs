//! Runs Ipopt's own derivative checker and returns its verdict (Ipopt only
//! prints it): the output goes to a temporary file that is parsed.

use std::fs;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::nlp::Nlp;
use crate::solver::Solver;
use crate::{OptionError, OptionValue, ProblemError, SolveError};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    First,
    Second,
}

/// What Ipopt's `derivative_test` said.
#[derive(Clone, Debug, PartialEq)]
pub struct DerivativeTestReport {
    /// Number of entries Ipopt flagged (its "detected N error(s)").
    pub errors: usize,
    /// The flagged lines (each starts with `*` in Ipopt's output).
    pub flagged: Vec<String>,
    /// True if Ipopt printed a final verdict at all.
    pub verdict_found: bool,
}

impl DerivativeTestReport {
    pub fn passed(&self) -> bool {
        self.verdict_found && self.errors == 0
    }
}

#[derive(Debug)]
pub enum DerivativeTestError {
    Option(OptionError),
    Solve(SolveError),
    Io(std::io::Error),
}

impl std::fmt::Display for DerivativeTestError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Option(e) => write!(f, "derivative test: {e}"),
            Self::Solve(e) => write!(f, "derivative test: {e}"),
            Self::Io(e) => write!(f, "derivative test output: {e}"),
        }
    }
}

impl std::error::Error for DerivativeTestError {}

fn temp_path() -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let k = COUNTER.fetch_add(1, Ordering::SeqCst);
    std::env::temp_dir().join(format!(
        "ipopt-derivative-test-{}-{k}.txt",
        std::process::id()
    ))
}

/// Checks the derivatives at the problem's initial point with a fresh solver
/// (`max_iter = 0`, so no optimisation step is taken). See [`DerivativeTest`]
/// for other points and extra options.
pub fn run<P: Nlp + ?Sized>(
    nlp: &mut P,
    order: Order,
    tolerance: f64,
) -> Result<DerivativeTestReport, DerivativeTestError> {
    DerivativeTest::new(order, tolerance).run(nlp)
}

/// Ipopt's derivative checker with options (e.g. `point_perturbation_radius`,
/// `derivative_test_perturbation`) and at chosen points.
#[derive(Clone, Debug)]
pub struct DerivativeTest {
    order: Order,
    tolerance: f64,
    options: Vec<(String, OptionValue)>,
}

impl DerivativeTest {
    pub fn new(order: Order, tolerance: f64) -> Self {
        Self {
            order,
            tolerance,
            options: Vec::new(),
        }
    }

    /// An extra Ipopt option for the checking solve (checked when it runs).
    pub fn option(mut self, name: &str, value: impl Into<OptionValue>) -> Self {
        self.options.push((name.to_owned(), value.into()));
        self
    }

    /// Checks at the problem's initial point.
    pub fn run<P: Nlp + ?Sized>(
        &self,
        nlp: &mut P,
    ) -> Result<DerivativeTestReport, DerivativeTestError> {
        self.check(nlp)
    }

    /// Checks at each point of `points` (one report per point, in order).
    pub fn run_at<P: Nlp + ?Sized>(
        &self,
        nlp: &mut P,
        points: &[Vec<f64>],
    ) -> Result<Vec<DerivativeTestReport>, DerivativeTestError> {
        let n = nlp.num_variables();
        let mut reports = Vec::with_capacity(points.len());
        for x in points {
            if x.len() != n {
                let e = ProblemError::Length {
                    what: "derivative test point".into(),
                    expected: n,
                    actual: x.len(),
                };
                return Err(DerivativeTestError::Solve(e.into()));
            }
            reports.push(self.check(&mut AtPoint {
                inner: &mut *nlp,
                x,
            })?);
        }
        Ok(reports)
    }

    fn check<P: Nlp + ?Sized>(
        &self,
        nlp: &mut P,
    ) -> Result<DerivativeTestReport, DerivativeTestError> {
        let path = temp_path();
        let mut solver = Solver::new().map_err(|e| DerivativeTestError::Solve(e.into()))?;
        let test = match self.order {
            Order::First => "first-order",
            Order::Second => "second-order",
        };
        let settings: [(&str, OptionValue); 6] = [
            ("derivative_test", test.into()),
            ("derivative_test_tol", self.tolerance.into()),
            ("derivative_test_print_all", "no".into()),
            ("max_iter", 0.into()),
            ("output_file", path.display().to_string().into()),
            ("file_print_level", 5.into()),
        ];
        let extra = self.options.iter().map(|(n, v)| (n.as_str(), v.clone()));
        for (name, value) in settings.into_iter().chain(extra) {
            solver
                .set_option(name, value)
                .map_err(DerivativeTestError::Option)?;
        }
        // max_iter = 0 ends in MaximumIterationsExceeded: expected here.
        match solver.solve(nlp) {
            Ok(_) | Err(SolveError::Failed(_)) => {}
            Err(e) => return Err(DerivativeTestError::Solve(e)),
        }
        drop(solver); // closes the output file
        let text = fs::read_to_string(&path).map_err(DerivativeTestError::Io);
        let _ = fs::remove_file(&path);
        Ok(parse(&text?))
    }
}

/// A problem whose initial point is `x` (Ipopt checks at the initial point).
struct AtPoint<'a, P: ?Sized> {
    inner: &'a mut P,
    x: &'a [f64],
}

impl<P: Nlp + ?Sized> Nlp for AtPoint<'_, P> {
    crate::forward_to_inner!(inner: num_variables, num_constraints, variable_bounds,
        constraint_bounds, jacobian_sparsity, hessian_sparsity, scaling, objective, gradient,
        constraints, jacobian_values, hessian_values);
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(self.x)
    }
}

fn parse(text: &str) -> DerivativeTestReport {
    let flagged: Vec<String> = text
        .lines()
        .filter(|l| l.starts_with('*'))
        .map(str::to_owned)
        .collect();
    let mut errors = 0;
    let mut verdict_found = false;
    for line in text.lines() {
        if line.contains("No errors detected by derivative checker") {
            verdict_found = true;
        } else if let Some(rest) = line.trim().strip_prefix("Derivative checker detected") {
            verdict_found = true;
            errors += rest
                .split_whitespace()
                .next()
                .and_then(|w| w.parse::<usize>().ok())
                .unwrap_or(1);
        }
    }
    DerivativeTestReport {
        errors,
        flagged,
        verdict_found,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_both_verdicts() {
        assert!(parse("No errors detected by derivative checker.\n").passed());
        let r = parse("* grad_f[1] = 1 ~ 2\nDerivative checker detected 1 error(s).\n");
        assert_eq!(r.errors, 1);
        assert_eq!(r.flagged.len(), 1);
        assert!(!parse("").passed());
    }
}
