//! The estimator's output: the latest state with its standard deviations and the
//! contact-slip monitor \[R13\].

use super::solver::{residual, Linearization, Problem, Shared, OFFSET};

/// The slip monitor looks at the residuals of this many latest samples, and flags nothing
/// before this many samples have been accepted: one sample's residual is too noisy, and a
/// short window reacts within 2.5 s at 2 Hz.
pub const SLIP_RECENT_SAMPLES: usize = 5;

/// The estimate after the latest accepted sample. Standard deviations are from the
/// Gauss-Newton covariance (JᵀΣ⁻¹J)⁻¹ with the configured noise, conditional on the gauge
/// θ_O,0 = 0 and the known floor height, scaled by [`Estimate::std_inflation`] when the
/// recent residuals say the model does not fit; `f64::INFINITY` if that matrix is singular.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// Time of the latest accepted sample.
    pub time_s: f64,
    /// θ̂_O at the latest sample (the MPC's initial state).
    pub theta_o_rad: f64,
    pub theta_o_std_rad: f64,
    /// r̂_O = (ŵ, ĥ).
    pub size_m: [f64; 2],
    pub size_std_m: [f64; 2],
    /// p̂_A; its y is the configured floor height, not estimated.
    pub pivot_m: [f64; 2],
    pub pivot_x_std_m: f64,
    /// RMS over the latest [`SLIP_RECENT_SAMPLES`] samples of |p_B,k − p̄_B,k|. Each
    /// sample's own angle absorbs the part of its residual along the arc, so without slip
    /// this stays below the raw noise of p̄_B.
    pub rms_residual_m: f64,
    /// The same residuals whitened by each sample's covariance (σ units): √(mean eᵀΣ⁻¹e).
    /// About 1 when the configured noise is right; equals `rms_residual_m / σ` for the
    /// isotropic model.
    pub residual_sigma: f64,
    /// Samples accepted since construction or reset.
    pub samples: usize,
    /// Samples in the current fit (≤ the window).
    pub fit_samples: usize,
    /// Missing or non-finite samples since construction or reset.
    pub skipped: usize,
    /// Accepted Levenberg-Marquardt steps in the latest update.
    pub iterations: usize,
    /// `residual_sigma > slip_threshold_sigma` once [`SLIP_RECENT_SAMPLES`] samples are in:
    /// A or B has slipped and the estimate is no longer valid (MODEL.md \[R13\]). Not latched.
    pub slip_detected: bool,
    /// The factor (≥ 1) on every standard deviation: `residual_sigma` when the latest
    /// residuals are larger than the noise explains (a contact slid, the model is in doubt),
    /// else 1. The covariance alone assumes the model is right and would claim ±0.1° while
    /// the tip has slid centimetres along the box.
    pub std_inflation: f64,
    /// Time of the first contact event ([`super::EstimatorConfig::contact_event_rad`])
    /// since construction or reset; from then on the fit estimates where B sits on the tip
    /// face ([`Self::contact_offset_m`]) and `theta_o_std_rad` includes its doubt.
    pub contact_event_s: Option<f64>,
    /// d̂: B's place on the tip face along x_T, from the contact point c of (6) (m); 0
    /// before a contact event or without [`super::EstimatorConfig::estimate_contact_offset`].
    pub contact_offset_m: f64,
    /// σ of d̂: the prior σ_d ([`super::EstimatorConfig::contact_offset_std_m`]) where
    /// the geometry cannot tell d from θ_O, smaller where it can.
    pub contact_offset_std_m: f64,
}

/// Everything [`Estimate::from_fit`] needs besides the fit itself.
pub(crate) struct Bookkeeping {
    pub samples: usize,
    pub skipped: usize,
    pub iterations: usize,
    pub slip_threshold_sigma: f64,
    pub contact_event_s: Option<f64>,
    /// σ_d added by hand to θ̂_O's band after an event, |σ_d / r̂_O| (0 when d is fitted).
    pub contact_offset_doubt_m: f64,
}

impl Estimate {
    /// `lin` must be the linearization at (`angles_rad`, `shared`); `problem` is non-empty.
    pub(crate) fn from_fit(
        problem: &Problem,
        angles_rad: &[f64],
        shared: &Shared,
        lin: &Linearization,
        book: Bookkeeping,
    ) -> Self {
        let last = angles_rad.len() - 1;
        let (shared_std, theta_std) = match lin.shared_covariance() {
            Some(cov) => (
                cov.diagonal().map(f64::sqrt),
                lin.angle_variance(last, &cov).sqrt(),
            ),
            None => (Shared::repeat(f64::INFINITY), f64::INFINITY),
        };
        let (rms_residual_m, residual_sigma) = recent_residuals(problem, angles_rad, shared);
        let inflation = if residual_sigma.is_finite() {
            residual_sigma.max(1.0)
        } else {
            f64::INFINITY
        };
        // An offset d of B along the tip face moves p̄_B by d, about |d| / |r_O| in θ_O.
        let doubt_rad = if book.contact_event_s.is_some() {
            book.contact_offset_doubt_m / shared[0].hypot(shared[1])
        } else {
            0.0
        };
        Self {
            time_s: problem.samples[last].time_s,
            theta_o_rad: angles_rad[last],
            theta_o_std_rad: (inflation * theta_std).hypot(doubt_rad),
            size_m: [shared[0], shared[1]],
            size_std_m: [inflation * shared_std[0], inflation * shared_std[1]],
            pivot_m: [shared[2], problem.floor_height_m],
            pivot_x_std_m: inflation * shared_std[2],
            contact_offset_m: shared[OFFSET],
            contact_offset_std_m: inflation * shared_std[OFFSET],
            std_inflation: inflation,
            contact_event_s: book.contact_event_s,
            rms_residual_m,
            residual_sigma,
            samples: book.samples,
            fit_samples: problem.samples.len(),
            skipped: book.skipped,
            iterations: book.iterations,
            slip_detected: book.samples >= SLIP_RECENT_SAMPLES
                && residual_sigma > book.slip_threshold_sigma,
        }
    }
}

/// (RMS of |e_k|, √(mean e_kᵀ W_k e_k)) over the latest samples of the fit.
fn recent_residuals(problem: &Problem, angles_rad: &[f64], shared: &Shared) -> (f64, f64) {
    let n = problem.samples.len().min(SLIP_RECENT_SAMPLES);
    let start = problem.samples.len() - n;
    let (mut sum_sq_m2, mut sum_whitened) = (0.0, 0.0);
    for (s, &theta) in problem.samples[start..].iter().zip(&angles_rad[start..]) {
        let e = residual(s, theta, shared, problem.floor_height_m);
        sum_sq_m2 += e.norm_squared();
        sum_whitened += e.dot(&(s.information * e));
    }
    let n = n.max(1) as f64;
    ((sum_sq_m2 / n).sqrt(), (sum_whitened / n).sqrt())
}
