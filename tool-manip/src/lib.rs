//! Tactile tool manipulation (Shirai et al., MERL TR2023-043) in Rust: a gripper holds a tool
//! whose tip pushes the top corner B of a box so that it pivots about its bottom corner A.
//!
//! Layers, each importing only the ones before it:
//! * [`params`], [`planar`], [`rng`], [`tool`]: physical constants, planar vectors and the one
//!   rotation, the one seeded generator, the one tool shape (the mechanics' tip plane and the
//!   plant's polygon);
//! * [`mechanics`]: the per-knot rows (1)-(4) with hand-coded sparse Jacobians and Hessians;
//! * [`scenario`]: TOML scenarios, `--set` overrides, the catalogue, validation;
//! * [`command`]: the gripper command and the grasp-point kinematics;
//! * [`horizon`]: knots back to back as one NLP; [`planner`] (the trajectory optimisation (5),
//!   a fixed-start horizon) and [`mpc`] (the MPC (9), an elastic-start horizon) configure it;
//! * [`estimator`]: the tactile estimator (6)-(8); [`sensors`]: encoders and the GelSlim;
//! * [`plant`]: the quasi-static simulated manipulator; [`simulation`]: controllers, trials;
//! * [`experiments`]: Table II, Figs. 4-5, calibration; [`report`]: files, plots, animation.
//!
//! Plan the canonical scenario P0, then run one closed-loop trial of it in the simulated plant
//! with a 10° initial in-grasp slip (the open loop loses the box; the closed loop recovers):
//!
//! ```
//! use tool_manip::experiments::{run_controller, trial_config, ControllerKind};
//! use tool_manip::planner::{plan, PlannerOptions};
//! use tool_manip::scenario::Scenario;
//!
//! let s = Scenario::p0();
//! let p = plan(&s, &PlannerOptions::default()).unwrap();
//! assert!((p.objective - 5050.5189021).abs() < 1e-6);
//!
//! // Table II's trial with seed 0: plant parameters randomised ±10 %, seeded sensor noise.
//! let mut c = trial_config(&s, 0, &["slip:10deg".to_string()]).unwrap();
//! c.duration_s = Some(30.0); // the first 30 s of the 200 s plan, to keep the example short
//! let trial = run_controller(&s, &p, &c, ControllerKind::Paper).unwrap();
//! let summary = &trial.summary;
//! assert!(summary.failure.is_none(), "{summary:?}");
//! println!(
//!     "θ_O(30 s) = {:.1}°, estimator RMS error {:.2}°, 95 % band coverage {:.0} %",
//!     summary.final_theta_o_rad.to_degrees(),
//!     summary.estimator_rms_error_rad.to_degrees(),
//!     100.0 * summary.estimator_band_coverage
//! );
//! ```

pub mod command;
pub mod estimator;
pub mod experiments;
pub mod horizon;
pub mod mechanics;
pub mod mpc;
pub mod params;
pub mod planar;
pub mod planner;
pub mod plant;
pub mod report;
pub mod rng;
pub mod scenario;
pub mod sensors;
pub mod simulation;
pub mod tool;
