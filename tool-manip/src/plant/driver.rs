//! The plant driver: builds the bodies from a [`Scenario`], steps the convex program and
//! reports contacts, forces and the grasp state after every step.

use crate::scenario::Scenario;
use crate::tool::ToolGeometry;

use super::config::{validate_scenario, PlantConfig};
use super::contact::{detect, Contact, ContactGeometry, ContactPair};
use super::controller::{spring_wrench, GripperCommand};
use super::error::PlantError;
use super::geometry::{
    apply_displacement, arm, generalized_force, norm, sub, to_world, Inertia, Polygon, Vec2,
    POLYGON_VERTICES,
};
use super::grasp::{relative_pose, GraspModel};
use super::program::{StepProgram, StepSolution, StepTerms};
use super::state::{Body, PlantState, GRIPPER, NQ, OBJECT, TOOL};

/// Normal forces below this are "no force" for the contact mode (N). Interior-point
/// multipliers of open contacts are ~1e-9 N.
const SEPARATED_FORCE_N: f64 = 1e-6;

/// A force on the tool or the object during one step (time profiles are the caller's).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExternalForce {
    pub body: Body,
    /// Point of application in the body frame (Σ_T or Σ_O), m.
    pub point_body_m: Vec2,
    /// Force in Σ_W, N.
    pub force_world_n: Vec2,
}

/// Contact state over one step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ContactMode {
    /// Carries force, no relative tangential motion.
    Stick,
    /// Carries force and slides (|f_t| = μ f_n).
    Slip,
    /// Carries no force.
    Separated,
}

/// One contact candidate of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactReport {
    pub pair: ContactPair,
    /// The vertex at the start of the step, Σ_W.
    pub point_world_m: Vec2,
    /// Unit normal in Σ_W from the edge body (or floor) into the vertex body.
    pub normal_world: Vec2,
    /// Gap at the start of the step (m); negative = penetration.
    pub gap_m: f64,
    /// f_n ≥ 0 on the vertex body along the normal (N).
    pub normal_force_n: f64,
    /// f_t on the vertex body along the normal rotated by −90° (N); |f_t| ≤ μ f_n.
    pub tangential_force_n: f64,
    pub mode: ContactMode,
}

impl ContactReport {
    /// The contact force on the vertex body in Σ_W (the edge body gets the opposite).
    pub fn force_world_n(&self) -> Vec2 {
        let n = self.normal_world;
        let t = [n[1], -n[0]];
        [
            self.normal_force_n * n[0] + self.tangential_force_n * t[0],
            self.normal_force_n * n[1] + self.tangential_force_n * t[1],
        ]
    }
}

/// What one step did.
#[derive(Clone, Debug, PartialEq)]
pub struct StepReport {
    /// Time at the end of the step (s).
    pub time_s: f64,
    /// q after the step.
    pub q: [f64; NQ],
    pub contacts: Vec<ContactReport>,
    /// Σ f_n over the tool–object contacts (N): the paper's "contact" signal.
    pub tool_object_normal_n: f64,
    /// Corner A in Σ_W after the step.
    pub pivot_a_m: Vec2,
    /// ξ after the step: grasp point S′ in Σ_G (m) and ξ_θ = θ_S.
    pub grasp_pose: [f64; 3],
    /// θ_S = ξ_θ after the step (rad).
    pub theta_s_rad: f64,
    /// Gripper → tool wrench: force in Σ_G (N), moment about S′ (N·m); inside the limit
    /// ellipsoid (f/f_max)² + (m/m_max)² ≤ 1, on it while slipping.
    pub grasp_wrench: [f64; 3],
    /// The tool moved in the grasp during this step.
    pub grasp_slipping: bool,
    /// Some |Δq| reached its safeguard bound (the step is then not an equilibrium).
    pub step_limited: bool,
    pub solver_iterations: u32,
    /// Clarabel met only its reduced tolerances on this step (accepted, but worth counting).
    pub solver_reduced_accuracy: bool,
    /// Penetrations could not be resolved within the Δq bound and were held this step.
    pub penetration_held: bool,
}

/// The quasi-static plant of MODEL.md §3: gripper (stiffness-controlled, massless), tool and
/// object with frictional contacts and an in-grasp limit surface.
#[derive(Clone, Debug)]
pub struct Plant {
    config: PlantConfig,
    /// The tool's shape, from which both its polygon and its grasp kinematics are built.
    tool: ToolGeometry,
    geometry: ContactGeometry,
    tool_inertia: Inertia,
    object_inertia: Inertia,
    grasp: GraspModel,
    state: PlantState,
    steps: u64,
    /// The program's contacts of the current step (within the tolerance, plus promoted ones).
    contacts: Vec<Contact>,
    /// The other candidate pairs of the current step.
    far_contacts: Vec<Contact>,
    program: StepProgram,
}

/// The start of a trial (MODEL.md §3.6): object flat with A at `object.pivot_m` (canonically
/// the origin), tool at θ_T = θ_G0 + θ_S0 + γ_T with its tip centre c on B, gripper at θ_G0
/// with its centre on the tool's grasp point, so that ξ = (0, 0, θ_S0).
pub fn initial_state(s: &Scenario, theta_g0_rad: f64, theta_s0_rad: f64) -> PlantState {
    let object = [s.object.pivot_m[0], s.object.pivot_m[1], 0.0];
    let b = to_world(object, [s.object.width_m, s.object.height_m]);
    let shape = s.tool_geometry();
    let theta_t = theta_g0_rad + theta_s0_rad + shape.gamma_rad;
    let tool = [b[0], b[1], theta_t];
    let grasp = to_world(tool, shape.grasp_m);
    let mut state = PlantState { q: [0.0; NQ] };
    state.set_block(GRIPPER, [grasp[0], grasp[1], theta_g0_rad]);
    state.set_block(TOOL, tool);
    state.set_block(OBJECT, object);
    state
}

impl Plant {
    /// A plant for scenario `s` (object, tool, floor) with settings `config`, starting at
    /// `initial` at t = 0.
    pub fn new(
        s: &Scenario,
        config: &PlantConfig,
        initial: PlantState,
    ) -> Result<Self, PlantError> {
        config.validate()?;
        validate_scenario(s)?;
        if !initial.is_finite() {
            return Err(PlantError::InvalidState {
                reason: format!("q must be finite, got {:?}", initial.q),
            });
        }
        // The same tip face the mechanics assume (see `crate::tool`).
        let tool = s.tool_geometry();
        let (o, t) = (&s.object, &s.tool);
        let geometry = ContactGeometry {
            object: Polygon::object(o.width_m, o.height_m),
            tool: Polygon::tool(&tool).map_err(PlantError::ToolShape)?,
            floor_height_m: o.pivot_m[1],
            floor_mu: s.floor.mu,
            tool_mu: t.mu,
            tolerance_m: config.contact_tolerance_m,
        };
        // Uniform box and uniform stick about their COMs (the scenario gives no inertia).
        let object_inertia = Inertia {
            mass_kg: o.mass_kg,
            com_body_m: o.com_m,
            inertia_com_kgm2: o.mass_kg * (o.width_m.powi(2) + o.height_m.powi(2)) / 12.0,
        };
        let tool_inertia = Inertia {
            mass_kg: t.mass_kg,
            com_body_m: tool.com_m,
            inertia_com_kgm2: t.mass_kg * (tool.length_m.powi(2) + tool.tip_width_m.powi(2)) / 12.0,
        };
        let grasp = GraspModel::new(
            tool.grasp_m,
            tool.gamma_rad,
            config.grasp_mu,
            config.grip_force_n,
            config.pad_mean_radius_m,
        );
        Ok(Self {
            config: config.clone(),
            tool,
            geometry,
            tool_inertia,
            object_inertia,
            grasp,
            state: initial,
            steps: 0,
            contacts: Vec::with_capacity(16),
            far_contacts: Vec::with_capacity(16),
            program: StepProgram::default(),
        })
    }

    pub fn state(&self) -> &PlantState {
        &self.state
    }

    pub fn config(&self) -> &PlantConfig {
        &self.config
    }

    /// The tool's shape (its tip face is the mechanics' tip plane).
    pub fn tool_geometry(&self) -> &ToolGeometry {
        &self.tool
    }

    /// Time since the start (s): steps × h, so it does not accumulate rounding.
    pub fn time_s(&self) -> f64 {
        self.steps as f64 * self.config.step_s
    }

    /// ξ = (S′ in Σ_G, θ_S) at the current state.
    pub fn grasp_pose(&self) -> [f64; 3] {
        self.grasp.relative_pose(&self.state)
    }

    /// Corner A in Σ_W.
    pub fn pivot_a_m(&self) -> Vec2 {
        let o = self.state.object();
        [o[0], o[1]]
    }

    /// D = (f_max, f_max, m_max) of the grasp limit surface (N, N, N·m).
    pub fn grasp_limit(&self) -> [f64; 3] {
        self.grasp.limit()
    }

    /// The tool polygon in Σ_W (vertex 0, 1 = tip face).
    pub fn tool_polygon_world(&self) -> [Vec2; POLYGON_VERTICES] {
        self.geometry.tool.world(self.state.tool())
    }

    /// The object polygon in Σ_W (vertex 0 = A, 2 = B).
    pub fn object_polygon_world(&self) -> [Vec2; POLYGON_VERTICES] {
        self.geometry.object.world(self.state.object())
    }

    /// Advances one step of h under `cmd` and `external`. On error the state is unchanged.
    pub fn step(
        &mut self,
        cmd: &GripperCommand,
        external: &[ExternalForce],
    ) -> Result<StepReport, PlantError> {
        check_inputs(cmd, external)?;
        detect(
            &self.geometry,
            &self.state,
            &mut self.contacts,
            &mut self.far_contacts,
        );
        let terms = self.step_terms(cmd, external);
        let mut solution = self.program.solve(&terms, &self.contacts, self.time_s())?;
        while self.promote_overrun_contacts(&solution.dq) {
            solution = self.program.solve(&terms, &self.contacts, self.time_s())?;
        }
        let next = self.advance(&solution.dq);
        if !next.is_finite() {
            return Err(PlantError::NonFiniteSolution {
                time_s: self.time_s(),
            });
        }
        let grasp_jacobian = terms.grasp_jacobian;
        self.state = next;
        self.steps += 1;
        Ok(self.report(&solution, &grasp_jacobian))
    }

    /// Moves every far pair (gap above the tolerance) that the step `dq` would drive through
    /// (φ + J_n Δq < 0) into the program's contacts; true if any moved.
    ///
    /// Why: the 4 mm tolerance of MODEL.md §3.2 assumes bodies move less than that per step, but
    /// a falling box turns up to ~6° per step under ε M/h² (0.11 rad for P0 about A), and its
    /// free corner would tunnel through the floor. Re-solving with the overrun pair keeps the
    /// tolerance rule for all ordinary steps. Terminates: each pass moves at least one of the 16
    /// pairs, and Δq = 0 stays feasible for pairs with φ ≥ 0.
    fn promote_overrun_contacts(&mut self, dq: &[f64; NQ]) -> bool {
        let before = self.contacts.len();
        let mut k = 0;
        while k < self.far_contacts.len() {
            let c = &self.far_contacts[k];
            if c.gap_m + dot9(&c.jn, dq) < 0.0 {
                let c = self.far_contacts.swap_remove(k);
                self.contacts.push(c);
            } else {
                k += 1;
            }
        }
        self.contacts.len() > before
    }

    /// H, g, J_ξ and the bounds at the current state.
    fn step_terms(&self, cmd: &GripperCommand, external: &[ExternalForce]) -> StepTerms {
        let mut hessian = [[0.0; NQ]; NQ];
        let mut force = [0.0; NQ];
        let stiffness = self.config.stiffness;
        let wrench = spring_wrench(stiffness, cmd, self.state.gripper());
        for k in 0..3 {
            hessian[GRIPPER + k][GRIPPER + k] = stiffness[k];
            force[GRIPPER + k] = wrench[k];
        }
        let scale = self.config.epsilon / self.config.step_s.powi(2);
        for (body, inertia) in [
            (Body::Tool, &self.tool_inertia),
            (Body::Object, &self.object_inertia),
        ] {
            let pose = self.state.body(body);
            let offset = body.offset();
            let mass = inertia.mass_matrix(pose[2]);
            for i in 0..3 {
                for j in 0..3 {
                    hessian[offset + i][offset + j] = scale * mass[i][j];
                }
            }
            let weight = [0.0, -inertia.mass_kg * self.config.gravity_mps2];
            let gravity = generalized_force(arm(pose, inertia.com_world(pose)), weight);
            add_block(&mut force, offset, gravity);
        }
        for push in external {
            let pose = self.state.body(push.body);
            let point = to_world(pose, push.point_body_m);
            let generalized = generalized_force(arm(pose, point), push.force_world_n);
            add_block(&mut force, push.body.offset(), generalized);
        }
        StepTerms {
            hessian,
            force,
            grasp_jacobian: self.grasp.jacobian(&self.state),
            grasp_limit: self.grasp.limit(),
            max_step: self.config.max_step,
        }
    }

    /// The state after applying Δq body by body on SE(2).
    fn advance(&self, dq: &[f64; NQ]) -> PlantState {
        let mut next = self.state;
        for offset in [GRIPPER, TOOL, OBJECT] {
            let delta = [dq[offset], dq[offset + 1], dq[offset + 2]];
            next.set_block(offset, apply_displacement(self.state.block(offset), delta));
        }
        next
    }

    fn report(&self, solution: &StepSolution, grasp_jacobian: &[[f64; NQ]; 3]) -> StepReport {
        let dq = &solution.dq;
        let tol = self.config.slip_tolerance_m;
        let contacts: Vec<ContactReport> = self
            .contacts
            .iter()
            .zip(&solution.contact_forces)
            .map(|(c, &(f_n, f_t))| contact_report(c, f_n, f_t, dq, tol))
            .collect();
        // fold from +0.0: an empty f64 sum is −0.0.
        let tool_object_normal_n = contacts
            .iter()
            .filter(|c| c.pair.is_tool_object())
            .fold(0.0, |sum, c| sum + c.normal_force_n);
        let dxi = [0, 1, 2].map(|k| dot9(&grasp_jacobian[k], dq));
        let grasp_slipping =
            dxi[0].hypot(dxi[1]) > tol || dxi[2].abs() * self.config.pad_mean_radius_m > tol;
        let step_limited = dq
            .iter()
            .enumerate()
            .any(|(k, d)| d.abs() >= 0.999 * self.config.max_step[k % 3]);
        let grasp_pose = self.grasp.relative_pose(&self.state);
        StepReport {
            time_s: self.time_s(),
            q: self.state.q,
            contacts,
            tool_object_normal_n,
            pivot_a_m: self.pivot_a_m(),
            grasp_pose,
            theta_s_rad: grasp_pose[2],
            grasp_wrench: solution.grasp_wrench,
            grasp_slipping,
            step_limited,
            solver_iterations: solution.iterations,
            solver_reduced_accuracy: solution.reduced_accuracy,
            penetration_held: solution.penetration_held,
        }
    }
}

/// ξ of a state for scenario `s` (S′ in Σ_G, θ_S), without building a plant.
pub fn grasp_pose(s: &Scenario, state: &PlantState) -> [f64; 3] {
    let shape = s.tool_geometry();
    relative_pose(shape.grasp_m, shape.gamma_rad, state)
}

fn contact_report(c: &Contact, f_n: f64, f_t: f64, dq: &[f64; NQ], tol: f64) -> ContactReport {
    let mode = if f_n <= SEPARATED_FORCE_N {
        ContactMode::Separated
    } else if dot9(&c.jt, dq).abs() > tol {
        ContactMode::Slip
    } else {
        ContactMode::Stick
    };
    ContactReport {
        pair: c.pair,
        point_world_m: c.point_world_m,
        normal_world: c.normal,
        gap_m: c.gap_m,
        normal_force_n: f_n,
        tangential_force_n: f_t,
        mode,
    }
}

fn check_inputs(cmd: &GripperCommand, external: &[ExternalForce]) -> Result<(), PlantError> {
    if !cmd.is_finite() {
        return Err(PlantError::InvalidInput {
            what: format!("gripper command {cmd:?}"),
        });
    }
    for (i, push) in external.iter().enumerate() {
        let values = push.point_body_m.iter().chain(&push.force_world_n);
        if !values.clone().all(|v| v.is_finite()) {
            return Err(PlantError::InvalidInput {
                what: format!("external force {i}: {push:?}"),
            });
        }
    }
    Ok(())
}

fn add_block(force: &mut [f64; NQ], offset: usize, value: [f64; 3]) {
    for k in 0..3 {
        force[offset + k] += value[k];
    }
}

fn dot9(a: &[f64; NQ], b: &[f64; NQ]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Distance from the tool's tip centre c to the object's vertex B (m): 0 at the start.
pub fn tip_to_b_distance_m(s: &Scenario, state: &PlantState) -> f64 {
    let b = to_world(state.object(), [s.object.width_m, s.object.height_m]);
    let tool = state.tool();
    norm(sub([tool[0], tool[1]], b))
}
