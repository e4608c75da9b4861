//! The robot command of an MPC knot (MODEL.md §2.12), always finite and within the grasp
//! force limit:
//! θ_G,cmd = θ*_G; p_S,cmd = p̂_A + R(θ*_O) r̂_O + R(θ*_T) (s − d̂ e_x); F_ff = R(θ*_G) u*,
//! zero moment (d̂: B's place on the tip face, 0 = at the contact point c).

use crate::command::{grasp_position_m, GripperCommand};
use crate::mechanics::{TH_G, TH_O, TH_T, U_X, U_Y};
use crate::scenario::Scenario;

use super::parameters::MpcMeasurement;

/// What the command needs of the object and the contact: p̂_A, r̂_O and d̂.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectEstimate {
    pub pivot_m: [f64; 2],
    pub size_m: [f64; 2],
    /// B's place on the tip face along x_T from c.
    pub contact_offset_m: f64,
}

impl ObjectEstimate {
    pub fn of(m: &MpcMeasurement) -> Self {
        Self {
            pivot_m: m.pivot_m,
            size_m: m.size_m,
            contact_offset_m: m.contact_offset_m,
        }
    }
}

/// The tool and force-limit constants the command needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CommandGeometry {
    /// s: grasp centre in Σ_T.
    pub tool_grasp_m: [f64; 2],
    /// u_max: bound on |u_x|, |u_y| (the pad friction square).
    pub u_max_n: f64,
}

impl CommandGeometry {
    pub fn new(scenario: &Scenario) -> Self {
        Self {
            tool_grasp_m: scenario.tool.grasp_m,
            u_max_n: scenario.grasp.u_max_n,
        }
    }

    /// p_S = p_A + R(θ_O) r_O + R(θ_T) (s − d e_x): the grasp centre when B touches the
    /// tip face `contact_offset_m` along x_T from c.
    pub fn grasp_position_m(
        &self,
        object: ObjectEstimate,
        theta_o_rad: f64,
        theta_t_rad: f64,
    ) -> [f64; 2] {
        let [s_x, s_y] = self.tool_grasp_m;
        let grasp = [s_x - object.contact_offset_m, s_y];
        grasp_position_m(
            object.pivot_m,
            object.size_m,
            theta_o_rad,
            theta_t_rad,
            grasp,
        )
    }

    /// The command of knot `z` for the estimated object; u is clamped to ±u_max (a solve
    /// at tolerance may exceed its bound by Ipopt's bound relaxation). `None` if any value
    /// is not finite.
    pub fn knot_command(&self, z: &[f64], object: ObjectEstimate) -> Option<GripperCommand> {
        let p_s = self.grasp_position_m(object, z[TH_O], z[TH_T]);
        let u = [z[U_X], z[U_Y]].map(|v| v.clamp(-self.u_max_n, self.u_max_n));
        let command = GripperCommand::from_plan([p_s[0], p_s[1], z[TH_G]], u);
        command.is_finite().then_some(command)
    }

    /// Hold the measured gripper pose with zero feed-forward. `None` if it is not finite.
    pub fn hold_measured(&self, m: &MpcMeasurement) -> Option<GripperCommand> {
        let p_s = self.grasp_position_m(ObjectEstimate::of(m), m.theta_o_rad, m.theta_t_rad);
        let command = GripperCommand::hold([p_s[0], p_s[1], m.theta_g_rad]);
        command.is_finite().then_some(command)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::NV;
    use crate::planar::rotate;

    #[test]
    fn knot_command_places_the_grasp_and_clamps_the_force() {
        let g = CommandGeometry::new(&Scenario::p0());
        let mut z = [0.0; NV];
        z[TH_T] = std::f64::consts::FRAC_PI_2;
        z[TH_G] = 0.3;
        z[U_X] = 100.0;
        z[U_Y] = -1.0;
        let object = ObjectEstimate {
            pivot_m: [0.0, 0.0],
            size_m: [0.1, 0.15],
            contact_offset_m: 0.0,
        };
        let c = g.knot_command(&z, object).unwrap();
        // B = (0.1, 0.15); s = (0, −0.2) turned by 90° is (0.2, 0).
        assert!((c.pose[0] - 0.3).abs() < 1e-12 && (c.pose[1] - 0.15).abs() < 1e-12);
        assert_eq!(c.pose[2], 0.3);
        let f = rotate(0.3, [g.u_max_n, -1.0]);
        assert!((c.wrench[0] - f[0]).abs() < 1e-12 && (c.wrench[1] - f[1]).abs() < 1e-12);
        // B 3 mm along x_T (world +y here) from c: the tool, and its grasp, sit 3 mm lower.
        let off = g
            .knot_command(
                &z,
                ObjectEstimate {
                    contact_offset_m: 3e-3,
                    ..object
                },
            )
            .unwrap();
        assert!((off.pose[0] - 0.3).abs() < 1e-12 && (off.pose[1] - 0.147).abs() < 1e-12);
        z[TH_O] = f64::NAN;
        assert!(g.knot_command(&z, object).is_none());
    }
}
