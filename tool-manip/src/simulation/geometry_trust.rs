//! How far the closed loop's MPC trusts the estimated box size and pivot. Early in a
//! trial the arc is too short to pin them (σ of p̂_A,x ≈ 2 cm, the prior's), and a 2σ
//! estimate planned with as if exact pushes B off its true circle, so the box does not
//! lift and the arc stays short. Until the estimator has pinned the pivot, the MPC plans
//! with the scenario's geometry, blending over to the estimate as its σ falls.

use crate::estimator::Estimate;
use crate::scenario::ObjectSection;

/// [σ_hi, σ_lo] of p̂_A,x (m): the scenario's geometry at or above σ_hi, the estimate at
/// or below σ_lo, linear in σ between.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeometryTrust {
    pub nominal_above_std_m: f64,
    pub estimate_below_std_m: f64,
}

impl GeometryTrust {
    /// The recommended closed loop's: 10 mm and 4 mm, which P0 reaches after about 3° of
    /// rotation (the prior alone gives 19 mm).
    pub const RECOMMENDED: Self = Self {
        nominal_above_std_m: 0.010,
        estimate_below_std_m: 0.004,
    };

    /// Both finite, > 0, and σ_hi > σ_lo; the error names the bad field.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        let (hi, lo) = (self.nominal_above_std_m, self.estimate_below_std_m);
        if !(lo.is_finite() && lo > 0.0) {
            return Err((
                "geometry_trust.estimate_below_std_m",
                format!("{lo} m must be > 0"),
            ));
        }
        if !(hi.is_finite() && hi > lo) {
            return Err((
                "geometry_trust.nominal_above_std_m",
                format!("{hi} m must be finite and > estimate_below_std_m = {lo} m"),
            ));
        }
        Ok(())
    }

    /// The weight of the estimate, in [0, 1], for a p̂_A,x with σ `pivot_std_m` (0 for NaN).
    pub fn weight(&self, pivot_std_m: f64) -> f64 {
        let (hi, lo) = (self.nominal_above_std_m, self.estimate_below_std_m);
        let w = (hi - pivot_std_m) / (hi - lo);
        if w.is_nan() {
            0.0
        } else {
            w.clamp(0.0, 1.0)
        }
    }

    /// (size, pivot) for the MPC: the scenario's `object` blended with `estimate`'s by
    /// [`Self::weight`].
    pub fn geometry(&self, o: &ObjectSection, estimate: &Estimate) -> ([f64; 2], [f64; 2]) {
        let w = self.weight(estimate.pivot_x_std_m);
        let blend = |nominal: f64, estimated: f64| nominal + w * (estimated - nominal);
        (
            [
                blend(o.width_m, estimate.size_m[0]),
                blend(o.height_m, estimate.size_m[1]),
            ],
            [
                blend(o.pivot_m[0], estimate.pivot_m[0]),
                blend(o.pivot_m[1], estimate.pivot_m[1]),
            ],
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_weight_goes_from_the_scenario_to_the_estimate() {
        let t = GeometryTrust::RECOMMENDED;
        assert_eq!(t.weight(0.02), 0.0);
        assert_eq!(t.weight(0.010), 0.0);
        assert!((t.weight(0.007) - 0.5).abs() < 1e-12);
        assert_eq!(t.weight(0.004), 1.0);
        assert_eq!(t.weight(0.0), 1.0);
        assert_eq!(t.weight(f64::NAN), 0.0);
        assert_eq!(t.weight(f64::INFINITY), 0.0);
    }

    #[test]
    fn bad_thresholds_are_named() {
        let bad = GeometryTrust {
            nominal_above_std_m: 0.004,
            estimate_below_std_m: 0.004,
        };
        assert_eq!(
            bad.validate().unwrap_err().0,
            "geometry_trust.nominal_above_std_m"
        );
        let bad = GeometryTrust {
            estimate_below_std_m: f64::NAN,
            ..GeometryTrust::RECOMMENDED
        };
        assert_eq!(
            bad.validate().unwrap_err().0,
            "geometry_trust.estimate_below_std_m"
        );
        assert!(GeometryTrust::RECOMMENDED.validate().is_ok());
    }
}
