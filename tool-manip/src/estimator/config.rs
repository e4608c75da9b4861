//! Settings of the tactile estimator and their range checks.

use super::error::EstimatorError;

/// Settings of [`super::TactileEstimator`]. SI units; every standard deviation is one σ.
#[derive(Clone, Debug, PartialEq)]
pub struct EstimatorConfig {
    /// p_A,y: the floor height, known, which fixes p_A,y (MODEL.md §2.11 conditioning).
    pub floor_height_m: f64,
    /// r_O^nom = (w, h): the prior mean of the object size.
    pub prior_size_m: [f64; 2],
    /// σ_r of the size prior, per component. Weak by design: it only matters while the arc
    /// is too short to fit a circle (the first few samples).
    pub prior_size_std_m: f64,
    /// p_A,x^nom: the prior mean of the pivot position.
    pub prior_pivot_x_m: f64,
    /// σ_A of the pivot prior.
    pub prior_pivot_std_m: f64,
    /// σ per axis of the part of the p̄_B error that does not come from the tool angle: the
    /// encoder TCP noise σ_p. For the isotropic model of MODEL.md §2.11 set this to the
    /// lumped 0.7 mm and `tool_angle_std_rad` to 0.
    pub measurement_std_m: f64,
    /// σ of the measured tool angle θ_T = θ_G + θ_S + γ_T. Each sample's covariance gets the
    /// lever-arm term σ² v vᵀ, v = ∂p̄_B/∂θ_T (|v| = |s|, along x_T), on top of
    /// `measurement_std_m`² I, so the fit trusts p̄_B along the tool (0.1 mm) more than across
    /// it (0.7 mm).
    pub tool_angle_std_rad: f64,
    /// `None`: fit the full history (the paper). `Some(n)`: fit sample 0 (the gauge anchor)
    /// plus the latest n − 1 samples, so an update costs O(n) instead of O(m); n ≥ 2.
    pub window: Option<usize>,
    /// Cap on accepted Levenberg-Marquardt steps per update.
    pub max_iterations: usize,
    /// Stop once no angle moves by more than this (rad) and no length by more than this
    /// times the object diagonal |r_O|.
    pub tolerance: f64,
    /// Slip is flagged when the recent whitened residual exceeds this many σ (MODEL.md \[R13\];
    /// for the isotropic model: RMS residual > this × `measurement_std_m`).
    pub slip_threshold_sigma: f64,
    /// A contact event (a knock, a push that lifts the box off the tip, B landing elsewhere
    /// on the tip face) is declared when the fitted θ_O changes by more than this between
    /// two accepted samples (the task moves it about 0.2° per 0.5 s sample), or θ_S steps by
    /// more than [`Self::theta_s_event_rad`].
    pub contact_event_rad: f64,
    /// The θ_S step that declares a contact event: the median of the latest three samples'
    /// θ_S against the median of the five before. About 4σ of that difference; the default
    /// is for single GelSlim readings (σ 0.2°), a median of several allows less.
    pub theta_s_event_rad: f64,
    /// σ of where B sits on the tip face after a contact event (m, ≥ 0; 0 = no doubt). A
    /// uniform position on the 10 mm face is 5 mm / √3. Without
    /// [`Self::estimate_contact_offset`] the fit keeps B at c, and from the event on θ̂_O's
    /// variance gets (σ_d / |r̂_O|)² on top of the covariance; with it, σ_d is the prior of
    /// the estimated offset.
    pub contact_offset_std_m: f64,
    /// From a contact event on, estimate B's place d on the tip face with the rest
    /// ([`super::Estimate::contact_offset_m`]) instead of only widening θ̂_O's band. Off by
    /// default: in Table II's trials the short arc after a late event lets tactile noise
    /// pass for an offset, and the band covers less (docs/table2.md).
    pub estimate_contact_offset: bool,
}

impl Default for EstimatorConfig {
    /// P0 (MODEL.md §2.8): box 0.10 × 0.15 m, pivot at x = 0 on a floor at y = 0; the sensor
    /// noise of §3.5: σ_p = 0.1 mm, and σ_θ = 0.05° (encoders) with σ_S = 0.2° (GelSlim) for
    /// the tool angle, which |s| = 0.2 m turns into 0.72 mm across the tool.
    fn default() -> Self {
        Self {
            floor_height_m: 0.0,
            prior_size_m: [0.10, 0.15],
            prior_size_std_m: 0.05,
            prior_pivot_x_m: 0.0,
            prior_pivot_std_m: 0.02,
            measurement_std_m: 0.1e-3,
            tool_angle_std_rad: 0.05_f64.hypot(0.2).to_radians(),
            window: None,
            max_iterations: 20,
            tolerance: 1e-8,
            slip_threshold_sigma: 3.0,
            contact_event_rad: 0.75_f64.to_radians(),
            theta_s_event_rad: 0.75_f64.to_radians(),
            contact_offset_std_m: 5.0e-3 / 3f64.sqrt(),
            estimate_contact_offset: false,
        }
    }
}

impl EstimatorConfig {
    /// Checks every field; the error names the first bad one. Comparisons are written so
    /// that NaN fails them.
    pub fn validate(&self) -> Result<(), EstimatorError> {
        finite("floor_height_m", self.floor_height_m)?;
        positive("prior_size_m", self.prior_size_m[0])?;
        positive("prior_size_m", self.prior_size_m[1])?;
        positive("prior_size_std_m", self.prior_size_std_m)?;
        finite("prior_pivot_x_m", self.prior_pivot_x_m)?;
        positive("prior_pivot_std_m", self.prior_pivot_std_m)?;
        positive("measurement_std_m", self.measurement_std_m)?;
        non_negative("tool_angle_std_rad", self.tool_angle_std_rad)?;
        positive("tolerance", self.tolerance)?;
        positive("slip_threshold_sigma", self.slip_threshold_sigma)?;
        positive("contact_event_rad", self.contact_event_rad)?;
        positive("theta_s_event_rad", self.theta_s_event_rad)?;
        non_negative("contact_offset_std_m", self.contact_offset_std_m)?;
        if self.max_iterations == 0 {
            return Err(EstimatorError::invalid(
                "max_iterations",
                "must be ≥ 1, got 0",
            ));
        }
        match self.window {
            Some(n) if n < 2 => Err(EstimatorError::invalid(
                "window",
                format!("must be ≥ 2 (sample 0 plus the latest), got {n}"),
            )),
            _ => Ok(()),
        }
    }
}

fn finite(field: &'static str, value: f64) -> Result<(), EstimatorError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(EstimatorError::invalid(
            field,
            format!("must be finite, got {value}"),
        ))
    }
}

fn positive(field: &'static str, value: f64) -> Result<(), EstimatorError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(EstimatorError::invalid(
            field,
            format!("must be > 0, got {value}"),
        ))
    }
}

fn non_negative(field: &'static str, value: f64) -> Result<(), EstimatorError> {
    finite(field, value)?;
    if value >= 0.0 {
        Ok(())
    } else {
        Err(EstimatorError::invalid(
            field,
            format!("must be ≥ 0, got {value}"),
        ))
    }
}
