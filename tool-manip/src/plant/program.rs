//! The per-step convex program of MODEL.md §3.2, assembled for Clarabel and solved.
//!
//! In Δq (all 9 coordinates) plus the grasp epigraph variable τ:
//!
//! ```text
//! min  ½ Δqᵀ H Δq − gᵀ Δq + τ
//! s.t. φ_i + (J_n,i ± μ_i J_t,i) Δq ≥ 0        (2 rows per contact, multipliers λ±)
//!      −Δq_max ≤ Δq ≤ Δq_max
//!      τ ≥ ‖D J_ξ Δq‖                            (SOC of dimension 4)
//! ```
//!
//! with H = diag(K) ⊕ εM_T/h² ⊕ εM_O/h² and g the constant generalised forces (stiffness wrench
//! K(q_cmd − q_G) + F_ff on the gripper, gravity and external forces on the tool and object).
//!
//! Units: the cost is an energy (J), so the stationarity condition Hx − g = Σ J_iᵀλ_i + J_ξᵀw
//! is a force balance and the multipliers *are* forces: λ± in N, w = D z_{1:3} in (N, N, N·m).
//! No 1/h appears; that factor belongs to the velocity form of Pang & Tedrake, whose cost is
//! the energy times h and whose multipliers are impulses.
//!
//! Scaling for the interior-point tolerances: Clarabel works with x = Δq/ℓ (ℓ = 1 mm, so mm and
//! mrad) and the cost in mJ. Forces, Jacobians and multipliers are unchanged by that choice;
//! only H → ℓH, φ → φ/ℓ and the bounds → Δq_max/ℓ. Without it a typical step (10–100 µm, cost
//! ~1e-7 J) sits at Clarabel's absolute tolerance 1e-8.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT::NonnegativeConeT,
    SupportedConeT::SecondOrderConeT,
};

use super::contact::Contact;
use super::error::PlantError;
use super::state::NQ;

/// Variables: Δq and τ.
const NX: usize = NQ + 1;
/// Index of τ.
const TAU: usize = NQ;
/// ℓ: Clarabel's length unit (m).
const LENGTH_SCALE_M: f64 = 1e-3;
/// Dimension of the grasp cone (τ, DΔξ).
const SOC_DIM: usize = 4;

/// Everything of one step except the contacts.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct StepTerms {
    /// H, symmetric (only the upper triangle is read).
    pub hessian: [[f64; NQ]; NQ],
    /// g: constant generalised forces (N, N, N·m per body).
    pub force: [f64; NQ],
    /// J_ξ.
    pub grasp_jacobian: [[f64; NQ]; 3],
    /// D = (f_max, f_max, m_max).
    pub grasp_limit: [f64; 3],
    /// Per-body bound on |Δx|, |Δy|, |Δθ|.
    pub max_step: [f64; 3],
}

/// The solved step.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct StepSolution {
    pub dq: [f64; NQ],
    /// (f_n, f_t) per contact, in the order of the contact list (N).
    pub contact_forces: Vec<(f64, f64)>,
    /// Gripper → tool wrench: force in Σ_G (N), moment about S′ (N·m).
    pub grasp_wrench: [f64; 3],
    pub iterations: u32,
    /// Clarabel stopped at its reduced tolerances (`AlmostSolved`).
    pub reduced_accuracy: bool,
    /// The program was infeasible with the penetrations resolved in one step (bodies
    /// wedged beyond the Δq bound) and was solved with them held instead (gaps clamped at
    /// 0: Δq = 0 is then feasible, so this retry always has a solution).
    pub penetration_held: bool,
}

/// Reusable buffers of the program (row-major dense A, b); one per plant.
#[derive(Clone, Debug, Default)]
pub(crate) struct StepProgram {
    rows: Vec<[f64; NX]>,
    rhs: Vec<f64>,
}

impl StepProgram {
    /// Assembles and solves the step program. `time_s` only labels errors.
    pub fn solve(
        &mut self,
        terms: &StepTerms,
        contacts: &[Contact],
        time_s: f64,
    ) -> Result<StepSolution, PlantError> {
        self.assemble_rows(terms, contacts);
        self.check_finite(terms, time_s)?;
        let mut solver = self.run_clarabel(terms, contacts.len(), time_s)?;
        let wedged = solver.solution.status == SolverStatus::PrimalInfeasible
            && contacts.iter().any(|c| c.gap_m < 0.0);
        if wedged {
            self.hold_penetrations(contacts.len());
            solver = self.run_clarabel(terms, contacts.len(), time_s)?;
        }
        let solution = &solver.solution;
        let reduced_accuracy = match solution.status {
            SolverStatus::Solved => false,
            SolverStatus::AlmostSolved => true,
            status => {
                return Err(PlantError::SolverFailed {
                    time_s,
                    status,
                    iterations: solution.iterations,
                })
            }
        };
        let mut step = extract(terms, contacts, &solution.x, &solution.z, time_s)?;
        step.iterations = solution.iterations;
        step.reduced_accuracy = reduced_accuracy;
        step.penetration_held = wedged;
        Ok(step)
    }

    /// Clamps the contact rows' gaps at 0: no penetration deepens, none must be resolved.
    fn hold_penetrations(&mut self, n_contacts: usize) {
        for b in &mut self.rhs[..2 * n_contacts] {
            *b = b.max(0.0);
        }
    }

    /// Huge-but-finite inputs can overflow in the products of the assembly; Clarabel must never
    /// see a non-finite number (it has no defined behaviour for one).
    fn check_finite(&self, terms: &StepTerms, time_s: f64) -> Result<(), PlantError> {
        let finite = |v: &f64| v.is_finite();
        let all_finite = terms.hessian.iter().flatten().all(finite)
            && terms.force.iter().all(finite)
            && self.rows.iter().flatten().all(finite)
            && self.rhs.iter().all(finite);
        if all_finite {
            Ok(())
        } else {
            Err(PlantError::InvalidInput {
                what: format!("non-finite step program at t = {time_s} s (inputs too large)"),
            })
        }
    }

    /// Builds Clarabel's problem from the assembled rows and runs the interior-point method.
    fn run_clarabel(
        &self,
        terms: &StepTerms,
        n_contacts: usize,
        time_s: f64,
    ) -> Result<DefaultSolver<f64>, PlantError> {
        let p = upper_triangle_csc(&terms.hessian);
        let mut q = [0.0; NX];
        for (qk, gk) in q.iter_mut().zip(terms.force) {
            *qk = -gk;
        }
        q[TAU] = 1.0;
        let a = dense_rows_to_csc(&self.rows);
        let n_linear = 2 * n_contacts + 2 * NQ;
        let cones = [NonnegativeConeT(n_linear), SecondOrderConeT(SOC_DIM)];
        let mut solver =
            DefaultSolver::new(&p, &q, &a, &self.rhs, &cones, settings()).map_err(|e| {
                PlantError::SolverSetup {
                    time_s,
                    source: std::sync::Arc::new(e),
                }
            })?;
        solver.solve();
        Ok(solver)
    }

    /// Rows of A and b (Ax + s = b, s in the cones): contacts, then the box, then the SOC.
    fn assemble_rows(&mut self, terms: &StepTerms, contacts: &[Contact]) {
        self.rows.clear();
        self.rhs.clear();
        for contact in contacts {
            for sign in [1.0, -1.0] {
                // s = φ/ℓ + (J_n ± μJ_t) x ≥ 0  ⇔  A = −(J_n ± μJ_t), b = φ/ℓ.
                let mut row = [0.0; NX];
                for (k, r) in row.iter_mut().take(NQ).enumerate() {
                    *r = -(contact.jn[k] + sign * contact.mu * contact.jt[k]);
                }
                self.rows.push(row);
                self.rhs.push(contact.gap_m / LENGTH_SCALE_M);
            }
        }
        for k in 0..NQ {
            let bound = terms.max_step[k % 3] / LENGTH_SCALE_M;
            for sign in [1.0, -1.0] {
                let mut row = [0.0; NX];
                row[k] = sign;
                self.rows.push(row);
                self.rhs.push(bound);
            }
        }
        // s = (τ, D J_ξ x) ∈ SOC: τ in mJ is ‖D J_ξ Δq‖ in J times 1/ℓ, and x = Δq/ℓ, so D J_ξ
        // enters unscaled.
        let mut apex = [0.0; NX];
        apex[TAU] = -1.0;
        self.rows.push(apex);
        self.rhs.push(0.0);
        for (jac_row, d) in terms.grasp_jacobian.iter().zip(terms.grasp_limit) {
            let mut row = [0.0; NX];
            for (r, j) in row.iter_mut().zip(jac_row) {
                *r = -d * j;
            }
            self.rows.push(row);
            self.rhs.push(0.0);
        }
    }
}

/// Reads Δq, the contact forces and the grasp wrench out of Clarabel's primal x and dual z.
fn extract(
    terms: &StepTerms,
    contacts: &[Contact],
    x: &[f64],
    z: &[f64],
    time_s: f64,
) -> Result<StepSolution, PlantError> {
    if !(x.iter().chain(z).all(|v| v.is_finite())) {
        return Err(PlantError::NonFiniteSolution { time_s });
    }
    let mut dq = [0.0; NQ];
    for (d, xk) in dq.iter_mut().zip(x) {
        *d = xk * LENGTH_SCALE_M;
    }
    // Normal force λ⁺ + λ⁻, tangential force μ(λ⁺ − λ⁻) along t (MODEL.md §3.2). The duals are
    // ≥ 0 only up to round-off (−1e-13 happens); clamp so that reports never show f_n < 0.
    let contact_forces = contacts
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let (plus, minus) = (z[2 * i].max(0.0), z[2 * i + 1].max(0.0));
            (plus + minus, c.mu * (plus - minus))
        })
        .collect();
    // Stationarity of τ forces z_0 = 1, so D z_{1:3} lies in the limit ellipsoid.
    let soc = 2 * contacts.len() + 2 * NQ;
    let grasp_wrench = [0, 1, 2].map(|k| terms.grasp_limit[k] * z[soc + 1 + k]);
    Ok(StepSolution {
        dq,
        contact_forces,
        grasp_wrench,
        iterations: 0,
        reduced_accuracy: false,
        penetration_held: false,
    })
}

fn settings() -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        max_iter: 100,
        ..DefaultSettings::default()
    }
}

/// P = ℓ H (upper triangle, CSC) plus an empty τ column: the quadratic of x = Δq/ℓ in mJ.
fn upper_triangle_csc(hessian: &[[f64; NQ]; NQ]) -> CscMatrix<f64> {
    let mut colptr = Vec::with_capacity(NX + 1);
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    colptr.push(0);
    for j in 0..NX {
        if j < NQ {
            for (i, row) in hessian.iter().enumerate().take(j + 1) {
                if row[j] != 0.0 {
                    rowval.push(i);
                    nzval.push(row[j] * LENGTH_SCALE_M);
                }
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(NX, NX, colptr, rowval, nzval)
}

/// Dense rows to CSC, dropping exact zeros.
fn dense_rows_to_csc(rows: &[[f64; NX]]) -> CscMatrix<f64> {
    let mut colptr = Vec::with_capacity(NX + 1);
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    colptr.push(0);
    for j in 0..NX {
        for (i, row) in rows.iter().enumerate() {
            if row[j] != 0.0 {
                rowval.push(i);
                nzval.push(row[j]);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows.len(), NX, colptr, rowval, nzval)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::contact::ContactPair;

    /// A stiff (100 per unit on every coordinate) step with generalised forces `force` and a
    /// slack grasp.
    fn terms(force: [f64; NQ]) -> StepTerms {
        let mut hessian = [[0.0; NQ]; NQ];
        for (k, row) in hessian.iter_mut().enumerate() {
            row[k] = 100.0;
        }
        StepTerms {
            hessian,
            force,
            grasp_jacobian: [[0.0; NQ]; 3],
            grasp_limit: [15.0, 15.0, 0.09],
            max_step: [0.01, 0.01, 0.2],
        }
    }

    /// A body on a μ = 0.5 floor, pushed sideways below the friction limit: it stays, the
    /// normal multiplier is the weight in N and the tangential one balances the push. This pins
    /// the units of the multipliers (N, no 1/h).
    #[test]
    fn multipliers_are_forces_in_newton() {
        let mut force = [0.0; NQ];
        force[6] = 1.0; // push +x on the object's x (N)
        force[7] = -9.81; // weight (N)
        let mut jn = [0.0; NQ];
        jn[7] = 1.0;
        let mut jt = [0.0; NQ];
        jt[6] = 1.0;
        let contact = Contact {
            pair: ContactPair::FloorObject { vertex: 0 },
            mu: 0.5,
            gap_m: 0.0,
            point_world_m: [0.0, 0.0],
            normal: [0.0, 1.0],
            jn,
            jt,
        };
        let mut program = StepProgram::default();
        let sol = program.solve(&terms(force), &[contact], 0.0).unwrap();
        let (f_n, f_t) = sol.contact_forces[0];
        assert!((f_n - 9.81).abs() < 1e-6, "f_n = {f_n}");
        // Tangent of n = +y is +x; the floor pushes back against the +x push.
        assert!((f_t + 1.0).abs() < 1e-6, "f_t = {f_t}");
        assert!(sol.dq.iter().all(|d| d.abs() < 1e-9), "{:?}", sol.dq);
    }

    /// A corner on a corner (seen in a trial: B at the tool's tip corner) gives two contacts
    /// of the same bodies with opposite normals. Each sub-micron penetration alone is
    /// resolvable, both together are not (φ₁ + JΔq ≥ 0 and φ₂ − JΔq ≥ 0 need φ₁ + φ₂ ≥ 0):
    /// the step holds them instead of failing, and says so.
    #[test]
    fn wedged_contacts_are_held_not_a_failure() {
        let mut force = [0.0; NQ];
        force[7] = -9.81;
        let contact = |sign: f64, gap_m: f64| {
            let mut jn = [0.0; NQ];
            jn[7] = sign;
            let mut jt = [0.0; NQ];
            jt[6] = sign;
            Contact {
                pair: ContactPair::FloorObject { vertex: 0 },
                mu: 0.5,
                gap_m,
                point_world_m: [0.0, 0.0],
                normal: [0.0, sign],
                jn,
                jt,
            }
        };
        let terms = terms(force);
        let mut program = StepProgram::default();
        let free = program
            .solve(&terms, &[contact(1.0, -4e-7), contact(-1.0, 1e-6)], 0.0)
            .unwrap();
        assert!(!free.penetration_held);
        assert!(free.dq[7] >= 4e-7 - 1e-12, "{:?}", free.dq);
        let wedged = program
            .solve(&terms, &[contact(1.0, -4e-7), contact(-1.0, -1e-7)], 0.0)
            .unwrap();
        assert!(wedged.penetration_held);
        assert!(
            wedged.dq[7].abs() < 1e-9,
            "neither deepens: {:?}",
            wedged.dq
        );
    }

    #[test]
    fn csc_assembly_keeps_the_upper_triangle_only() {
        let mut hessian = [[0.0; NQ]; NQ];
        hessian[0][0] = 2.0;
        hessian[0][1] = 1.0;
        hessian[1][0] = 1.0;
        let p = upper_triangle_csc(&hessian);
        assert_eq!(p.colptr[..3], [0, 1, 2]);
        assert_eq!(p.rowval, [0, 0]);
        assert!(p.check_format().is_ok());
    }
}
