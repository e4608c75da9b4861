//! The plant configuration q = [x_G, y_G, θ_G | x_c, y_c, θ_T | x_A, y_A, θ_O] (MODEL.md §3.1)
//! and the names of its blocks.

/// Length of q (three planar bodies).
pub const NQ: usize = 9;
/// First index of the gripper pose (x_G, y_G, θ_G): the grasp centre S and Σ_G.
pub const GRIPPER: usize = 0;
/// First index of the tool pose (x_c, y_c, θ_T): the tip-plane frame Σ_T at the tip centre c.
pub const TOOL: usize = 3;
/// First index of the object pose (x_A, y_A, θ_O): the corner A and Σ_O.
pub const OBJECT: usize = 6;

/// An unactuated body that can be touched or pushed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Body {
    Tool,
    Object,
}

impl Body {
    /// First index of the body's pose in q.
    pub fn offset(self) -> usize {
        match self {
            Self::Tool => TOOL,
            Self::Object => OBJECT,
        }
    }
}

/// The plant's configuration: three planar poses, SI units, angles CCW and unwrapped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantState {
    pub q: [f64; NQ],
}

impl PlantState {
    /// Gripper pose (x_G, y_G, θ_G) in Σ_W.
    pub fn gripper(&self) -> [f64; 3] {
        self.block(GRIPPER)
    }

    /// Tool pose (x_c, y_c, θ_T) in Σ_W.
    pub fn tool(&self) -> [f64; 3] {
        self.block(TOOL)
    }

    /// Object pose (x_A, y_A, θ_O) in Σ_W.
    pub fn object(&self) -> [f64; 3] {
        self.block(OBJECT)
    }

    /// Pose of an unactuated body.
    pub fn body(&self, body: Body) -> [f64; 3] {
        self.block(body.offset())
    }

    pub(crate) fn block(&self, offset: usize) -> [f64; 3] {
        [self.q[offset], self.q[offset + 1], self.q[offset + 2]]
    }

    pub(crate) fn set_block(&mut self, offset: usize, pose: [f64; 3]) {
        self.q[offset..offset + 3].copy_from_slice(&pose);
    }

    pub(crate) fn is_finite(&self) -> bool {
        self.q.iter().all(|v| v.is_finite())
    }
}
