//! The sample times of a sensor running at a fixed rate.

/// Yields the sample instants k / rate that fall into each new time window.
#[derive(Clone, Debug)]
pub struct SampleClock {
    period_s: f64,
    next_index: u64,
}

impl SampleClock {
    pub fn new(rate_hz: f64) -> Self {
        Self {
            period_s: 1.0 / rate_hz,
            next_index: 0,
        }
    }

    /// Sample times not yet returned that are ≤ `time_s` (index-based, so
    /// no drift accumulates over long runs).
    pub fn due(&mut self, time_s: f64) -> Vec<f64> {
        let mut times = Vec::new();
        loop {
            let t = self.next_index as f64 * self.period_s;
            if t > time_s + 1e-12 {
                return times;
            }
            times.push(t);
            self.next_index += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thirty_hertz_over_one_second() {
        let mut c = SampleClock::new(30.0);
        let mut n = 0;
        for step in 1..=20 {
            n += c.due(step as f64 * 0.05).len();
        }
        assert_eq!(n, 31, "t = 0 and 30 samples in (0, 1]");
    }
}
