//! A short record of a true signal, for reading it at past instants
//! (sensor latency) between the plant's steps.

use std::collections::VecDeque;

#[derive(Clone, Debug)]
pub struct SignalHistory<const N: usize> {
    samples: VecDeque<(f64, [f64; N])>,
    keep_s: f64,
}

impl<const N: usize> SignalHistory<N> {
    /// Keeps at least `keep_s` seconds of history.
    pub fn new(keep_s: f64) -> Self {
        Self {
            samples: VecDeque::new(),
            keep_s,
        }
    }

    pub fn record(&mut self, time_s: f64, value: [f64; N]) {
        self.samples.push_back((time_s, value));
        while self.samples.len() > 2 && self.samples[1].0 < time_s - self.keep_s {
            self.samples.pop_front();
        }
    }

    /// The signal at `time_s`, linearly interpolated; held constant before
    /// the first and after the last record. None if nothing was recorded.
    pub fn at(&self, time_s: f64) -> Option<[f64; N]> {
        let first = self.samples.front()?;
        if time_s <= first.0 {
            return Some(first.1);
        }
        let after = self.samples.iter().position(|s| s.0 >= time_s)?;
        let (t1, v1) = self.samples[after];
        let (t0, v0) = self.samples[after - 1];
        let w = if t1 > t0 {
            (time_s - t0) / (t1 - t0)
        } else {
            1.0
        };
        Some(std::array::from_fn(|i| v0[i] + w * (v1[i] - v0[i])))
    }

    pub fn latest(&self) -> Option<(f64, [f64; N])> {
        self.samples.back().copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_holds() {
        let mut h = SignalHistory::<1>::new(1.0);
        assert!(h.at(0.0).is_none());
        h.record(0.0, [0.0]);
        h.record(0.1, [1.0]);
        assert_eq!(h.at(-1.0), Some([0.0]));
        assert!((h.at(0.025).unwrap()[0] - 0.25).abs() < 1e-12);
        assert!(h.at(0.2).is_none(), "the future is unknown");
    }
}
