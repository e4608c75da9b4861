//! Ipopt options for the trajectory optimisation (see PERF.md).

use ipopt::{OptionError, OptionValue, Solver};

/// The option set used for a cold TO solve, chosen from `cargo bench -p
/// tool-manip --bench planner` on P0: adaptive μ (35 → 22 iterations) and
/// SCOTCH ordering (its 15 ms analysis is repaid by 3× cheaper factorisations
/// than AMD); explicit ordering because auto switches with N; no MUMPS
/// scaling (it only added time here).
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerOptions {
    pub tol: f64,
    pub max_iter: i32,
    pub mu_strategy: &'static str,
    /// MUMPS ICNTL(7): 0 AMD, 2 AMF, 3 SCOTCH, 4 PORD, 5 METIS, 6 QAMD.
    pub mumps_pivot_order: i32,
    pub mumps_scaling: bool,
    pub print_level: i32,
    /// Anything else, applied last.
    pub extra: Vec<(String, OptionValue)>,
}

impl Default for PlannerOptions {
    fn default() -> Self {
        Self {
            tol: 1e-9,
            max_iter: 3000,
            mu_strategy: "adaptive",
            mumps_pivot_order: 3,
            mumps_scaling: false,
            print_level: 0,
            extra: Vec::new(),
        }
    }
}

impl PlannerOptions {
    pub fn apply(&self, solver: &mut Solver) -> Result<(), OptionError> {
        solver.set_option("tol", self.tol)?;
        solver.set_option("max_iter", self.max_iter)?;
        solver.set_option("mu_strategy", self.mu_strategy)?;
        solver.set_option("mumps_pivot_order", self.mumps_pivot_order)?;
        let scaling = if self.mumps_scaling { 77 } else { 0 };
        solver.set_option("mumps_scaling", scaling)?;
        solver.set_option(
            "mumps_permuting_scaling",
            if self.mumps_scaling { 7 } else { 0 },
        )?;
        solver.set_option("print_level", self.print_level)?;
        for (name, value) in &self.extra {
            solver.set_option(name, value.clone())?;
        }
        Ok(())
    }
}
