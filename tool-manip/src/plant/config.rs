//! Plant settings (MODEL.md §3.7) and the range checks of everything the plant reads.

use crate::params::GRAVITY_MPS2;
use crate::scenario::Scenario;

use super::error::PlantError;

/// Numerical and hardware parameters of the plant that are not part of the scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct PlantConfig {
    /// h: duration of one step (s).
    pub step_s: f64,
    /// K = (k_x, k_y, k_θ) of the stiffness controller (N/m, N/m, N·m/rad).
    pub stiffness: [f64; 3],
    /// ε: scale of the quasi-dynamic regularisation ε M_u / h² of the tool and the object (1 =
    /// true inertia). Must be > 0: it is what makes a free body's step unique.
    pub epsilon: f64,
    /// Contact candidates are kept while their gap is below this (m).
    pub contact_tolerance_m: f64,
    /// μ_C: pad–tool friction.
    pub grasp_mu: f64,
    /// F_N: grip force per finger (N).
    pub grip_force_n: f64,
    /// r̄: mean distance from the pad centre for uniform pressure (m); m_max = 2 μ_C F_N r̄.
    pub pad_mean_radius_m: f64,
    /// Safeguard on |Δx|, |Δy|, |Δθ| of every body per step (m, m, rad).
    pub max_step: [f64; 3],
    /// A contact (or the grasp) whose relative tangential displacement over one step exceeds
    /// this is reported as slipping (m). For the grasp angle the displacement is |Δθ_S| r̄.
    pub slip_tolerance_m: f64,
    /// g (m/s²).
    pub gravity_mps2: f64,
}

impl Default for PlantConfig {
    /// MODEL.md §3.7: h = 0.05 s, K = (300, 300, 50), ε = 1, 4 mm, μ_C = 0.5, F_N = 15 N,
    /// r̄ = 5.94 mm, |Δq| ≤ (1 cm, 1 cm, 0.2 rad).
    fn default() -> Self {
        Self {
            step_s: 0.05,
            stiffness: [300.0, 300.0, 50.0],
            epsilon: 1.0,
            contact_tolerance_m: 0.004,
            grasp_mu: 0.5,
            grip_force_n: 15.0,
            pad_mean_radius_m: 0.00594,
            max_step: [0.01, 0.01, 0.2],
            // 0.2 µm/s at h = 0.05 s: far above the interior-point noise (~1e-11 m), far below
            // the task's ~1 mm/s.
            slip_tolerance_m: 1e-8,
            gravity_mps2: GRAVITY_MPS2,
        }
    }
}

impl PlantConfig {
    /// Checks every field; the error names it.
    pub fn validate(&self) -> Result<(), PlantError> {
        let positive = [
            ("step_s", self.step_s),
            ("stiffness[0]", self.stiffness[0]),
            ("stiffness[1]", self.stiffness[1]),
            ("stiffness[2]", self.stiffness[2]),
            ("epsilon", self.epsilon),
            ("contact_tolerance_m", self.contact_tolerance_m),
            ("grasp_mu", self.grasp_mu),
            ("grip_force_n", self.grip_force_n),
            ("pad_mean_radius_m", self.pad_mean_radius_m),
            ("max_step[0]", self.max_step[0]),
            ("max_step[1]", self.max_step[1]),
            ("max_step[2]", self.max_step[2]),
            ("slip_tolerance_m", self.slip_tolerance_m),
        ];
        positive
            .into_iter()
            .try_for_each(|(field, value)| require_positive(field, value, PlantError::config))?;
        if !(self.gravity_mps2 >= 0.0 && self.gravity_mps2.is_finite()) {
            let reason = format!("must be finite and ≥ 0, got {}", self.gravity_mps2);
            return Err(PlantError::config("gravity_mps2", reason));
        }
        Ok(())
    }
}

/// `value` must be finite and > 0 (NaN fails).
fn require_positive(
    field: &'static str,
    value: f64,
    error: fn(&'static str, String) -> PlantError,
) -> Result<(), PlantError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(error(field, format!("must be finite and > 0, got {value}")))
    }
}

/// Checks the scenario values the plant uses (not the planner's task and bounds, which do
/// not concern it). Tool-shape errors are reported when the polygon is built.
pub(crate) fn validate_scenario(s: &Scenario) -> Result<(), PlantError> {
    let (o, t) = (&s.object, &s.tool);
    let positive = [
        ("object.width_m", o.width_m),
        ("object.height_m", o.height_m),
        ("object.mass_kg", o.mass_kg),
        ("tool.mass_kg", t.mass_kg),
        ("tool.tip_width_m", t.tip_width_m),
        ("tool.length_m", t.length_m),
    ];
    positive
        .into_iter()
        .try_for_each(|(field, value)| require_positive(field, value, PlantError::scenario))?;
    let finite = [
        ("object.com_m", o.com_m[0]),
        ("object.com_m", o.com_m[1]),
        ("object.pivot_m", o.pivot_m[0]),
        ("object.pivot_m", o.pivot_m[1]),
        ("tool.grasp_m", t.grasp_m[0]),
        ("tool.grasp_m", t.grasp_m[1]),
        ("tool.com_m", t.com_m[0]),
        ("tool.com_m", t.com_m[1]),
        ("tool.gamma_rad", t.gamma_rad),
    ];
    if let Some((field, value)) = finite.into_iter().find(|(_, v)| !v.is_finite()) {
        return Err(PlantError::scenario(
            field,
            format!("must be finite, got {value}"),
        ));
    }
    for (field, mu) in [("floor.mu", s.floor.mu), ("tool.mu", t.mu)] {
        if !(mu >= 0.0 && mu.is_finite()) {
            return Err(PlantError::scenario(
                field,
                format!("must be finite and ≥ 0, got {mu}"),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_errors_name_the_field() {
        PlantConfig::default().validate().unwrap();
        let bad = PlantConfig {
            epsilon: 0.0,
            ..PlantConfig::default()
        };
        assert!(matches!(
            bad.validate(),
            Err(PlantError::InvalidConfig {
                field: "epsilon",
                ..
            })
        ));
        let bad = PlantConfig {
            max_step: [0.01, f64::NAN, 0.2],
            ..PlantConfig::default()
        };
        assert!(matches!(
            bad.validate(),
            Err(PlantError::InvalidConfig {
                field: "max_step[1]",
                ..
            })
        ));
    }

    #[test]
    fn scenario_checks_name_the_key() {
        let mut s = Scenario::p0();
        validate_scenario(&s).unwrap();
        s.floor.mu = -0.1;
        assert!(matches!(
            validate_scenario(&s),
            Err(PlantError::InvalidScenario {
                field: "floor.mu",
                ..
            })
        ));
    }
}
