//! Whether this Ipopt build can use a linear solver (or HSL scaling routine).
//!
//! Debian's Ipopt accepts `linear_solver ma27` (and the other HSL and Pardiso
//! names) as option values, then fails every solve with `InvalidOption`
//! because the library cannot be loaded. The only reliable test is to try: a
//! one-variable solve on a throwaway application, once per value per process.

use std::sync::Mutex;

use crate::error::EvalError;
use crate::nlp::Nlp;
use crate::options::OptionValue;
use crate::solver::Solver;
use crate::sparsity::Sparsity;
use crate::status::Status;

/// Options whose values name a library Ipopt loads at solve time, and the
/// value that is always built in (never probed).
const LOADED_AT_SOLVE: &[(&str, &str)] = &[
    ("linear_solver", "mumps"),
    ("linear_system_scaling", "none"),
];

static VERDICTS: Mutex<Vec<(String, String, Option<String>)>> = Mutex::new(Vec::new());

/// `Some(reason)` if setting `name = value` would make every solve fail.
pub(crate) fn refusal(name: &str, value: &OptionValue) -> Option<String> {
    let OptionValue::Str(value) = value else {
        return None;
    };
    let (_, built_in) = LOADED_AT_SOLVE.iter().find(|(n, _)| *n == name)?;
    if value == built_in {
        return None;
    }
    let mut verdicts = VERDICTS.lock().unwrap_or_else(|p| p.into_inner());
    if let Some((_, _, verdict)) = verdicts.iter().find(|(n, v, _)| n == name && v == value) {
        return verdict.clone();
    }
    let verdict = probe(name, value);
    verdicts.push((name.to_owned(), value.clone(), verdict.clone()));
    verdict
}

/// Solves min (x − 1)² with the option set; an `InvalidOption` (or an
/// option Ipopt rejects outright) means the value is unusable.
fn probe(name: &str, value: &str) -> Option<String> {
    let mut solver = match Solver::bare() {
        Ok(s) => s,
        Err(e) => return Some(format!("could not probe: {e}")),
    };
    let settings: [(&str, OptionValue); 2] = [("print_level", 0.into()), (name, value.into())];
    for (n, v) in settings {
        // A value Ipopt rejects outright is reported by set_option itself.
        if solver.apply_option(n, &v).is_err() {
            return None;
        }
    }
    match solver.solve(&mut Parabola) {
        Err(e) if e.status() == Some(Status::InvalidOption) => {
            let message = e.failed().and_then(|f| f.message.clone());
            Some(format!(
                "not available in this Ipopt build: {}",
                message.unwrap_or_else(|| "every solve ends in InvalidOption".into())
            ))
        }
        _ => None,
    }
}

/// min (x − 1)², the smallest problem that makes Ipopt load a linear solver.
struct Parabola;

impl Nlp for Parabola {
    fn num_variables(&self) -> usize {
        1
    }
    fn num_constraints(&self) -> usize {
        0
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower[0] = f64::NEG_INFINITY;
        upper[0] = f64::INFINITY;
    }
    fn constraint_bounds(&self, _: &mut [f64], _: &mut [f64]) {}
    fn initial_point(&self, x: &mut [f64]) {
        x[0] = 0.0;
    }
    fn jacobian_sparsity(&self) -> Sparsity {
        Sparsity::empty(0, 1)
    }
    fn hessian_sparsity(&self) -> Option<Sparsity> {
        Sparsity::lower_triangular(1, &[(0, 0)]).ok()
    }
    fn objective(&mut self, x: &[f64], _: bool) -> Result<f64, EvalError> {
        Ok((x[0] - 1.0).powi(2))
    }
    fn gradient(&mut self, x: &[f64], _: bool, g: &mut [f64]) -> Result<(), EvalError> {
        g[0] = 2.0 * (x[0] - 1.0);
        Ok(())
    }
    fn constraints(&mut self, _: &[f64], _: bool, _: &mut [f64]) -> Result<(), EvalError> {
        Ok(())
    }
    fn jacobian_values(&mut self, _: &[f64], _: bool, _: &mut [f64]) -> Result<(), EvalError> {
        Ok(())
    }
    fn hessian_values(
        &mut self,
        _: &[f64],
        _: bool,
        s: f64,
        _: &[f64],
        v: &mut [f64],
    ) -> Result<(), EvalError> {
        v[0] = 2.0 * s;
        Ok(())
    }
}
