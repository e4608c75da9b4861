//! Equation (6): the measured contact point p̄_B from encoders and tactile, and its noise.

use nalgebra::{Matrix2, Vector2};

use super::error::EstimatorError;
use crate::params::ModelParams;

/// One estimator sample (MODEL.md §2.11: the newest encoder and tactile readings at 2 Hz).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement {
    pub time_s: f64,
    /// p_S: gripper TCP (grasp centre) in Σ_W, from the joint encoders.
    pub p_s_m: [f64; 2],
    /// θ_G: gripper angle in Σ_W, from the joint encoders.
    pub theta_g_rad: f64,
    /// θ_S: in-grasp rotation from the tactile sensor; NaN when the reading is missing.
    pub theta_s_rad: f64,
}

/// The tool kinematics (6) needs: S and the frame offset of the tip plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToolKinematics {
    /// s: the grasp centre S in Σ_T.
    pub grasp_m: [f64; 2],
    /// γ_T: angle of Σ_T relative to Σ_G at zero in-grasp slip.
    pub gamma_rad: f64,
}

impl ToolKinematics {
    pub fn from_params(p: &ModelParams) -> Self {
        Self {
            grasp_m: p.tool_grasp_m,
            gamma_rad: p.tool_gamma_rad,
        }
    }

    pub(crate) fn validate(&self) -> Result<(), EstimatorError> {
        if !self.grasp_m.iter().all(|v| v.is_finite()) {
            return Err(EstimatorError::invalid("tool.grasp_m", "must be finite"));
        }
        if self.grasp_m == [0.0, 0.0] {
            return Err(EstimatorError::invalid(
                "tool.grasp_m",
                "must be non-zero: a grasp at the contact point gives no lever arm",
            ));
        }
        if !self.gamma_rad.is_finite() {
            return Err(EstimatorError::invalid("tool.gamma_rad", "must be finite"));
        }
        Ok(())
    }
}

/// θ_T = θ_G + θ_S + γ_T (E7).
fn tool_angle_rad(m: &Measurement, tool_gamma_rad: f64) -> f64 {
    m.theta_g_rad + m.theta_s_rad + tool_gamma_rad
}

/// (6): p̄_B = p_S − R(θ_T) s. `None` if any input is non-finite (a missing reading).
pub fn contact_point_from_measurement(
    m: &Measurement,
    tool_grasp_m: [f64; 2],
    tool_gamma_rad: f64,
) -> Option<[f64; 2]> {
    let (sin_t, cos_t) = tool_angle_rad(m, tool_gamma_rad).sin_cos();
    let [s_x, s_y] = tool_grasp_m;
    let p_b = [
        m.p_s_m[0] - (cos_t * s_x - sin_t * s_y),
        m.p_s_m[1] - (sin_t * s_x + cos_t * s_y),
    ];
    p_b.iter().all(|v| v.is_finite()).then_some(p_b)
}

/// Contact points farther out than this are corrupt readings, not data: far beyond any
/// workspace, and it keeps every squared residual finite (1e200 m would overflow the cost
/// to ∞ and freeze a full-history fit for good).
const MAX_CONTACT_M: f64 = 1e6;

/// A measurement reduced to what the fit uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Sample {
    pub time_s: f64,
    /// p̄_B in Σ_W.
    pub contact_m: Vector2<f64>,
    /// Σ⁻¹, the information of the error of p̄_B (the weight of its residual pair).
    pub information: Matrix2<f64>,
    /// t = R(θ_T) e_x: the tip face's direction in Σ_W, along which B may have slid.
    pub tip_face_m: Vector2<f64>,
    /// Whether B may sit off c in this sample (it comes after a contact event): p_B is then
    /// p̄_B + d t with the fit's offset d.
    pub carries_offset: bool,
}

impl Sample {
    /// `None` for a missing, non-finite or absurd reading (the caller counts it as skipped).
    pub fn new(
        m: &Measurement,
        tool: &ToolKinematics,
        measurement_std_m: f64,
        tool_angle_std_rad: f64,
    ) -> Option<Self> {
        if !m.time_s.is_finite() {
            return None;
        }
        let contact = contact_point_from_measurement(m, tool.grasp_m, tool.gamma_rad)?;
        if contact.iter().any(|v| v.abs() > MAX_CONTACT_M) {
            return None;
        }
        let theta_t_rad = tool_angle_rad(m, tool.gamma_rad);
        let covariance = contact_covariance(
            theta_t_rad,
            tool.grasp_m,
            measurement_std_m,
            tool_angle_std_rad,
        );
        let (sin_t, cos_t) = theta_t_rad.sin_cos();
        Some(Self {
            time_s: m.time_s,
            contact_m: Vector2::from(contact),
            information: covariance.try_inverse()?,
            tip_face_m: Vector2::new(cos_t, sin_t),
            carries_offset: false,
        })
    }

    /// ∂p_B/∂d: t after a contact event, 0 before.
    pub fn offset_direction(&self) -> Vector2<f64> {
        if self.carries_offset {
            self.tip_face_m
        } else {
            Vector2::zeros()
        }
    }
}

/// Σ = σ_p² I + σ_θ² v vᵀ with v = ∂p̄_B/∂θ_T = −R(θ_T) J s (J = 90° rotation): the angle
/// noise moves p̄_B only across the tool, |s| times amplified (MODEL.md §2.11 lever-arm note).
fn contact_covariance(
    theta_t_rad: f64,
    tool_grasp_m: [f64; 2],
    measurement_std_m: f64,
    tool_angle_std_rad: f64,
) -> Matrix2<f64> {
    let (sin_t, cos_t) = theta_t_rad.sin_cos();
    let [s_x, s_y] = tool_grasp_m;
    // J s = (−s_y, s_x); v = −R(θ_T) J s.
    let lever = -Vector2::new(-cos_t * s_y - sin_t * s_x, -sin_t * s_y + cos_t * s_x);
    Matrix2::identity() * measurement_std_m.powi(2)
        + lever * lever.transpose() * tool_angle_std_rad.powi(2)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reading(theta_s_rad: f64) -> Measurement {
        Measurement {
            time_s: 0.0,
            p_s_m: [0.3, 0.2],
            theta_g_rad: 1.9,
            theta_s_rad,
        }
    }

    #[test]
    fn contact_point_inverts_grasp_kinematics() {
        // A general tool (s_x ≠ 0, γ_T ≠ 0): p_S = p_B + R(θ_T) s must give back p_B.
        let (s, gamma) = ([0.03, -0.18], 0.2);
        let (p_b, theta_t) = ([0.1, 0.15], 2.0);
        let (sin_t, cos_t) = f64::sin_cos(theta_t);
        let m = Measurement {
            time_s: 1.0,
            p_s_m: [
                p_b[0] + cos_t * s[0] - sin_t * s[1],
                p_b[1] + sin_t * s[0] + cos_t * s[1],
            ],
            theta_g_rad: theta_t - 0.05 - gamma,
            theta_s_rad: 0.05,
        };
        let got = contact_point_from_measurement(&m, s, gamma).unwrap();
        assert!((got[0] - p_b[0]).abs() < 1e-15 && (got[1] - p_b[1]).abs() < 1e-15);
    }

    #[test]
    fn t1_lever_arm_is_b_along_the_tool_axis() {
        // T1, θ_T = π/2 (horizontal tool pointing left): b = (0, 0.2) in Σ_S', so p̄_B is
        // 0.2 m left of S.
        let m = Measurement {
            theta_g_rad: std::f64::consts::FRAC_PI_2,
            ..reading(0.0)
        };
        let got = contact_point_from_measurement(&m, [0.0, -0.2], 0.0).unwrap();
        assert!((got[0] - 0.1).abs() < 1e-15 && (got[1] - 0.2).abs() < 1e-15);
    }

    #[test]
    fn non_finite_inputs_give_none() {
        let tool = [0.0, -0.2];
        assert!(contact_point_from_measurement(&reading(f64::NAN), tool, 0.0).is_none());
        let mut m = reading(0.0);
        m.p_s_m[1] = f64::INFINITY;
        assert!(contact_point_from_measurement(&m, tool, 0.0).is_none());
        assert!(contact_point_from_measurement(&reading(0.0), [f64::NAN, 0.0], 0.0).is_none());
        let tool = ToolKinematics {
            grasp_m: tool,
            gamma_rad: 0.0,
        };
        let late = Measurement {
            time_s: f64::NAN,
            ..reading(0.0)
        };
        assert!(Sample::new(&late, &tool, 1e-4, 0.0).is_none());
    }

    #[test]
    fn lever_arm_covariance_matches_finite_differences() {
        // The angle noise direction is ∂p̄_B/∂θ_S, with magnitude |s|.
        let (s, sigma_a) = ([0.03, -0.18], 0.01);
        let m = reading(0.1);
        let h = 1e-7;
        let plus = contact_point_from_measurement(&reading(0.1 + h), s, 0.3).unwrap();
        let minus = contact_point_from_measurement(&reading(0.1 - h), s, 0.3).unwrap();
        let v = Vector2::new(plus[0] - minus[0], plus[1] - minus[1]) / (2.0 * h);
        let expected = v * v.transpose() * sigma_a * sigma_a;
        let got = contact_covariance(m.theta_g_rad + m.theta_s_rad + 0.3, s, 0.0, sigma_a);
        assert!((got - expected).abs().max() < 1e-12, "{got} vs {expected}");
        assert!((v.norm() - f64::hypot(s[0], s[1])).abs() < 1e-7);
    }
}
