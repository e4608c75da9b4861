//! The quasi-static simulated manipulator ("plant") of MODEL.md §3.1-3.4, 3.6-3.7.
//!
//! Three planar bodies, q = [x_G, y_G, θ_G | x_c, y_c, θ_T | x_A, y_A, θ_O]:
//! * the gripper, massless, pulled by the stiffness controller K(q_cmd − q_G) + F_ff;
//! * the tool (polygon in Σ_T, origin at the tip centre c), held by the grasp with an
//!   ellipsoidal limit surface, so it can rotate and slide in the grasp;
//! * the object (rectangle in Σ_O, origin at the corner A).
//!
//! Every step of h solves one convex program in Δq (Clarabel SOCP): spring and quasi-dynamic
//! quadratics, gravity and push work, the grasp dissipation ‖D J_ξ Δq‖, Anitescu-relaxed
//! Coulomb rows for every contact candidate within 4 mm (vertex–floor and vertex–edge, rebuilt
//! every step), and a per-body bound on |Δq|. The multipliers are the contact forces in N.
//! A pair farther than 4 mm that the step would drive through is added and the step re-solved
//! (a falling box would otherwise tunnel through the floor).
//!
//! This is deliberately *not* the planner's model ([`crate::mechanics`]): there, A and B stick,
//! the grasp carries no moment and θ_S is a parameter. Here contacts open, stick or slip and the
//! tool turns in the grasp when the load exceeds m_max, which is what the plan is tested against.
//!
//! Files: `geometry` (vectors, polygons, SE(2) update, mass matrices), `contact` (detection),
//! `grasp` (ξ, J_ξ, limit surface), `controller` (stiffness controller), `program` (the step
//! SOCP), `failure` (failure flags), `randomize` (per-trial parameters), `state` (the layout
//! of q), `config`, `error` and `driver` (the [`Plant`]).
//!
//! ```
//! use tool_manip::plant::{initial_state, GripperCommand, Plant, PlantConfig};
//! use tool_manip::scenario::Scenario;
//! let s = Scenario::p0();
//! let start = initial_state(&s, s.task.start_theta_t_rad, 0.0);
//! let mut plant = Plant::new(&s, &PlantConfig::default(), start).unwrap();
//! let cmd = GripperCommand::from_plan(start.gripper(), [0.36229, 1.15902]);
//! let report = plant.step(&cmd, &[]).unwrap();
//! assert!(report.tool_object_normal_n > 0.02);
//! ```

mod config;
mod contact;
mod controller;
mod driver;
mod error;
mod failure;
mod geometry;
mod grasp;
mod program;
mod randomize;
mod state;

#[cfg(test)]
mod tests;

pub use config::PlantConfig;
pub use contact::ContactPair;
pub(crate) use controller::wrap_angle;
pub use controller::GripperCommand;
pub use driver::{
    grasp_pose, initial_state, tip_to_b_distance_m, ContactMode, ContactReport, ExternalForce,
    Plant, StepReport,
};
pub use error::PlantError;
pub use failure::{Failure, FailureKind, FailureMonitor, FailureThresholds};
pub use geometry::{Polygon, Vec2};
pub use randomize::{out_of_range_message, randomized, Randomized};
pub use state::{Body, PlantState, GRIPPER, NQ, OBJECT, TOOL};
