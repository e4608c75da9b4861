//! The paper's open-loop controller (MODEL.md §2.12): replay the plan's
//! gripper pose, gripper angle and feed-forward force through the stiffness
//! controller, translated so that the tool touches B at t = 0.

use crate::command::{grasp_position_m, GripperCommand};
use crate::mechanics::{TH_G, TH_O, TH_T, U_X, U_Y};
use crate::planner::Reference;
use crate::scenario::Scenario;

/// The gripper pose (p_S, θ_G) of a knot, for the nominal object and pivot.
pub fn knot_gripper_pose(s: &Scenario, z: &[f64]) -> [f64; 3] {
    let size_m = [s.object.width_m, s.object.height_m];
    let p_s = grasp_position_m(s.object.pivot_m, size_m, z[TH_O], z[TH_T], s.tool.grasp_m);
    [p_s[0], p_s[1], z[TH_G]]
}

pub struct OpenLoopController {
    scenario: Scenario,
    reference: Reference,
    /// Actual minus planned gripper position at t = 0.
    offset_m: [f64; 2],
}

impl OpenLoopController {
    /// `start_gripper_pose` is where the robot found the contact.
    pub fn new(scenario: &Scenario, reference: Reference, start_gripper_pose: [f64; 3]) -> Self {
        let planned = knot_gripper_pose(scenario, &reference.at(0.0));
        let offset_m = [
            start_gripper_pose[0] - planned[0],
            start_gripper_pose[1] - planned[1],
        ];
        Self {
            scenario: scenario.clone(),
            reference,
            offset_m,
        }
    }

    pub fn command(&self, time_s: f64) -> GripperCommand {
        let z = self.reference.at(time_s);
        let pose = knot_gripper_pose(&self.scenario, &z);
        let translated = [
            pose[0] + self.offset_m[0],
            pose[1] + self.offset_m[1],
            pose[2],
        ];
        GripperCommand::from_plan(translated, [z[U_X], z[U_Y]])
    }
}
