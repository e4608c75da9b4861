//! Per-knot mechanics of the quasi-static tool-manipulation model (MODEL.md §2.4-2.10, App. B).
//!
//! One knot has [`NV`] = 9 variables and [`NR`] = 14 rows:
//! * [`knot`]: the rows E1-E7, I1-I6, G1 with hand-coded sparse Jacobian and Hessian, for the NLP;
//! * [`geometry`]: an independent world-frame force/moment balance, for checking solutions;
//! * [`statics`]: the exact static solve of a knot from its two DOF (θ_O, θ_T);
//! * [`checks`]: named physical violations and the planner's start/goal feasibility screens.

pub mod chain;
pub mod checks;
pub mod geometry;
pub mod knot;
pub mod statics;

#[cfg(test)]
pub(crate) mod testing;

pub use checks::{
    goal_screen, knot_violations, start_screen, Condition, DeltaWindow, KnotLimits, Violation,
};
pub use geometry::{
    balance_residuals, knot_points, BalanceResiduals, KnotPoints, PAD_LENGTH_M, REFERENCE_POINTS_M,
};
pub use knot::{KnotModel, HESSIAN_STRUCTURE, NNZ_HESS, NNZ_JAC_MAX};
pub use statics::{static_knot, StaticsError};

/// Variables per knot.
pub const NV: usize = 9;
/// Rows per knot.
pub const NR: usize = 14;

// Variable order within a knot (MODEL.md §2.4).
/// θ_O: object angle (rad).
pub const TH_O: usize = 0;
/// θ_T: tool contact-frame angle (rad).
pub const TH_T: usize = 1;
/// θ_G: gripper angle (rad).
pub const TH_G: usize = 2;
/// f_Ax: floor force on the object at A, world x (N).
pub const F_AX: usize = 3;
/// f_Ay: floor force on the object at A, world y (N).
pub const F_AY: usize = 4;
/// f_t: tool force on the object at B, along x_T (N).
pub const F_T: usize = 5;
/// f_n: tool force on the object at B, along y_T (N).
pub const F_N: usize = 6;
/// u_x: gripper force on the tool, along x_G (N).
pub const U_X: usize = 7;
/// u_y: gripper force on the tool, along y_G (N).
pub const U_Y: usize = 8;

/// Short variable names, indexed by the constants above.
pub const VAR_NAMES: [&str; NV] = [
    "theta_o", "theta_t", "theta_g", "f_ax", "f_ay", "f_t", "f_n", "u_x", "u_y",
];

// Row order within a knot: equalities, then one-sided inequalities (≤ 0), then the ranged G1.
pub const ROW_E1: usize = 0;
pub const ROW_E2: usize = 1;
pub const ROW_E3: usize = 2;
pub const ROW_E4: usize = 3;
pub const ROW_E5: usize = 4;
/// E6 is an equality, or a ranged row with the bounded grasp moment (MODEL.md §2.13).
pub const ROW_E6: usize = 5;
pub const ROW_E7: usize = 6;
pub const ROW_I1: usize = 7;
pub const ROW_I2: usize = 8;
pub const ROW_I3: usize = 9;
pub const ROW_I4: usize = 10;
pub const ROW_I5: usize = 11;
pub const ROW_I6: usize = 12;
pub const ROW_G1: usize = 13;

/// Human-readable row names for diagnostics, indexed by the `ROW_*` constants.
pub const ROW_NAMES: [&str; NR] = [
    "E1 object force x",
    "E2 object force y",
    "E3 object moment about A",
    "E4 tool force x",
    "E5 tool force y",
    "E6 tool moment about S",
    "E7 grasp coupling",
    "I1 floor friction +x at A",
    "I2 floor friction -x at A",
    "I3 tool friction +x_T at B",
    "I4 tool friction -x_T at B",
    "I5 vertex cone +x_V at B",
    "I6 vertex cone -x_V at B",
    "G1 supporting-line angle delta",
];
