//! Ipopt options for the trajectory optimisation (see PERF.md).

use ipopt::{OptionError, OptionValue, Solver};

/// The option set used for a cold TO solve, chosen from `cargo bench -p
/// tool-manip --bench planner` on P0: adaptive μ (35 → 22 iterations) and
/// SCOTCH ordering (its 15 ms analysis is repaid by 3× cheaper factorisations
/// than AMD); explicit ordering because auto switches with N; no MUMPS
/// scaling (it only added time here). μ-based initial bound multipliers (22 → 17
/// iterations on P0, 2790 → 2462 over the catalogue's 120 plannable combinations, same
/// optima) and no forced refinement step (a solve is refined only when its residual
/// asks for it: 67 → 35 MUMPS solves on P0).
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerOptions {
    pub tol: f64,
    pub max_iter: i32,
    pub mu_strategy: &'static str,
    /// MUMPS ICNTL(7): 0 AMD, 2 AMF, 3 SCOTCH, 4 PORD, 5 METIS, 6 QAMD.
    pub mumps_pivot_order: i32,
    pub mumps_scaling: bool,
    /// Ipopt's `bound_mult_init_method`: "constant" (Ipopt's default) or "mu-based".
    pub bound_mult_init_method: &'static str,
    /// Ipopt's `min_refinement_steps` (Ipopt's default 1).
    pub min_refinement_steps: i32,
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
            bound_mult_init_method: "mu-based",
            min_refinement_steps: 0,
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
        solver.set_option("bound_mult_init_method", self.bound_mult_init_method)?;
        solver.set_option("min_refinement_steps", self.min_refinement_steps)?;
        solver.set_option("print_level", self.print_level)?;
        for (name, value) in &self.extra {
            solver.set_option(name, value.clone())?;
        }
        Ok(())
    }
}
