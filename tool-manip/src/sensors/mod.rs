//! Sensors of MODEL.md §3.5: joint encoders (gripper pose) and the GelSlim
//! in-grasp rotation θ_S, each with its own rate, noise, latency and
//! injectable faults. Sensors sample the plant's true signals, which are
//! recorded at the plant's step and interpolated at the sensor's clock.

mod clock;
mod encoder;
mod faults;
mod history;
mod reading_window;
mod tactile;

pub use clock::SampleClock;
pub use encoder::{Encoder, EncoderConfig, EncoderSample};
pub use faults::{FaultConfig, FaultModel, SampleFault};
pub use history::SignalHistory;
pub use reading_window::ReadingWindow;
pub use tactile::{TactileConfig, TactileSample, TactileSensor};

/// A sensor configuration value that is out of range, named by its field.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorConfigError {
    pub field: &'static str,
    pub reason: String,
}

impl std::fmt::Display for SensorConfigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "invalid sensor setting `{}`: {}",
            self.field, self.reason
        )
    }
}

impl std::error::Error for SensorConfigError {}

pub(crate) fn check(
    field: &'static str,
    value: f64,
    ok: bool,
    rule: &str,
) -> Result<(), SensorConfigError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(SensorConfigError {
            field,
            reason: format!("{value} must be {rule}"),
        })
    }
}
