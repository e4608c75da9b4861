//! Injectable sensor faults: i.i.d. dropouts, dropout bursts, spikes, NaN
//! samples, a stuck interval and extra delay.

use super::{check, SensorConfigError};
use crate::rng::Rng;

#[derive(Clone, Debug, PartialEq)]
pub struct FaultConfig {
    /// Probability that a sample is missing.
    pub dropout_probability: f64,
    /// Probability per sample that a burst of missing samples starts.
    pub burst_probability: f64,
    pub burst_duration_s: f64,
    /// Probability of a spike, and its size (added, random sign).
    pub spike_probability: f64,
    pub spike_magnitude: f64,
    /// Probability that a sample arrives as NaN.
    pub nan_probability: f64,
    /// The sensor repeats its last value during [start, start + duration).
    pub stuck_interval_s: Option<(f64, f64)>,
    /// Latency added to the sensor's own.
    pub extra_delay_s: f64,
}

impl Default for FaultConfig {
    /// No faults.
    fn default() -> Self {
        Self {
            dropout_probability: 0.0,
            burst_probability: 0.0,
            burst_duration_s: 0.0,
            spike_probability: 0.0,
            spike_magnitude: 0.0,
            nan_probability: 0.0,
            stuck_interval_s: None,
            extra_delay_s: 0.0,
        }
    }
}

impl FaultConfig {
    pub fn validate(&self) -> Result<(), SensorConfigError> {
        for (field, p) in [
            ("faults.dropout_probability", self.dropout_probability),
            ("faults.burst_probability", self.burst_probability),
            ("faults.spike_probability", self.spike_probability),
            ("faults.nan_probability", self.nan_probability),
        ] {
            check(
                field,
                p,
                (0.0..=1.0).contains(&p),
                "a probability in [0, 1]",
            )?;
        }
        check(
            "faults.burst_duration_s",
            self.burst_duration_s,
            self.burst_duration_s >= 0.0,
            "≥ 0",
        )?;
        check(
            "faults.spike_magnitude",
            self.spike_magnitude,
            true,
            "finite",
        )?;
        check(
            "faults.extra_delay_s",
            self.extra_delay_s,
            self.extra_delay_s >= 0.0,
            "≥ 0",
        )?;
        if let Some((start, duration)) = self.stuck_interval_s {
            check(
                "faults.stuck_interval_s",
                start,
                duration >= 0.0 && duration.is_finite(),
                "a finite interval",
            )?;
        }
        Ok(())
    }
}

/// What happens to one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SampleFault {
    None,
    Missing,
    Nan,
    /// Add this offset.
    Spike(f64),
    /// Repeat the previous delivered value.
    Stuck,
}

#[derive(Clone, Debug)]
pub struct FaultModel {
    config: FaultConfig,
    rng: Rng,
    burst_until_s: f64,
}

impl FaultModel {
    pub fn new(config: FaultConfig, seed: u64) -> Result<Self, SensorConfigError> {
        config.validate()?;
        Ok(Self {
            config,
            rng: Rng::new(seed),
            burst_until_s: f64::NEG_INFINITY,
        })
    }

    pub fn extra_delay_s(&self) -> f64 {
        self.config.extra_delay_s
    }

    /// Draws the fault of the sample taken at `time_s`. Every draw is made
    /// whatever the outcome, so the noise stream does not depend on faults.
    pub fn draw(&mut self, time_s: f64) -> SampleFault {
        let c = &self.config;
        let (dropout, burst, spike, nan) = (
            self.rng.chance(c.dropout_probability),
            self.rng.chance(c.burst_probability),
            self.rng.chance(c.spike_probability),
            self.rng.chance(c.nan_probability),
        );
        let sign = if self.rng.chance(0.5) { 1.0 } else { -1.0 };
        if burst {
            self.burst_until_s = time_s + c.burst_duration_s;
        }
        let stuck = c
            .stuck_interval_s
            .is_some_and(|(s, d)| time_s >= s && time_s < s + d);
        if dropout || time_s < self.burst_until_s {
            SampleFault::Missing
        } else if nan {
            SampleFault::Nan
        } else if stuck {
            SampleFault::Stuck
        } else if spike {
            SampleFault::Spike(sign * c.spike_magnitude)
        } else {
            SampleFault::None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dropout_rate_and_bursts() {
        let config = FaultConfig {
            dropout_probability: 0.2,
            ..FaultConfig::default()
        };
        let mut m = FaultModel::new(config, 3).unwrap();
        let missing = (0..10_000)
            .filter(|&k| m.draw(k as f64 / 30.0) == SampleFault::Missing)
            .count();
        assert!((1800..2200).contains(&missing), "{missing}");
        let bursts = FaultConfig {
            burst_probability: 1.0,
            burst_duration_s: 10.0,
            ..FaultConfig::default()
        };
        let mut m = FaultModel::new(bursts, 3).unwrap();
        assert_eq!(m.draw(0.0), SampleFault::Missing);
        assert_eq!(m.draw(5.0), SampleFault::Missing);
    }

    #[test]
    fn invalid_probability_names_its_field() {
        let bad = FaultConfig {
            nan_probability: 1.5,
            ..FaultConfig::default()
        };
        assert_eq!(
            FaultModel::new(bad, 0).unwrap_err().field,
            "faults.nan_probability"
        );
    }
}
