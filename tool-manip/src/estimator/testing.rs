//! Test support: deterministic noise and synthetic pivoting histories consistent with
//! MODEL.md §2.3 (p_S = p_B + R(θ_T) s, θ_T = θ_G + θ_S + γ_T).

use super::{Estimate, Measurement, TactileEstimator, ToolKinematics};
use crate::planar::{add, rotate};

pub use crate::rng::Rng;

/// Sensor noise σ's (MODEL.md §3.5 for [`Noise::model`]).
#[derive(Clone, Copy, Debug)]
pub struct Noise {
    pub p_s_m: f64,
    pub theta_g_rad: f64,
    pub theta_s_rad: f64,
}

impl Noise {
    pub const NONE: Self = Self {
        p_s_m: 0.0,
        theta_g_rad: 0.0,
        theta_s_rad: 0.0,
    };

    /// Encoders σ_p = 0.1 mm, σ_θ = 0.05°; GelSlim σ_S = 0.2°.
    pub fn model() -> Self {
        Self {
            p_s_m: 0.1e-3,
            theta_g_rad: 0.05_f64.to_radians(),
            theta_s_rad: 0.2_f64.to_radians(),
        }
    }
}

/// Tool T1 (MODEL.md §2.2).
pub const T1: ToolKinematics = ToolKinematics {
    grasp_m: [0.0, -0.20],
    gamma_rad: 0.0,
};

/// Tool T2 (MODEL.md §3.8): chisel with a 10° bevel, s = 0.20 (−sin β, −cos β), γ_T = β.
pub const T2: ToolKinematics = ToolKinematics {
    grasp_m: [-0.034_729_635_533_386_07, -0.196_961_550_602_441_6],
    gamma_rad: 0.174_532_925_199_432_95,
};

/// P0 box.
pub const SIZE_M: [f64; 2] = [0.10, 0.15];
/// Samples in a run: 200 s at 2 Hz.
pub const RUN_SAMPLES: usize = 400;
pub const PERIOD_S: f64 = 0.5;

/// One synthetic sample and the truth behind it.
#[derive(Clone, Copy, Debug)]
pub struct Truth {
    pub measurement: Measurement,
    pub theta_o_rad: f64,
}

/// θ_O ramps 0 → 1 rad over `RUN_SAMPLES`, the tool swings δ = θ_T − θ_O from 100° to
/// 165° (the shape of the P0 plan) and the grasp drifts θ_S = 3° ± 1°. `pivot_x_m(k)` moves A.
pub fn history(
    tool: &ToolKinematics,
    noise: Noise,
    rng: &mut Rng,
    pivot_x_m: impl Fn(usize) -> f64,
) -> Vec<Truth> {
    (0..RUN_SAMPLES)
        .map(|k| {
            let time_s = k as f64 * PERIOD_S;
            let theta_o = k as f64 / (RUN_SAMPLES - 1) as f64;
            let theta_t = theta_o + (100.0 + 65.0 * theta_o).to_radians();
            let theta_s = (3.0 + (time_s / 20.0).sin()).to_radians();
            let p_b = add([pivot_x_m(k), 0.0], rotate(theta_o, SIZE_M));
            let p_s = add(p_b, rotate(theta_t, tool.grasp_m));
            let measurement = Measurement {
                time_s,
                p_s_m: [
                    p_s[0] + noise.p_s_m * rng.normal(),
                    p_s[1] + noise.p_s_m * rng.normal(),
                ],
                theta_g_rad: theta_t - theta_s - tool.gamma_rad + noise.theta_g_rad * rng.normal(),
                theta_s_rad: theta_s + noise.theta_s_rad * rng.normal(),
            };
            Truth {
                measurement,
                theta_o_rad: theta_o,
            }
        })
        .collect()
}

/// Feeds a history; the estimate after every sample (samples that were skipped before the
/// first estimate are left out).
pub fn run(
    estimator: &mut TactileEstimator,
    history: &[Truth],
    tool: &ToolKinematics,
) -> Vec<Estimate> {
    history
        .iter()
        .filter_map(|t| estimator.push(&t.measurement, tool).ok().cloned())
        .collect()
}
