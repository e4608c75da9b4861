//! What changes from one MPC step to the next: the measurement, and the reference over the
//! horizon (MODEL.md §2.12). Both enter the NLP only as constants and row bounds, never as
//! structure, so consecutive steps re-optimise the same problem.

use crate::mechanics::{NV, TH_G, TH_O, TH_T};
use crate::planner::Reference;

use super::error::{MpcError, ReferenceError};

/// The state the MPC starts from at step t, in Σ_W (rad, m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MpcMeasurement {
    /// θ̂_O from the tactile estimator.
    pub theta_o_rad: f64,
    /// θ_T,meas = θ_G^enc + θ_S^tac + γ_T (see [`Self::from_sensors`]).
    pub theta_t_rad: f64,
    /// θ_G^enc from the joint encoders.
    pub theta_g_rad: f64,
    /// θ_S^tac: in-grasp rotation from the GelSlim, held over the horizon.
    pub theta_s_rad: f64,
    /// r̂_O = (ŵ, ĥ), the estimated object size.
    pub size_m: [f64; 2],
    /// p̂_A, the estimated pivot.
    pub pivot_m: [f64; 2],
    /// d̂: where B touches the tip face, along x_T from the contact point c (m; 0 = at c,
    /// as the paper assumes). Moves S and T relative to B in the knot rows and the command.
    pub contact_offset_m: f64,
    /// m̂_O / m_O: the object's mass relative to the scenario's (1 = as modelled), an
    /// estimated persistent disturbance for offset-free tracking.
    pub object_mass_ratio: f64,
}

impl MpcMeasurement {
    /// θ_O at which the estimated box's diagonal stands vertical over A, atan(ŵ/ĥ): past it
    /// the box would fall forward and the tool holds it back.
    pub fn balance_angle_rad(&self) -> f64 {
        (self.size_m[0] / self.size_m[1]).atan()
    }

    /// The same measurement with B at `contact_offset_m` along the tip face.
    pub fn with_contact_offset(self, contact_offset_m: f64) -> Self {
        Self {
            contact_offset_m,
            ..self
        }
    }

    /// The same measurement with the object `ratio` times the modelled mass.
    pub fn with_object_mass_ratio(self, ratio: f64) -> Self {
        Self {
            object_mass_ratio: ratio,
            ..self
        }
    }

    /// The measurement of §2.12 from the raw readings: θ_T = θ_G^enc + θ_S^tac + γ_T; B at
    /// the contact point c (see [`Self::with_contact_offset`]).
    pub fn from_sensors(
        theta_o_est_rad: f64,
        theta_g_enc_rad: f64,
        theta_s_tac_rad: f64,
        tool_gamma_rad: f64,
        size_m: [f64; 2],
        pivot_m: [f64; 2],
    ) -> Self {
        Self {
            theta_o_rad: theta_o_est_rad,
            theta_t_rad: theta_g_enc_rad + theta_s_tac_rad + tool_gamma_rad,
            theta_g_rad: theta_g_enc_rad,
            theta_s_rad: theta_s_tac_rad,
            size_m,
            pivot_m,
            contact_offset_m: 0.0,
            object_mass_ratio: 1.0,
        }
    }

    /// The name of the first unusable field: non-finite, or a size that is not positive.
    pub fn invalid_field(&self) -> Option<&'static str> {
        let finite = [
            ("theta_o_rad", self.theta_o_rad),
            ("theta_t_rad", self.theta_t_rad),
            ("theta_g_rad", self.theta_g_rad),
            ("theta_s_rad", self.theta_s_rad),
            ("pivot_m", self.pivot_m[0]),
            ("pivot_m", self.pivot_m[1]),
            ("contact_offset_m", self.contact_offset_m),
        ];
        if let Some((name, _)) = finite.iter().find(|(_, v)| !v.is_finite()) {
            return Some(name);
        }
        let size_ok = self.size_m.iter().all(|v| v.is_finite() && *v > 0.0);
        if !size_ok {
            return Some("size_m");
        }
        let ratio = self.object_mass_ratio;
        (!(ratio.is_finite() && ratio > 0.0)).then_some("object_mass_ratio")
    }
}

/// The parameters of one MPC NLP (the measured state and θ̄_O over the horizon).
#[derive(Clone, Debug, PartialEq)]
pub struct MpcParameters {
    pub measurement: MpcMeasurement,
    /// θ̄_O,k for k = t+1..t+N.
    pub reference_theta_o_rad: Vec<f64>,
}

/// The offline plan sampled at the MPC knot spacing, padded with θ_O,g after its end.
#[derive(Clone, Debug)]
pub struct HorizonReference {
    reference: Reference,
    goal_theta_o_rad: f64,
    period_s: f64,
}

impl HorizonReference {
    /// Rejects a reference without duration or with non-finite knots at its ends.
    pub fn new(
        reference: Reference,
        goal_theta_o_rad: f64,
        period_s: f64,
    ) -> Result<Self, MpcError> {
        let duration = reference.duration_s();
        if !(duration.is_finite() && duration > 0.0) {
            return Err(MpcError::Reference(ReferenceError::TooShort {
                duration_s: duration,
            }));
        }
        let ends = [reference.at(0.0), reference.at(duration)];
        if ends.iter().flatten().any(|v| !v.is_finite()) {
            return Err(MpcError::Reference(ReferenceError::NonFinite));
        }
        Ok(Self {
            reference,
            goal_theta_o_rad,
            period_s,
        })
    }

    pub fn reference(&self) -> &Reference {
        &self.reference
    }

    pub fn duration_s(&self) -> f64 {
        self.reference.duration_s()
    }

    /// The plan's knot at `time_s` (held at the last knot after the end, at the start
    /// before it; θ_O padded with the goal after the end).
    pub fn knot_at(&self, time_s: f64) -> [f64; NV] {
        let clamped = if time_s.is_finite() { time_s } else { 0.0 };
        let mut z = self.reference.at(clamped.max(0.0));
        if clamped > self.duration_s() {
            z[TH_O] = self.goal_theta_o_rad;
        }
        z
    }

    /// θ̄_O at the knots t+1..t+len of the step at `time_s`.
    pub fn fill_theta_o(&self, time_s: f64, out: &mut [f64]) {
        for (k, v) in out.iter_mut().enumerate() {
            *v = self.knot_at(self.knot_time_s(time_s, k))[TH_O];
        }
    }

    /// The cold start of the step at `time_s`: the plan's knots t+1..t+N, with θ_G
    /// recomputed through E7 for the measured in-grasp rotation, into `x` (knot-major).
    pub fn fill_initial_knots(&self, time_s: f64, grasp_offset_rad: f64, x: &mut [f64]) {
        for (k, z) in x.chunks_exact_mut(NV).enumerate() {
            z.copy_from_slice(&self.knot_at(self.knot_time_s(time_s, k)));
            z[TH_G] = z[TH_T] - grasp_offset_rad;
        }
    }

    /// Time of horizon knot `k` (0-based: knot t+1+k) of the step at `time_s`.
    fn knot_time_s(&self, time_s: f64, k: usize) -> f64 {
        time_s + (k + 1) as f64 * self.period_s
    }
}
