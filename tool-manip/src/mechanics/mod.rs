//! Per-knot mechanics of the quasi-static tool-manipulation model (MODEL.md §2.4-2.10, App. B).
//!
//! One knot has [`NV`] = 9 variables and [`NR`] = 14 rows:
//! * [`rows`]: the one declaration of the rows E1-E7, I1-I6, G1 (name, bound, Jacobian and
//!   Hessian entries), from which the patterns, names, bounds and value positions derive;
//! * [`knot`]: their values with hand-coded sparse Jacobian and Hessian, for the NLP;
//! * [`geometry`]: an independent world-frame force/moment balance, for checking solutions;
//! * [`statics`]: the exact static solve of a knot from its two DOF (θ_O, θ_T);
//! * [`checks`]: named physical violations and the planner's start/goal feasibility screens.

pub mod chain;
pub mod checks;
pub mod geometry;
pub mod knot;
pub mod rows;
pub mod statics;

#[cfg(test)]
pub(crate) mod testing;

pub use checks::{
    goal_screen, knot_violations, start_screen, Condition, DeltaWindow, KnotLimits, Violation,
};
pub use geometry::{
    balance_residuals, knot_points, BalanceResiduals, KnotPoints, PAD_LENGTH_M, REFERENCE_POINTS_M,
};
pub use knot::{KnotModel, KnotTrig};
pub use rows::{
    RowBound, RowDecl, COST_HESSIAN, HESSIAN_STRUCTURE, NNZ_HESS, NNZ_JAC_MAX, NR, ROWS, ROW_E1,
    ROW_E2, ROW_E3, ROW_E4, ROW_E5, ROW_E6, ROW_E7, ROW_G1, ROW_I1, ROW_I2, ROW_I3, ROW_I4, ROW_I5,
    ROW_I6, ROW_NAMES,
};
pub use statics::{static_knot, StaticsError};

/// Variables per knot.
pub const NV: usize = 9;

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
