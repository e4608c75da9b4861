//! Tactile estimator (6)-(8) of MODEL.md §2.11: the object angle θ_O, its size r_O and the
//! pivot p_A from the contact point B that the encoders and the tactile sensor see.
//!
//! * [`measurement`]: (6), the measured p̄_B = p_S − R(θ_G + θ_S + γ_T) s, and its noise;
//! * `solver`: (7)-(8), Gauss-Newton/Levenberg-Marquardt on the arrowhead normal
//!   equations, O(m) per iteration;
//! * [`tracker`]: the online estimator (history or window, gauge, warm start);
//! * [`estimate`]: the output with standard deviations and the slip monitor \[R13\];
//! * [`config`], [`error`]: settings with range checks, and the error type.
//!
//! Gauge: the fit fixes θ_O,0 = 0 (the object starts flat) and p_A,y = floor height,
//! and weak priors on r_O and p_A,x carry the first samples, when the arc is too short to
//! fit a circle to.

pub mod config;
pub mod error;
pub mod estimate;
pub mod measurement;
mod solver;
pub mod tracker;

#[cfg(test)]
mod testing;
#[cfg(test)]
mod tests;

pub use config::EstimatorConfig;
pub use error::EstimatorError;
pub use estimate::{Estimate, SLIP_RECENT_SAMPLES};
pub use measurement::{contact_point_from_measurement, Measurement, ToolKinematics};
pub use tracker::TactileEstimator;
