//! Tactile tool manipulation (Shirai et al., MERL TR2023-043) in Rust.
//!
//! Layers: [`params`] (physical constants) → [`mechanics`] (per-knot rows of
//! (1)-(4) with hand-coded derivatives) → [`scenario`] (TOML scenarios and the
//! catalogue) → problems (trajectory optimisation, later MPC and estimator);
//! [`sensors`] (encoders, GelSlim) and [`rng`] for the simulator.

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
