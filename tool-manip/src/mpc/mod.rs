//! The MPC (9) of MODEL.md §2.12: every 0.5 s, re-plan N = 160 knots from the measured state
//! with the knot model, and command the first.
//!
//! * [`nlp`]: the MPC as an [`ipopt::Nlp`] with a structure that never changes between steps
//!   (the measurement enters only bounds and constants), 1444 variables and 2560 rows at
//!   N = 160;
//! * [`parameters`]: the measurement and the reference over the horizon;
//! * [`controller`]: the persistent solver, warm start, deadline and fallback;
//! * [`shift`]: shifting a solution by elapsed knots (warm start and fallback);
//! * [`command`]: the robot command of a knot;
//! * [`options`], [`error`]: settings with range checks, and the error type.
//!
//! ```
//! use tool_manip::mechanics::{TH_G, TH_O};
//! use tool_manip::mpc::{MpcController, MpcMeasurement, MpcOptions};
//! use tool_manip::planner::{plan, PlannerOptions};
//! use tool_manip::scenario::Scenario;
//! use tool_manip::planner::Reference;
//!
//! let s = Scenario::p0();
//! let p = plan(&s, &PlannerOptions::default()).unwrap();
//! let mut mpc = MpcController::new(&s, Reference::new(&p), MpcOptions::default()).unwrap();
//! let z0 = p.knots[0];
//! // θ̂_O, θ_G^enc, θ_S^tac, γ_T, r̂_O, p̂_A
//! let m = MpcMeasurement::from_sensors(z0[TH_O], z0[TH_G], 0.0, 0.0, [0.1, 0.15], [0.0, 0.0]);
//! let step = mpc.step(0.0, m);
//! assert!(!step.fallback && step.warm_started == false);
//! println!("{:?}: {} iterations", step.command, step.iterations);
//! ```

pub mod command;
pub mod controller;
pub mod error;
pub mod nlp;
pub mod options;
pub mod parameters;
pub mod shift;

pub use command::{CommandGeometry, ObjectEstimate};
pub use controller::{CommandSource, MpcController, MpcStatus, MpcStep, StepProblem};
pub use error::{MpcError, ReferenceError};
pub use nlp::{mpc_rate_bounds_rad, MpcCost, MpcLayout, MpcNlp, SLACKS};
pub use options::{MpcOptions, MpcSolverOptions, CLOSED_LOOP_RATE_HZ, MAX_MPC_HORIZON_KNOTS};
pub use parameters::{HorizonReference, MpcMeasurement, MpcParameters};
