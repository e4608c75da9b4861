//! GelSlim in-grasp rotation θ_S: the true relative rotation of the tool in
//! the grasp, read with latency, noise and 0.05° quantisation at 30 Hz,
//! optionally plus the gel's elastic twist m/k_gel (MODEL.md §3.5).

use super::{check, FaultModel, SampleClock, SampleFault, SensorConfigError, SignalHistory};
use crate::rng::Rng;

#[derive(Clone, Debug, PartialEq)]
pub struct TactileConfig {
    pub rate_hz: f64,
    pub latency_s: f64,
    pub std_rad: f64,
    pub quantum_rad: f64,
    /// Torsional stiffness of the gel; `None` = rigid gel (no elastic term).
    pub gel_stiffness_nm_per_rad: Option<f64>,
}

impl Default for TactileConfig {
    fn default() -> Self {
        Self {
            rate_hz: 30.0,
            latency_s: 0.033,
            std_rad: 0.2f64.to_radians(),
            quantum_rad: 0.05f64.to_radians(),
            gel_stiffness_nm_per_rad: None,
        }
    }
}

impl TactileConfig {
    pub fn validate(&self) -> Result<(), SensorConfigError> {
        check("tactile.rate_hz", self.rate_hz, self.rate_hz > 0.0, "> 0")?;
        check(
            "tactile.latency_s",
            self.latency_s,
            self.latency_s >= 0.0,
            "≥ 0",
        )?;
        check("tactile.std_rad", self.std_rad, self.std_rad >= 0.0, "≥ 0")?;
        check(
            "tactile.quantum_rad",
            self.quantum_rad,
            self.quantum_rad >= 0.0,
            "≥ 0",
        )?;
        if let Some(k) = self.gel_stiffness_nm_per_rad {
            check("tactile.gel_stiffness_nm_per_rad", k, k > 0.0, "> 0")?;
        }
        Ok(())
    }
}

/// One reading: θ_S relative to the imprint at t = 0; NaN for a NaN fault.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TactileSample {
    /// When the reading becomes available (capture time + latency).
    pub time_s: f64,
    pub theta_s_rad: f64,
}

pub struct TactileSensor {
    config: TactileConfig,
    clock: SampleClock,
    /// (true θ_S, grasp moment) over time.
    truth: SignalHistory<2>,
    noise: Rng,
    faults: FaultModel,
    last: Option<f64>,
}

impl TactileSensor {
    pub fn new(
        config: TactileConfig,
        faults: FaultModel,
        seed: u64,
    ) -> Result<Self, SensorConfigError> {
        config.validate()?;
        let keep_s = 1.0 + config.latency_s + faults.extra_delay_s();
        Ok(Self {
            clock: SampleClock::new(config.rate_hz),
            config,
            truth: SignalHistory::new(keep_s),
            noise: Rng::new(seed),
            faults,
            last: None,
        })
    }

    /// Records the true θ_S and grasp moment at the plant's time and returns
    /// the readings that have become available by then.
    pub fn observe(
        &mut self,
        time_s: f64,
        true_theta_s_rad: f64,
        grasp_moment_nm: f64,
    ) -> Vec<TactileSample> {
        self.truth
            .record(time_s, [true_theta_s_rad, grasp_moment_nm]);
        let delay = self.config.latency_s + self.faults.extra_delay_s();
        let mut out = Vec::new();
        for capture in self.clock.due(time_s - delay) {
            let Some(reading) = self.reading(capture) else {
                continue;
            };
            out.push(TactileSample {
                time_s: capture + delay,
                theta_s_rad: reading,
            });
        }
        out
    }

    /// The reading available at `time_s` of a grasp that has been at rest (θ_S, moment)
    /// for at least the latency: captured at `time_s` − latency, so none is waited for.
    /// Once, before the first [`observe`](Self::observe), so a trial's first estimate can
    /// be taken before the first command moves anything.
    pub fn observe_at_rest(
        &mut self,
        time_s: f64,
        true_theta_s_rad: f64,
        grasp_moment_nm: f64,
    ) -> Option<TactileSample> {
        let delay = self.config.latency_s + self.faults.extra_delay_s();
        let capture = time_s - delay;
        self.truth
            .record(capture, [true_theta_s_rad, grasp_moment_nm]);
        self.truth
            .record(time_s, [true_theta_s_rad, grasp_moment_nm]);
        let reading = self.reading(capture)?;
        Some(TactileSample {
            time_s,
            theta_s_rad: reading,
        })
    }

    fn reading(&mut self, capture_s: f64) -> Option<f64> {
        let [theta, moment] = self.truth.at(capture_s)?;
        let elastic = self
            .config
            .gel_stiffness_nm_per_rad
            .map_or(0.0, |k| moment / k);
        let noisy = quantise(
            theta + elastic + self.noise.gaussian(self.config.std_rad),
            self.config.quantum_rad,
        );
        let delivered = match self.faults.draw(capture_s) {
            SampleFault::Missing => return None,
            SampleFault::Nan => f64::NAN,
            SampleFault::Stuck => self.last.unwrap_or(noisy),
            SampleFault::Spike(d) => noisy + d,
            SampleFault::None => noisy,
        };
        self.last = Some(delivered);
        Some(delivered)
    }
}

fn quantise(value: f64, quantum: f64) -> f64 {
    if quantum > 0.0 {
        (value / quantum).round() * quantum
    } else {
        value
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensors::FaultConfig;

    fn sensor(config: TactileConfig, faults: FaultConfig) -> TactileSensor {
        TactileSensor::new(config, FaultModel::new(faults, 11).unwrap(), 5).unwrap()
    }

    /// Runs the sensor on θ_S(t) = 0.01 t for 10 s of 0.05 s plant steps.
    fn run(s: &mut TactileSensor) -> Vec<TactileSample> {
        (0..=200)
            .flat_map(|k| {
                let t = k as f64 * 0.05;
                s.observe(t, 0.01 * t, 0.0)
            })
            .collect::<Vec<_>>()
    }

    #[test]
    fn rate_latency_and_quantisation_without_noise() {
        let config = TactileConfig {
            std_rad: 0.0,
            ..TactileConfig::default()
        };
        let mut s = sensor(config.clone(), FaultConfig::default());
        let samples = run(&mut s);
        // Captures at k/30 s up to 10 − 0.033 s.
        assert_eq!(samples.len(), 300);
        for x in &samples {
            let capture = x.time_s - config.latency_s;
            let truth = 0.01 * capture;
            assert!((x.theta_s_rad - truth).abs() <= config.quantum_rad / 2.0 + 1e-12);
            let q = x.theta_s_rad / config.quantum_rad;
            assert!((q - q.round()).abs() < 1e-9, "quantised");
        }
    }

    #[test]
    fn noise_has_the_configured_std() {
        let mut s = sensor(
            TactileConfig {
                quantum_rad: 0.0,
                ..TactileConfig::default()
            },
            FaultConfig::default(),
        );
        let samples = run(&mut s);
        let errors: Vec<f64> = samples
            .iter()
            .map(|x| x.theta_s_rad - 0.01 * (x.time_s - 0.033))
            .collect();
        let rms = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
        assert!(
            (rms / 0.2f64.to_radians() - 1.0).abs() < 0.15,
            "{}",
            rms.to_degrees()
        );
    }

    #[test]
    fn faults_drop_spike_and_nan() {
        let faults = FaultConfig {
            dropout_probability: 0.2,
            nan_probability: 0.05,
            ..FaultConfig::default()
        };
        let mut s = sensor(TactileConfig::default(), faults);
        let samples = run(&mut s);
        assert!(
            samples.len() < 270 && samples.len() > 210,
            "{}",
            samples.len()
        );
        assert!(samples.iter().any(|x| x.theta_s_rad.is_nan()));
        let stuck = FaultConfig {
            stuck_interval_s: Some((2.0, 1.0)),
            ..FaultConfig::default()
        };
        let mut s = sensor(TactileConfig::default(), stuck);
        let samples = run(&mut s);
        let during: Vec<f64> = samples
            .iter()
            .filter(|x| (2.1..2.9).contains(&x.time_s))
            .map(|x| x.theta_s_rad)
            .collect();
        assert!(
            during.windows(2).all(|w| w[0] == w[1]),
            "stuck values repeat"
        );
    }

    #[test]
    fn elastic_gel_adds_moment_over_stiffness() {
        let config = TactileConfig {
            std_rad: 0.0,
            quantum_rad: 0.0,
            gel_stiffness_nm_per_rad: Some(2.0),
            ..TactileConfig::default()
        };
        let mut s = sensor(config, FaultConfig::default());
        let samples: Vec<_> = (0..=20)
            .flat_map(|k| s.observe(k as f64 * 0.05, 0.0, 0.02))
            .collect();
        assert!(samples.iter().all(|x| (x.theta_s_rad - 0.01).abs() < 1e-12));
    }

    #[test]
    fn invalid_settings_name_their_field() {
        let bad = TactileConfig {
            std_rad: f64::NAN,
            ..TactileConfig::default()
        };
        let err = TactileSensor::new(bad, FaultModel::new(FaultConfig::default(), 0).unwrap(), 0)
            .err()
            .unwrap();
        assert_eq!(err.field, "tactile.std_rad");
    }
}
