//! The robot's stiffness controller (MODEL.md §3.4): the massless gripper body is pulled by
//! K(q_G^cmd − q_G) + F_ff, and that wrench reaches the tool only through the grasp.

use std::f64::consts::{PI, TAU};

pub use crate::command::GripperCommand;

/// The wrench K(q_G^cmd − q_G) + F_ff at the current gripper pose (the constant part of the
/// spring force over the step; its K Δq_G part is the program's quadratic term).
///
/// The angle error is wrapped to (−π, π]: a command given 2π away from the gripper means the
/// same orientation, and the real controller turns the short way.
pub(crate) fn spring_wrench(
    stiffness: [f64; 3],
    cmd: &GripperCommand,
    gripper: [f64; 3],
) -> [f64; 3] {
    let error = [
        cmd.pose[0] - gripper[0],
        cmd.pose[1] - gripper[1],
        wrap_angle(cmd.pose[2] - gripper[2]),
    ];
    [0, 1, 2].map(|k| stiffness[k] * error[k] + cmd.wrench[k])
}

/// `angle` mapped to (−π, π].
pub(crate) fn wrap_angle(angle_rad: f64) -> f64 {
    let wrapped = angle_rad - TAU * ((angle_rad + PI) / TAU).floor();
    // floor puts exactly +π at −π; keep +π so that wrapping is the identity on (−π, π].
    if wrapped == -PI {
        PI
    } else {
        wrapped
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_is_identity_inside_and_short_way_outside() {
        assert_eq!(wrap_angle(0.3), 0.3);
        assert_eq!(wrap_angle(PI), PI);
        assert!((wrap_angle(TAU + 0.1) - 0.1).abs() < 1e-12);
        assert!((wrap_angle(-PI - 0.1) - (PI - 0.1)).abs() < 1e-12);
    }

    #[test]
    fn spring_plus_feed_forward() {
        let cmd = GripperCommand {
            pose: [0.01, 0.0, 0.1],
            wrench: [0.5, -1.0, 0.02],
        };
        let w = spring_wrench([300.0, 300.0, 50.0], &cmd, [0.0, 0.002, 0.0]);
        assert!((w[0] - 3.5).abs() < 1e-12);
        assert!((w[1] - (-1.6)).abs() < 1e-12);
        assert!((w[2] - 5.02).abs() < 1e-12);
    }
}
