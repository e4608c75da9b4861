//! Planar rigid-body geometry of the plant (MODEL.md §2.1, §3.1): small 2-vector helpers,
//! material-point Jacobians, the SE(2) pose update and the object and tool polygons (the tool's
//! from the [`ToolGeometry`] the mechanics share).
//!
//! A body pose is `[x, y, θ]` of its frame origin in Σ_W (angles CCW). A displacement
//! `Δq_b = [Δx, Δy, Δθ]` moves the material point at world offset `r` from the origin by
//! `Δp = (Δx, Δy) + Δθ·perp(r)` to first order; every contact and grasp row uses that map.

pub use crate::planar::Vec2;
pub(crate) use crate::planar::{add, cross, dot, norm, perp, rotate, scale, sub};
use crate::tool::{ToolGeometry, ToolShapeError};

/// Number of vertices of both plant polygons (a rectangle and a stick).
pub const POLYGON_VERTICES: usize = 4;

/// World position of the body point `r_body` (coordinates in the body frame).
pub(crate) fn to_world(pose: [f64; 3], r_body: Vec2) -> Vec2 {
    add([pose[0], pose[1]], rotate(pose[2], r_body))
}

/// World offset of a world point from the body origin (the lever arm of the point).
pub(crate) fn arm(pose: [f64; 3], p_world: Vec2) -> Vec2 {
    sub(p_world, [pose[0], pose[1]])
}

/// Row `d · ∂p/∂q_b` for the material point at lever arm `arm`: how far the point moves
/// along the world direction `d` per unit `[Δx, Δy, Δθ]` of its body.
pub(crate) fn directional_row(d: Vec2, arm: Vec2) -> [f64; 3] {
    [d[0], d[1], dot(d, perp(arm))]
}

/// Generalised force `[F_x, F_y, arm × F]` on `[x, y, θ]` of a world force at lever arm `arm`.
pub(crate) fn generalized_force(arm: Vec2, force: Vec2) -> [f64; 3] {
    [force[0], force[1], cross(arm, force)]
}

/// Applies a body displacement on SE(2): the motion whose first-order point velocities are
/// `Δp + Δθ·perp(r)`, integrated exactly.
///
/// Why not `q + Δq`: a body that pivots about a material point other than its origin (the tool
/// stuck in the grasp turns about S, 0.2 m from its origin c) would then drift radially by
/// |r|Δθ²/2 every step; the exponential map keeps any point with zero linear velocity fixed.
pub(crate) fn apply_displacement(pose: [f64; 3], delta: [f64; 3]) -> [f64; 3] {
    let dtheta = delta[2];
    // V(Δθ) = [[sin/Δθ, −(1−cos)/Δθ], [(1−cos)/Δθ, sin/Δθ]], with series near 0 (no 0/0).
    let (a, b) = if dtheta.abs() < 1e-4 {
        let t2 = dtheta * dtheta;
        (1.0 - t2 / 6.0, dtheta / 2.0 - dtheta * t2 / 24.0)
    } else {
        (dtheta.sin() / dtheta, (1.0 - dtheta.cos()) / dtheta)
    };
    [
        pose[0] + a * delta[0] - b * delta[1],
        pose[1] + b * delta[0] + a * delta[1],
        pose[2] + dtheta,
    ]
}

/// A convex polygon with counter-clockwise vertices in its body frame. Edge `i` runs from
/// vertex `i` to vertex `i + 1` (cyclically); its outward normal is the edge direction
/// rotated by −90°.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polygon {
    pub vertices: [Vec2; POLYGON_VERTICES],
}

impl Polygon {
    /// The object rectangle [0, w] × [0, h] in Σ_O. Vertices: 0 = A (0, 0), 1 = bottom-right
    /// (w, 0), 2 = B (w, h), 3 = top-left (0, h); edge 0 is the bottom face.
    pub fn object(width_m: f64, height_m: f64) -> Self {
        Self {
            vertices: [
                [0.0, 0.0],
                [width_m, 0.0],
                [width_m, height_m],
                [0.0, height_m],
            ],
        }
    }

    /// The tool stick in Σ_T: [`ToolGeometry::outline_m`], so its edge 0 (vertices 0, 1) is
    /// the tip face in the mechanics' tip plane P (y_T = 0, outward normal +y_T, centred on c)
    /// and vertices 2, 3 are the back corners.
    pub(crate) fn tool(tool: &ToolGeometry) -> Result<Self, ToolShapeError> {
        Ok(Self {
            vertices: tool.outline_m()?,
        })
    }

    /// The vertices in Σ_W for a body at `pose`.
    pub(crate) fn world(&self, pose: [f64; 3]) -> [Vec2; POLYGON_VERTICES] {
        self.vertices.map(|v| to_world(pose, v))
    }
}

/// Mass properties of an unactuated body, for gravity and the quasi-dynamic regularisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Inertia {
    pub mass_kg: f64,
    /// COM in the body frame.
    pub com_body_m: Vec2,
    /// Moment of inertia about the COM (kg·m²).
    pub inertia_com_kgm2: f64,
}

impl Inertia {
    /// Mass matrix in the body's own coordinates `[x, y, θ]` of its frame origin (not the COM):
    /// `M = m JᵀJ + I_c e_θ e_θᵀ` with `J = [I₂ | perp(r_c)]`, r_c the world COM arm. Using the
    /// origin's coordinates without this coupling would make a free body spin about its origin.
    pub fn mass_matrix(&self, theta_rad: f64) -> [[f64; 3]; 3] {
        let r = rotate(theta_rad, self.com_body_m);
        let p = perp(r);
        let m = self.mass_kg;
        [
            [m, 0.0, m * p[0]],
            [0.0, m, m * p[1]],
            [m * p[0], m * p[1], m * dot(r, r) + self.inertia_com_kgm2],
        ]
    }

    /// World COM of the body at `pose`.
    pub fn com_world(&self, pose: [f64; 3]) -> Vec2 {
        to_world(pose, self.com_body_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn displacement_keeps_a_zero_velocity_point_fixed() {
        // Rotate a frame by 0.3 rad about the body point r = (0, −0.2): Δp_origin = −Δθ perp(R r).
        let pose = [0.1, 0.2, 0.4];
        let r_world = rotate(pose[2], [0.0, -0.2]);
        let dtheta = 0.3;
        let dp = scale(-dtheta, perp(r_world));
        let new = apply_displacement(pose, [dp[0], dp[1], dtheta]);
        let before = to_world(pose, [0.0, -0.2]);
        let after = to_world(new, [0.0, -0.2]);
        assert!(norm(sub(before, after)) < 1e-15, "{before:?} {after:?}");
        // Tiny angles use the series and agree with plain addition to first order.
        let small = apply_displacement(pose, [1e-3, -2e-3, 1e-9]);
        assert!((small[0] - (pose[0] + 1e-3)).abs() < 1e-11);
    }

    #[test]
    fn mass_matrix_is_kinetic_energy_of_the_com() {
        let body = Inertia {
            mass_kg: 0.3,
            com_body_m: [0.05, 0.075],
            inertia_com_kgm2: 1e-3,
        };
        let theta = 0.7;
        let m = body.mass_matrix(theta);
        let dq = [1e-3, -2e-3, 0.01];
        let quad: f64 = (0..3)
            .map(|i| (0..3).map(|j| dq[i] * m[i][j] * dq[j]).sum::<f64>())
            .sum();
        let v = add(
            [dq[0], dq[1]],
            scale(dq[2], perp(rotate(theta, body.com_body_m))),
        );
        let expected = body.mass_kg * dot(v, v) + body.inertia_com_kgm2 * dq[2] * dq[2];
        assert!((quad - expected).abs() < 1e-15);
    }
}
