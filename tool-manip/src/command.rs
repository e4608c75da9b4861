//! What the robot is told: the gripper command, and the grasp-point kinematics that turn a
//! knot (θ_O, θ_T, θ_G) of an object (pivot, size) into a gripper pose. A low module: the
//! planner's replay, the MPC and the plant all use it, and it depends on none of them.

use crate::planar::{add, rotate};

/// What the robot is asked to do during one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GripperCommand {
    /// Commanded gripper pose (x_G, y_G, θ_G) in Σ_W (m, m, rad).
    pub pose: [f64; 3],
    /// Feed-forward wrench F_ff on the gripper in Σ_W (N, N, N·m).
    pub wrench: [f64; 3],
}

impl GripperCommand {
    /// Stay at `pose` with no feed-forward wrench.
    pub fn hold(pose: [f64; 3]) -> Self {
        Self {
            pose,
            wrench: [0.0; 3],
        }
    }

    /// The command of a plan knot: pose and F_ff = (R(θ_G,cmd) u, 0), with u = w_G the
    /// gripper's force on the tool in Σ_G (MODEL.md §3.4).
    pub fn from_plan(pose: [f64; 3], u_gripper_n: [f64; 2]) -> Self {
        let f = rotate(pose[2], u_gripper_n);
        Self {
            pose,
            wrench: [f[0], f[1], 0.0],
        }
    }

    pub fn is_finite(&self) -> bool {
        self.pose.iter().chain(&self.wrench).all(|v| v.is_finite())
    }
}

/// p_S = p_A + R(θ_O) r_O + R(θ_T) s: where the grasp centre is when the tool's tip touches
/// the object's corner B = p_A + R(θ_O) r_O (r_O = (w, h)), with s the grasp centre in Σ_T.
pub fn grasp_position_m(
    pivot_m: [f64; 2],
    size_m: [f64; 2],
    theta_o_rad: f64,
    theta_t_rad: f64,
    tool_grasp_m: [f64; 2],
) -> [f64; 2] {
    let b = add(pivot_m, rotate(theta_o_rad, size_m));
    add(b, rotate(theta_t_rad, tool_grasp_m))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plan_feed_forward_is_u_rotated_into_the_world() {
        let cmd = GripperCommand::from_plan([0.0, 0.0, std::f64::consts::FRAC_PI_2], [1.0, 2.0]);
        assert!((cmd.wrench[0] + 2.0).abs() < 1e-12 && (cmd.wrench[1] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_grasp_sits_at_b_plus_the_turned_grasp_offset() {
        let p = grasp_position_m(
            [0.0, 0.0],
            [0.1, 0.15],
            0.0,
            std::f64::consts::FRAC_PI_2,
            [0.0, -0.2],
        );
        assert!((p[0] - 0.3).abs() < 1e-12 && (p[1] - 0.15).abs() < 1e-12);
    }
}
