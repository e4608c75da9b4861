//! Joint encoders + forward kinematics → gripper TCP pose (x, y, θ_G), with
//! Gaussian noise at their rate and no latency (MODEL.md §3.5).

use super::{check, FaultModel, SampleClock, SampleFault, SensorConfigError, SignalHistory};
use crate::rng::Rng;

#[derive(Clone, Debug, PartialEq)]
pub struct EncoderConfig {
    pub rate_hz: f64,
    pub position_std_m: f64,
    pub angle_std_rad: f64,
}

impl Default for EncoderConfig {
    fn default() -> Self {
        Self {
            rate_hz: 125.0,
            position_std_m: 1e-4,
            angle_std_rad: 0.05f64.to_radians(),
        }
    }
}

impl EncoderConfig {
    pub fn validate(&self) -> Result<(), SensorConfigError> {
        check("encoder.rate_hz", self.rate_hz, self.rate_hz > 0.0, "> 0")?;
        check(
            "encoder.position_std_m",
            self.position_std_m,
            self.position_std_m >= 0.0,
            "≥ 0",
        )?;
        check(
            "encoder.angle_std_rad",
            self.angle_std_rad,
            self.angle_std_rad >= 0.0,
            "≥ 0",
        )
    }
}

/// One reading; components are NaN for a NaN fault.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EncoderSample {
    pub time_s: f64,
    /// p_S (m, world) and θ_G (rad).
    pub pose: [f64; 3],
}

pub struct Encoder {
    config: EncoderConfig,
    clock: SampleClock,
    truth: SignalHistory<3>,
    noise: Rng,
    faults: FaultModel,
    last: Option<[f64; 3]>,
}

impl Encoder {
    pub fn new(
        config: EncoderConfig,
        faults: FaultModel,
        seed: u64,
    ) -> Result<Self, SensorConfigError> {
        config.validate()?;
        let keep_s = 1.0 + faults.extra_delay_s();
        Ok(Self {
            clock: SampleClock::new(config.rate_hz),
            config,
            truth: SignalHistory::new(keep_s),
            noise: Rng::new(seed),
            faults,
            last: None,
        })
    }

    /// Records the true gripper pose at the plant's time and returns the
    /// readings due up to that time.
    pub fn observe(&mut self, time_s: f64, true_pose: [f64; 3]) -> Vec<EncoderSample> {
        self.truth.record(time_s, true_pose);
        let delay = self.faults.extra_delay_s();
        let mut out = Vec::new();
        for t in self.clock.due(time_s - delay) {
            let Some(pose) = self.truth.at(t) else {
                continue;
            };
            let noisy = [
                pose[0] + self.noise.gaussian(self.config.position_std_m),
                pose[1] + self.noise.gaussian(self.config.position_std_m),
                pose[2] + self.noise.gaussian(self.config.angle_std_rad),
            ];
            let delivered = match self.faults.draw(t) {
                SampleFault::Missing => continue,
                SampleFault::Nan => [f64::NAN; 3],
                SampleFault::Stuck => self.last.unwrap_or(noisy),
                SampleFault::Spike(d) => [noisy[0] + d, noisy[1] + d, noisy[2]],
                SampleFault::None => noisy,
            };
            self.last = Some(delivered);
            out.push(EncoderSample {
                time_s: t + delay,
                pose: delivered,
            });
        }
        out
    }
}
