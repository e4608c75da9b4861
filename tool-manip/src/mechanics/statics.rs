//! Exact static solve of one knot from its two DOF (θ_O, θ_T), for the paper's zero-moment
//! grasp (E6 = 0). With a bounded grasp moment (MODEL.md §2.13) the knot is not determined
//! by (θ_O, θ_T) and this solve returns the zero-moment member of the family.

use std::fmt;

use super::{F_AX, F_AY, F_N, F_T, NV, TH_G, TH_O, TH_T, U_X, U_Y};
use crate::params::ModelParams;

/// |det| of the (f_t, f_n) system below this fraction of |s|·|r_O| counts as singular.
const SINGULAR_REL: f64 = 1e-12;

/// Why a knot has no static solution.
#[derive(Clone, Debug, PartialEq)]
pub enum StaticsError {
    /// E3 and E6 are dependent: the contact force has no moment arm about A that E6 allows
    /// (for T1 this is b(δ) = 0, δ = π − atan(w/h), MODEL.md §4-3).
    Singular { det: f64, delta_rad: f64 },
}

impl fmt::Display for StaticsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Singular { det, delta_rad } => write!(
                f,
                "no static solution at delta = {:.3} deg: moment equations E3/E6 are singular (det = {det:.3e})",
                delta_rad.to_degrees()
            ),
        }
    }
}

impl std::error::Error for StaticsError {}

/// The full knot z = [θ_O, θ_T, θ_G, f_Ax, f_Ay, f_t, f_n, u_x, u_y] in equilibrium at
/// (θ_O, θ_T): θ_G from E7, (f_t, f_n) from E3 and E6, f_A from E1-E2, u from E4-E5.
pub fn static_knot(
    p: &ModelParams,
    theta_o_rad: f64,
    theta_t_rad: f64,
) -> Result<[f64; NV], StaticsError> {
    let g = p.gravity_mps2;
    let (w, h) = (p.object_width_m, p.object_height_m);
    let [c_x, c_y] = p.object_com_m;
    let [s_x, s_y] = p.tool_grasp_m;
    let [t_x, t_y] = p.tool_com_m;
    let (s_o, c_o) = theta_o_rad.sin_cos();
    let (s_t, c_t) = theta_t_rad.sin_cos();
    let delta_rad = theta_t_rad - theta_o_rad;
    let (s_d, c_d) = delta_rad.sin_cos();
    let arm_a = w * s_d - h * c_d;
    let arm_b = w * c_d + h * s_d;

    // [−s_y  s_x] [f_t]   [m_T g (cT (t_x−s_x) − sT (t_y−s_y))]   (E6, moments about S)
    // [ a     b ] [f_n] = [m_O g (c_x cO − c_y sO)            ]   (E3, moments about A)
    let rhs_e6 = p.tool_mass_kg * g * (c_t * (t_x - s_x) - s_t * (t_y - s_y));
    let rhs_e3 = p.object_mass_kg * g * (c_x * c_o - c_y * s_o);
    let det = -s_y * arm_b - s_x * arm_a;
    let scale = s_x.hypot(s_y) * w.hypot(h);
    if det.is_nan() || det.abs() <= SINGULAR_REL * scale {
        return Err(StaticsError::Singular { det, delta_rad });
    }
    let f_t = (rhs_e6 * arm_b - s_x * rhs_e3) / det;
    let f_n = (-s_y * rhs_e3 - arm_a * rhs_e6) / det;

    // World tool force on the object; the floor balances the object, the gripper the tool.
    let fb_x = c_t * f_t - s_t * f_n;
    let fb_y = s_t * f_t + c_t * f_n;
    let theta_g_rad = theta_t_rad - p.theta_s_rad - p.tool_gamma_rad;
    let (s_g, c_g) = theta_g_rad.sin_cos();
    let grip_x = fb_x;
    let grip_y = fb_y + p.tool_mass_kg * g;

    let mut z = [0.0; NV];
    z[TH_O] = theta_o_rad;
    z[TH_T] = theta_t_rad;
    z[TH_G] = theta_g_rad;
    z[F_AX] = -fb_x;
    z[F_AY] = p.object_mass_kg * g - fb_y;
    z[F_T] = f_t;
    z[F_N] = f_n;
    // u = R(θ_G)ᵀ (F_B + (0, m_T g)).
    z[U_X] = c_g * grip_x + s_g * grip_y;
    z[U_Y] = -s_g * grip_x + c_g * grip_y;
    Ok(z)
}

#[cfg(test)]
mod tests {
    use super::super::geometry::balance_residuals;
    use super::super::testing::{all_scenarios, p0_reference, Rng};
    use super::*;

    #[test]
    fn reproduces_reference_knot_0() {
        let p = ModelParams::p0();
        let reference = p0_reference();
        let r = &reference[0];
        let z = static_knot(&p, r[TH_O], r[TH_T]).expect("knot 0 is regular");
        let err = z
            .iter()
            .zip(r)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        eprintln!("static solve vs reference knot 0: max |dz| = {err:.3e}");
        assert!(err < 1e-8, "max |dz| = {err:e}");
    }

    /// Every reference knot is a static equilibrium; the error grows only where E3/E6 are
    /// ill-conditioned (δ near δ*).
    #[test]
    fn reproduces_all_reference_knots() {
        let p = ModelParams::p0();
        let mut worst = (0.0, 0);
        for (k, r) in p0_reference().iter().enumerate() {
            let z = static_knot(&p, r[TH_O], r[TH_T]).expect("reference knots are regular");
            let err = z
                .iter()
                .zip(r)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            if err > worst.0 {
                worst = (err, k);
            }
        }
        eprintln!(
            "static solve vs all reference knots: max |dz| = {:.3e} at knot {}",
            worst.0, worst.1
        );
        assert!(worst.0 < 1e-7);
    }

    #[test]
    fn solution_balances_for_all_tools() {
        let mut rng = Rng::new(4242);
        for (name, p) in all_scenarios() {
            for _ in 0..100 {
                let theta_o = rng.uniform(0.0, 1.5);
                let theta_t = theta_o + rng.uniform(1.75, 2.97);
                match static_knot(&p, theta_o, theta_t) {
                    Ok(z) => {
                        let r = balance_residuals(&p, &z).max_abs();
                        let f_scale = 1.0 + z[F_T].abs().max(z[F_N].abs());
                        assert!(r < 1e-12 * f_scale, "{name}: residual {r:e}");
                    }
                    Err(e) => panic!("{name}: {e}"),
                }
            }
        }
    }

    #[test]
    fn singular_at_zero_moment_arm() {
        let p = ModelParams::p0();
        let delta_star = std::f64::consts::PI - (p.object_width_m / p.object_height_m).atan();
        let err = static_knot(&p, 0.2, 0.2 + delta_star).unwrap_err();
        assert!(matches!(err, StaticsError::Singular { .. }));
        assert!(err.to_string().contains("singular"));
    }

    #[test]
    fn t1_tangential_force_is_fixed_by_tool_weight() {
        // MODEL.md §2.5: f_t = −m_T g (1 − L/(2d)) sin θ_T = −0.1226 N at θ_T = π/2.
        let p = ModelParams::p0();
        let z = static_knot(&p, 0.0, std::f64::consts::FRAC_PI_2).expect("regular");
        assert!(
            (z[F_T] + 0.05 * 9.81 * 0.25).abs() < 1e-12,
            "f_t = {}",
            z[F_T]
        );
    }
}
