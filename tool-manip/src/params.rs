//! Physical constants of the quasi-static knot model (MODEL.md §2.2-2.8), SI units.

use crate::tool::ToolGeometry;

/// Standard gravity used throughout the model [m/s²].
pub const GRAVITY_MPS2: f64 = 9.81;

/// Everything one knot's equations (E1-E7, I1-I6, G1) depend on besides the
/// decision variables. Frames: object quantities in Σ_O (origin at the pivot A),
/// tool vectors in the tip-plane frame Σ_T (origin at the contact point c).
#[derive(Clone, Debug, PartialEq)]
pub struct ModelParams {
    pub gravity_mps2: f64,
    /// w: object width along its bottom edge.
    pub object_width_m: f64,
    /// h: object height.
    pub object_height_m: f64,
    /// c: object COM in Σ_O.
    pub object_com_m: [f64; 2],
    /// m_O.
    pub object_mass_kg: f64,
    /// μ_A: floor friction at the pivot A.
    pub floor_mu: f64,
    /// ρ: half-width (tangent) of the vertex cone (4) at B; 1 for a rectangle.
    pub vertex_rho: f64,
    /// m_T.
    pub tool_mass_kg: f64,
    /// s: grasp centre S in Σ_T ([`ToolGeometry::grasp_m`], see `Scenario::model_params`).
    pub tool_grasp_m: [f64; 2],
    /// t: tool COM T in Σ_T ([`ToolGeometry::com_m`]).
    pub tool_com_m: [f64; 2],
    /// γ_T: angle of Σ_T relative to Σ_G at zero in-grasp slip ([`ToolGeometry::gamma_rad`]).
    pub tool_gamma_rad: f64,
    /// μ_B: friction between tool tip plane P and vertex B.
    pub tool_mu: f64,
    /// θ_S: in-grasp rotation, a parameter held constant over a horizon.
    pub theta_s_rad: f64,
}

impl ModelParams {
    /// Canonical scenario P0 (MODEL.md §2.8): box O1, tool T1, floor S3.
    pub fn p0() -> Self {
        let t1 = ToolGeometry::t1();
        Self {
            gravity_mps2: GRAVITY_MPS2,
            object_width_m: 0.10,
            object_height_m: 0.15,
            object_com_m: [0.05, 0.075],
            object_mass_kg: 0.30,
            floor_mu: 0.5,
            vertex_rho: 1.0,
            tool_mass_kg: 0.05,
            tool_grasp_m: t1.grasp_m,
            tool_com_m: t1.com_m,
            tool_gamma_rad: t1.gamma_rad,
            tool_mu: 0.4,
            theta_s_rad: 0.0,
        }
    }
}

impl Default for ModelParams {
    fn default() -> Self {
        Self::p0()
    }
}
