//! The tool's shape, written once for the mechanics and the plant (MODEL.md §2.2, §3.1).
//!
//! Both models live in the tip-face frame Σ_T: origin at the centre c of the tip face, x_T
//! along the face, y_T its normal pointing into the object, so the tip plane P is y_T = 0.
//! The mechanics takes P as the line B slides on, with the grasp centre s, the COM t and the
//! frame offset γ_T ([`crate::params::ModelParams`], built from this type by
//! [`crate::scenario::Scenario::model_params`]); the plant collides with the stick outline
//! [`ToolGeometry::outline_m`], whose edge 0 is the same tip face (the section of the stick by
//! P, centred on c). Building both from one [`ToolGeometry`] is what makes them agree.

use std::fmt;

use crate::planar::{add, norm, perp, scale, Vec2};

/// A straight stick of constant width, its tip face in P.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToolGeometry {
    /// s: grasp centre S in Σ_T. It also fixes the stick's axis a = s/|s| (tip → back).
    pub grasp_m: Vec2,
    /// t: tool COM in Σ_T.
    pub com_m: Vec2,
    /// γ_T: angle of Σ_T relative to the gripper frame Σ_G at zero in-grasp slip.
    pub gamma_rad: f64,
    /// t_w: width of the stick perpendicular to its axis.
    pub tip_width_m: f64,
    /// L_T: length of the stick along its axis, from P.
    pub length_m: f64,
}

/// Why a tool outline cannot be built from its geometry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ToolShapeError {
    /// The grasp centre s is (numerically) at the tip, so the tool axis is undefined.
    ZeroGraspVector,
    /// The stick does not lie behind the tip plane (a_y ≥ 0 in Σ_T): the axis would point into
    /// the object or along P.
    AxisNotBehindTip,
    /// The outline is not a convex counter-clockwise quadrilateral (the stick is shorter than
    /// its bevelled tip).
    NotConvex,
}

impl ToolShapeError {
    /// The scenario key to fix.
    pub fn field(&self) -> &'static str {
        match self {
            Self::ZeroGraspVector | Self::AxisNotBehindTip => "tool.grasp_m",
            Self::NotConvex => "tool.length_m",
        }
    }
}

impl fmt::Display for ToolShapeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::ZeroGraspVector => "must be non-zero: it defines the tool axis a = s/|s|",
            Self::AxisNotBehindTip => {
                "the tool axis a = s/|s| must point away from the object (s_y < 0 in Σ_T)"
            }
            Self::NotConvex => {
                "the tool polygon is degenerate: the stick must be longer than its bevelled tip"
            }
        })
    }
}

impl std::error::Error for ToolShapeError {}

impl ToolGeometry {
    /// Tool T1 of MODEL.md §2.8: s = (0, −0.20), t = (0, −0.15), γ_T = 0, 10 mm × 0.30 m.
    pub fn t1() -> Self {
        Self {
            grasp_m: [0.0, -0.20],
            com_m: [0.0, -0.15],
            gamma_rad: 0.0,
            tip_width_m: 0.010,
            length_m: 0.30,
        }
    }

    /// a = s/|s|, the stick's axis from the tip towards its back, pointing behind P.
    pub fn axis(&self) -> Result<Vec2, ToolShapeError> {
        let s_norm = norm(self.grasp_m);
        if s_norm.is_nan() || s_norm <= 1e-9 {
            return Err(ToolShapeError::ZeroGraspVector);
        }
        let axis = scale(1.0 / s_norm, self.grasp_m);
        if axis[1] >= -1e-9 {
            return Err(ToolShapeError::AxisNotBehindTip);
        }
        Ok(axis)
    }

    /// The two ends of the tip face in Σ_T: on P (y_T = 0), centred on c, the first at
    /// +x_T. For a bevelled tool it is the section of the stick by P, t_w / cos β long.
    pub fn tip_face_m(&self) -> Result<[Vec2; 2], ToolShapeError> {
        let axis = self.axis()?;
        let (side, half) = (perp(axis), self.tip_width_m / 2.0);
        // Where the long edge ±(t_w/2)e + λa meets P (y = 0): λ = ∓(t_w/2) e_y / a_y.
        let lambda = -half * side[1] / axis[1];
        Ok([
            add(scale(half, side), scale(lambda, axis)),
            add(scale(-half, side), scale(-lambda, axis)),
        ])
    }

    /// The stick's outline in Σ_T, counter-clockwise: 0, 1 = the tip face
    /// ([`Self::tip_face_m`], edge 0 in P with outward normal +y_T), 2, 3 = the back corners,
    /// a length L along the axis. For T1 (a = (0, −1)) it is [−t_w/2, t_w/2] × [−L, 0].
    pub fn outline_m(&self) -> Result<[Vec2; 4], ToolShapeError> {
        let axis = self.axis()?;
        // Side direction e = a rotated by +90°: (1, 0) for T1, so vertex 0 is at +x_T.
        let (side, half) = (perp(axis), self.tip_width_m / 2.0);
        let [tip_plus, tip_minus] = self.tip_face_m()?;
        let back_minus = add(scale(-half, side), scale(self.length_m, axis));
        let back_plus = add(scale(half, side), scale(self.length_m, axis));
        let outline = [tip_plus, tip_minus, back_minus, back_plus];
        if is_convex_ccw(&outline) {
            Ok(outline)
        } else {
            Err(ToolShapeError::NotConvex)
        }
    }
}

/// Every turn between consecutive edges of `vertices` is strictly to the left.
fn is_convex_ccw(vertices: &[Vec2]) -> bool {
    use crate::planar::{cross, sub};
    let n = vertices.len();
    (0..n).all(|i| {
        let e0 = sub(vertices[(i + 1) % n], vertices[i]);
        let e1 = sub(vertices[(i + 2) % n], vertices[(i + 1) % n]);
        cross(e0, e1) > 0.0
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tool(grasp_m: Vec2) -> ToolGeometry {
        ToolGeometry {
            grasp_m,
            ..ToolGeometry::t1()
        }
    }

    #[test]
    fn t1_outline_is_the_rectangle_of_model_md() {
        let outline = ToolGeometry::t1().outline_m().unwrap();
        let expected = [[0.005, 0.0], [-0.005, 0.0], [-0.005, -0.3], [0.005, -0.3]];
        for (v, e) in outline.iter().zip(expected) {
            assert!(
                (v[0] - e[0]).abs() < 1e-15 && (v[1] - e[1]).abs() < 1e-15,
                "{v:?}"
            );
        }
    }

    #[test]
    fn bevelled_tip_face_lies_in_p_and_is_centred_on_c() {
        let beta = 10f64.to_radians();
        let t2 = tool([-0.2 * beta.sin(), -0.2 * beta.cos()]);
        let [v0, v1] = t2.tip_face_m().unwrap();
        assert!(v0[1].abs() < 1e-15 && v1[1].abs() < 1e-15);
        assert!((v0[0] + v1[0]).abs() < 1e-15);
        assert!((v0[0] - 0.005 / beta.cos()).abs() < 1e-15);
        assert_eq!(&t2.outline_m().unwrap()[..2], &[v0, v1]);
    }

    #[test]
    fn bad_tool_axes_are_errors_not_panics() {
        let outline = |s| tool(s).outline_m();
        assert_eq!(outline([0.0, 0.0]), Err(ToolShapeError::ZeroGraspVector));
        assert_eq!(outline([0.0, 0.2]), Err(ToolShapeError::AxisNotBehindTip));
        assert_eq!(
            outline([f64::NAN, -0.2]),
            Err(ToolShapeError::ZeroGraspVector)
        );
        let stubby = ToolGeometry {
            grasp_m: [-0.2, -0.01],
            length_m: 1e-4,
            ..ToolGeometry::t1()
        };
        assert_eq!(stubby.outline_m(), Err(ToolShapeError::NotConvex));
        assert_eq!(ToolShapeError::NotConvex.field(), "tool.length_m");
    }
}
