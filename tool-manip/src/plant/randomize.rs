//! Per-trial parameter randomisation (MODEL.md §3.6 D1): μ_A, μ_B, m_O, m_T and F_N each scaled
//! by an independent uniform factor in [0.9, 1.1]. The plant itself is deterministic; this is
//! the caller's tool, deterministic per seed.

use crate::rng::Rng;
use crate::scenario::Scenario;

use super::config::PlantConfig;

/// Relative half-width of the randomisation (±10 %).
pub const RANDOMIZATION_FRACTION: f64 = 0.1;

/// A randomised trial: the scaled scenario and the grip-force factor (F_N is a plant setting,
/// not a scenario key).
#[derive(Clone, Debug, PartialEq)]
pub struct Randomized {
    pub scenario: Scenario,
    /// Factor on [`PlantConfig::grip_force_n`].
    pub grip_force_factor: f64,
}

impl Randomized {
    /// `base` with F_N scaled by the trial's factor.
    pub fn config(&self, base: &PlantConfig) -> PlantConfig {
        PlantConfig {
            grip_force_n: base.grip_force_n * self.grip_force_factor,
            ..base.clone()
        }
    }
}

/// Why the plant randomised from `seed` is refused: ±10 % took a value at the edge of its
/// range (floor.mu = 2 → 2.016) out of it; `error` names the key.
pub fn out_of_range_message(seed: u64, error: &dyn std::fmt::Display) -> String {
    format!(
        "the plant randomised from seed {seed} (μ_A, μ_B, m_O, m_T and the grip force ±10 %) \
         is out of range: {error}; keep the scenario's value 10 % inside its range"
    )
}

/// Scales μ_A, μ_B, m_O, m_T (and draws the F_N factor), in that fixed order, by factors
/// uniform in [0.9, 1.1] from the project's generator seeded with `seed`.
pub fn randomized(s: &Scenario, seed: u64) -> Randomized {
    let mut rng = Rng::new(seed);
    let mut factor = || 1.0 + RANDOMIZATION_FRACTION * (2.0 * rng.unit() - 1.0);
    let mut scenario = s.clone();
    scenario.floor.mu *= factor();
    scenario.tool.mu *= factor();
    scenario.object.mass_kg *= factor();
    scenario.tool.mass_kg *= factor();
    let grip_force_factor = factor();
    Randomized {
        scenario,
        grip_force_factor,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deterministic_per_seed_and_within_ten_percent() {
        let base = Scenario::p0();
        let a = randomized(&base, 7);
        assert_eq!(a, randomized(&base, 7));
        assert_ne!(a, randomized(&base, 8));
        let mut seen_low = false;
        let mut seen_high = false;
        for seed in 0..200 {
            let r = randomized(&base, seed);
            let factors = [
                r.scenario.floor.mu / base.floor.mu,
                r.scenario.tool.mu / base.tool.mu,
                r.scenario.object.mass_kg / base.object.mass_kg,
                r.scenario.tool.mass_kg / base.tool.mass_kg,
                r.grip_force_factor,
            ];
            for f in factors {
                assert!((0.9..=1.1).contains(&f), "seed {seed}: {f}");
                seen_low |= f < 0.92;
                seen_high |= f > 1.08;
            }
            // Nothing else changes.
            assert_eq!(r.scenario.object.width_m, base.object.width_m);
            assert_eq!(r.scenario.tool.grasp_m, base.tool.grasp_m);
        }
        assert!(seen_low && seen_high, "the factors cover the range");
        let config = a.config(&PlantConfig::default());
        assert_eq!(config.grip_force_n, 15.0 * a.grip_force_factor);
    }
}
