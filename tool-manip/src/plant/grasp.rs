//! The grasp (patch C, MODEL.md §3.1, §3.3): the relative pose ξ of the tool in the gripper, its
//! Jacobian, and the ellipsoidal limit surface D = diag(f_max, f_max, m_max).
//!
//! ξ_xy = R(θ_G)ᵀ(p_c + R(θ_T)s − p_G) is where the tool's grasp point S′ sits in Σ_G, and
//! ξ_θ = θ_T − γ_T − θ_G = θ_S. Work conjugate to Δξ is a wrench on the tool with its force in
//! Σ_G and its moment about S′; the pads dissipate h_LS(Δξ) = ‖D Δξ‖, so the transmitted
//! wrench w satisfies ‖D⁻¹ w‖ ≤ 1, i.e. (f_x/f_max)² + (f_y/f_max)² + (m/m_max)² ≤ 1.

use super::geometry::{perp, rotate, sub, to_world, Vec2};
use super::state::{PlantState, GRIPPER, NQ, TOOL};

/// Grasp kinematics and friction limits.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct GraspModel {
    /// s: grasp centre in Σ_T.
    grasp_m: Vec2,
    /// γ_T.
    gamma_rad: f64,
    /// D = (f_max, f_max, m_max) in N, N, N·m.
    limit: [f64; 3],
}

impl GraspModel {
    /// f_max = 2 μ_C F_N (two pads), m_max = f_max r̄ (MODEL.md §3.3).
    pub fn new(
        grasp_m: Vec2,
        gamma_rad: f64,
        mu: f64,
        grip_force_n: f64,
        mean_radius_m: f64,
    ) -> Self {
        let f_max = 2.0 * mu * grip_force_n;
        Self {
            grasp_m,
            gamma_rad,
            limit: [f_max, f_max, f_max * mean_radius_m],
        }
    }

    /// D = (f_max, f_max, m_max).
    pub fn limit(&self) -> [f64; 3] {
        self.limit
    }

    /// ξ = (ξ_x, ξ_y, ξ_θ) at `state`.
    pub fn relative_pose(&self, state: &PlantState) -> [f64; 3] {
        relative_pose(self.grasp_m, self.gamma_rad, state)
    }

    /// J_ξ = ∂ξ/∂q at `state` (rows ξ_x, ξ_y, ξ_θ).
    pub fn jacobian(&self, state: &PlantState) -> [[f64; NQ]; 3] {
        let gripper = state.gripper();
        let tool = state.tool();
        let xi = self.relative_pose(state);
        let (s, c) = gripper[2].sin_cos();
        // R(θ_G)ᵀ rows.
        let rt = [[c, s], [-s, c]];
        let lever = rotate(-gripper[2], perp(rotate(tool[2], self.grasp_m)));
        // d/dθ_G of R(−θ_G) d is −perp(R(−θ_G) d) = −perp(ξ_xy).
        let spin = perp([xi[0], xi[1]]);
        let mut jac = [[0.0; NQ]; 3];
        for k in 0..2 {
            jac[k][GRIPPER] = -rt[k][0];
            jac[k][GRIPPER + 1] = -rt[k][1];
            jac[k][GRIPPER + 2] = -spin[k];
            jac[k][TOOL] = rt[k][0];
            jac[k][TOOL + 1] = rt[k][1];
            jac[k][TOOL + 2] = lever[k];
        }
        jac[2][TOOL + 2] = 1.0;
        jac[2][GRIPPER + 2] = -1.0;
        jac
    }
}

/// ξ for a tool with grasp vector `grasp_m` (s in Σ_T) and angle offset γ_T.
pub(crate) fn relative_pose(grasp_m: Vec2, gamma_rad: f64, state: &PlantState) -> [f64; 3] {
    let gripper = state.gripper();
    let tool = state.tool();
    let s_world = to_world(tool, grasp_m);
    let xy = rotate(-gripper[2], sub(s_world, [gripper[0], gripper[1]]));
    [xy[0], xy[1], tool[2] - gamma_rad - gripper[2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobian_matches_finite_differences() {
        let grasp = GraspModel::new([-0.03, -0.19], 0.17, 0.5, 15.0, 0.00594);
        let state = PlantState {
            q: [0.11, 0.31, 1.2, 0.1, 0.15, 1.45, 0.0, 0.0, 0.2],
        };
        let jac = grasp.jacobian(&state);
        let h = 1e-7;
        let columns = (0..NQ).map(|j| {
            let (mut plus, mut minus) = (state, state);
            plus.q[j] += h;
            minus.q[j] -= h;
            let (xp, xm) = (grasp.relative_pose(&plus), grasp.relative_pose(&minus));
            [0, 1, 2].map(|k| (xp[k] - xm[k]) / (2.0 * h))
        });
        for (j, fd) in columns.enumerate() {
            for (k, (f, row)) in fd.iter().zip(&jac).enumerate() {
                assert!(
                    (f - row[j]).abs() < 1e-8,
                    "row {k} col {j}: {f} vs {}",
                    row[j]
                );
            }
        }
    }

    #[test]
    fn limit_surface_of_the_defaults() {
        let grasp = GraspModel::new([0.0, -0.2], 0.0, 0.5, 15.0, 0.00594);
        let [f, _, m] = grasp.limit();
        assert_eq!(f, 15.0);
        assert!((m - 0.0891).abs() < 1e-12);
    }
}
