//! Offset-free action on the object's weight: a box heavier or lighter than the model is
//! seen in the force the gripper needs to hold it.
//!
//! The robot's stiffness controller applies W = K(q_cmd − q_G) + F_ff to the tool (the
//! gripper is massless, MODEL.md §3.4), so the command and the encoders give the wrench
//! (F_G, M_G) at S. Quasi-statically, the moments about A of the tool and the object
//! together balance (the floor force acts at A, the contact at B is internal):
//!
//! ```text
//! m_O g ℓ_O = (p_S − p_A) × F_G + M_G − m_T g ℓ_T,   ℓ = x of the COM relative to A.
//! ```
//!
//! With the estimated object (θ̂_O, r̂_O, p̂_A) each sample gives m_O; the MPC gets the
//! median of those ratios to the nominal mass. A sample counts only while the box is lifted
//! (its far corner off the floor) and its COM is well ahead of A (ℓ_O not near 0, which would
//! amplify every error), and the median ignores the few samples a knock or push corrupts.
//!
//! A box too heavy for the model's lifting force never lifts, so it gives no such sample.
//! On the floor the balance only bounds the mass from below (the floor carries the rest), so
//! while the box stays flat, the plan wants it [`STUCK_LAG_RAD`] higher and the gripper
//! already holds what the current ratio says lifts it, the ratio grows by
//! [`FLAT_GROWTH`] per sample: an integrator that stops once the box lifts and the lifted
//! samples take over.

use crate::command::GripperCommand;
use crate::planar::{add, cross, rotate, sub};
use crate::plant::PlantConfig;
use crate::scenario::Scenario;

/// A sample counts from this θ̂_O on (the far corner is off the floor).
pub const MIN_LIFT_RAD: f64 = 0.5 * std::f64::consts::PI / 180.0;
/// ... and while the COM's lever about A is at least this fraction of |c|.
pub const MIN_LEVER_FRACTION: f64 = 0.3;
/// Samples before the ratio leaves 1.
pub const MIN_SAMPLES: usize = 10;
/// The ratio is kept within [1 / MAX_RATIO, MAX_RATIO].
pub const MAX_RATIO: f64 = 2.0;
/// A flat box this far below the plan is stuck (a 1° lag: three seconds of P0's lift).
pub const STUCK_LAG_RAD: f64 = 1.0 * std::f64::consts::PI / 180.0;
/// ... when its lower bound is at least this fraction of the current ratio.
pub const STUCK_FRACTION: f64 = 0.9;
/// Growth of the ratio per stuck sample (20 Hz: about 10 % per 2 Hz re-plan).
pub const FLAT_GROWTH: f64 = 1.005;

/// What one sample needs: the command in effect, the encoders, θ_S, the estimated object.
#[derive(Clone, Copy, Debug)]
pub struct WeightSample {
    pub command: GripperCommand,
    /// (x, y, θ) of S from the encoders.
    pub gripper_pose: [f64; 3],
    pub theta_s_rad: f64,
    pub theta_o_rad: f64,
    pub size_m: [f64; 2],
    pub pivot_m: [f64; 2],
    /// The plan's θ_O at the sample.
    pub theta_o_ref_rad: f64,
}

/// The median ratio m̂_O / m_O over the usable samples.
#[derive(Clone, Debug)]
pub struct WeightEstimator {
    stiffness: [f64; 3],
    nominal_mass_kg: f64,
    nominal_size_m: [f64; 2],
    nominal_com_m: [f64; 2],
    tool_weight_n: f64,
    gravity_mps2: f64,
    /// t − s: the tool COM from the grasp centre, in Σ_T.
    grasp_to_com_m: [f64; 2],
    tool_gamma_rad: f64,
    ratios: Vec<f64>,
    /// The stuck-box integrator's ratio, used until the lifted samples are enough.
    floor_ratio: f64,
}

impl WeightEstimator {
    /// For the nominal `scenario` and the robot's stiffness gains (the controller knows
    /// them; they are not estimated).
    pub fn new(scenario: &Scenario, plant: &PlantConfig) -> Self {
        let p = scenario.model_params();
        Self {
            stiffness: plant.stiffness,
            nominal_mass_kg: p.object_mass_kg,
            nominal_size_m: [p.object_width_m, p.object_height_m],
            nominal_com_m: p.object_com_m,
            tool_weight_n: p.tool_mass_kg * p.gravity_mps2,
            gravity_mps2: p.gravity_mps2,
            grasp_to_com_m: sub(p.tool_com_m, p.tool_grasp_m),
            tool_gamma_rad: p.tool_gamma_rad,
            ratios: Vec::new(),
            floor_ratio: 1.0,
        }
    }

    /// Adds the sample if it is usable (finite, lifted, lever long enough).
    pub fn add(&mut self, s: &WeightSample) {
        let Some(ratio) = self.sample_ratio(s) else {
            return;
        };
        if s.theta_o_rad >= MIN_LIFT_RAD {
            self.ratios.push(ratio);
            return;
        }
        let stuck = s.theta_o_ref_rad - s.theta_o_rad > STUCK_LAG_RAD
            && ratio >= STUCK_FRACTION * self.floor_ratio;
        if stuck {
            self.floor_ratio = (self.floor_ratio * FLAT_GROWTH).min(MAX_RATIO);
        }
    }

    /// The model's object mass the ratio is relative to (kg).
    pub fn nominal_mass_kg(&self) -> f64 {
        self.nominal_mass_kg
    }

    /// Usable samples so far.
    pub fn samples(&self) -> usize {
        self.ratios.len()
    }

    /// m̂_O / m_O: the stuck-box integrator's (1 unless the box was stuck) before
    /// `MIN_SAMPLES` lifted samples, then their median, within [1 / `MAX_RATIO`,
    /// `MAX_RATIO`].
    pub fn mass_ratio(&self) -> f64 {
        if self.ratios.len() < MIN_SAMPLES {
            return self.floor_ratio;
        }
        let mut v = self.ratios.clone();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2].clamp(1.0 / MAX_RATIO, MAX_RATIO)
    }

    /// The sample's moment balance as a ratio (a lower bound while the box is flat).
    fn sample_ratio(&self, s: &WeightSample) -> Option<f64> {
        let scale = [
            s.size_m[0] / self.nominal_size_m[0],
            s.size_m[1] / self.nominal_size_m[1],
        ];
        let com = [
            self.nominal_com_m[0] * scale[0],
            self.nominal_com_m[1] * scale[1],
        ];
        let lever_o = rotate(s.theta_o_rad, com)[0];
        // NaN fails the comparison too.
        let long_enough = lever_o >= MIN_LEVER_FRACTION * com[0].hypot(com[1]);
        if !long_enough {
            return None;
        }
        let [x_g, y_g, theta_g] = s.gripper_pose;
        let error = [
            s.command.pose[0] - x_g,
            s.command.pose[1] - y_g,
            crate::plant::wrap_angle(s.command.pose[2] - theta_g),
        ];
        let k = self.stiffness;
        let force = [
            k[0] * error[0] + s.command.wrench[0],
            k[1] * error[1] + s.command.wrench[1],
        ];
        let moment = k[2] * error[2] + s.command.wrench[2];
        let arm_s = sub([x_g, y_g], s.pivot_m);
        let theta_t = theta_g + s.theta_s_rad + self.tool_gamma_rad;
        let lever_t = add(arm_s, rotate(theta_t, self.grasp_to_com_m))[0];
        let held = cross(arm_s, force) + moment - self.tool_weight_n * lever_t;
        let ratio = held / (self.gravity_mps2 * self.nominal_mass_kg * lever_o);
        ratio.is_finite().then_some(ratio)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::{static_knot, TH_G, TH_O, TH_T, U_X, U_Y};

    /// A statically balanced P0 knot with a box `factor` times the nominal mass, held by the
    /// stiffness controller with its whole force from the spring (no feed-forward).
    fn sample(factor: f64, theta_o_rad: f64) -> WeightSample {
        let s = Scenario::p0();
        let mut heavy = s.model_params();
        heavy.object_mass_kg *= factor;
        let delta = 125f64.to_radians();
        let z = static_knot(&heavy, theta_o_rad, theta_o_rad + delta).unwrap();
        let size = [s.object.width_m, s.object.height_m];
        let b = add(s.object.pivot_m, rotate(z[TH_O], size));
        let p_s = add(b, rotate(z[TH_T], s.tool.grasp_m));
        let f = rotate(z[TH_G], [z[U_X], z[U_Y]]);
        let k = PlantConfig::default().stiffness;
        WeightSample {
            command: GripperCommand {
                pose: [p_s[0] + f[0] / k[0], p_s[1] + f[1] / k[1], z[TH_G]],
                wrench: [0.0; 3],
            },
            gripper_pose: [p_s[0], p_s[1], z[TH_G]],
            theta_s_rad: 0.0,
            theta_o_rad: z[TH_O],
            size_m: size,
            pivot_m: s.object.pivot_m,
            theta_o_ref_rad: z[TH_O],
        }
    }

    #[test]
    fn a_heavier_box_is_read_from_the_stiffness_force() {
        for factor in [0.7, 1.0, 1.3] {
            let mut w = WeightEstimator::new(&Scenario::p0(), &PlantConfig::default());
            for k in 0..MIN_SAMPLES {
                assert_eq!(w.mass_ratio(), 1.0, "too few samples");
                w.add(&sample(factor, (3.0 + k as f64).to_radians()));
            }
            assert_eq!(w.samples(), MIN_SAMPLES);
            assert!(
                (w.mass_ratio() - factor).abs() < 1e-9,
                "{factor}: {}",
                w.mass_ratio()
            );
        }
    }

    #[test]
    fn flat_or_balanced_boxes_and_bad_readings_are_not_used() {
        let mut w = WeightEstimator::new(&Scenario::p0(), &PlantConfig::default());
        w.add(&sample(1.2, 0.3f64.to_radians()));
        // P0's COM is above A at 33.7°: 25° leaves too short a lever.
        w.add(&sample(1.2, 25f64.to_radians()));
        let mut nan = sample(1.2, 10f64.to_radians());
        nan.gripper_pose[0] = f64::NAN;
        w.add(&nan);
        assert_eq!(w.samples(), 0);
        for _ in 0..MIN_SAMPLES {
            let mut wild = sample(1.0, 10f64.to_radians());
            wild.command.pose[1] += 1.0;
            w.add(&wild);
        }
        assert_eq!(w.mass_ratio(), MAX_RATIO);
    }

    #[test]
    fn a_box_that_stays_flat_below_the_plan_grows_the_ratio_until_it_lifts() {
        let flat = |factor: f64, lag_deg: f64| {
            let mut s = sample(factor, 0.2f64.to_radians());
            s.theta_o_ref_rad = s.theta_o_rad + lag_deg.to_radians();
            s
        };
        let mut w = WeightEstimator::new(&Scenario::p0(), &PlantConfig::default());
        // On plan, or holding well below the model's lifting moment: no growth.
        for _ in 0..50 {
            w.add(&flat(1.0, 0.5));
            w.add(&flat(0.5, 3.0));
        }
        assert_eq!(w.mass_ratio(), 1.0);
        // Holding what lifts the model's box, still flat and 3° behind: it grows.
        for _ in 0..20 {
            w.add(&flat(1.0, 3.0));
        }
        assert!((w.mass_ratio() - FLAT_GROWTH.powi(20)).abs() < 1e-12);
        assert_eq!(w.samples(), 0, "flat samples only bound the mass");
        for _ in 0..10_000 {
            w.add(&flat(1.0, 3.0));
        }
        // It grows only while the gripper holds what the ratio says lifts the box.
        let r = w.mass_ratio();
        assert!(
            r > 1.0 / STUCK_FRACTION && r <= FLAT_GROWTH / STUCK_FRACTION,
            "{r}"
        );
        // Once lifted, the measured ratio replaces the integrator's.
        for k in 0..MIN_SAMPLES {
            w.add(&sample(1.3, (3.0 + k as f64).to_radians()));
        }
        assert!((w.mass_ratio() - 1.3).abs() < 1e-9);
    }
}
