//! The latest readings of one scalar sensor signal (the GelSlim's θ_S), kept for medians
//! over a time window: the closed loop's MPC state and the estimator's samples both read
//! θ_S as a median, which is robust to single bad readings and lowers the noise.

use std::collections::VecDeque;

/// Finite readings of the last `keep_s` seconds, oldest first.
#[derive(Clone, Debug)]
pub struct ReadingWindow {
    readings: VecDeque<(f64, f64)>,
    keep_s: f64,
}

impl ReadingWindow {
    pub fn new(keep_s: f64) -> Self {
        Self {
            readings: VecDeque::new(),
            keep_s,
        }
    }

    /// Adds a reading; a non-finite value or a repeat of the newest time is ignored.
    pub fn push(&mut self, time_s: f64, value: f64) {
        if !value.is_finite() || self.latest().is_some_and(|(t, _)| t >= time_s) {
            return;
        }
        self.readings.push_back((time_s, value));
        while self
            .readings
            .front()
            .is_some_and(|&(t, _)| t < time_s - self.keep_s)
        {
            self.readings.pop_front();
        }
    }

    /// The newest reading (time, value).
    pub fn latest(&self) -> Option<(f64, f64)> {
        self.readings.back().copied()
    }

    /// The readings with times in [from_s, to_s] (1 ns tolerance), oldest first.
    pub fn between(&self, from_s: f64, to_s: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.readings
            .iter()
            .copied()
            .filter(move |&(t, _)| t > from_s - 1e-9 && t <= to_s + 1e-9)
    }

    /// Median of the readings with times in [from_s, to_s].
    pub fn median_between(&self, from_s: f64, to_s: f64) -> Option<f64> {
        let mut v: Vec<f64> = self.between(from_s, to_s).map(|(_, x)| x).collect();
        median(&mut v)
    }

    /// Median of the readings of the `window_s` up to `to_s` that lie within `step` of the
    /// median of the newest three, from after the latest older reading that does not: a
    /// step in the signal (a slip) is not averaged with what came before it, and a single
    /// bad reading is left out.
    pub fn median_since_step(&self, to_s: f64, window_s: f64, step: f64) -> Option<f64> {
        let recent: Vec<f64> = self
            .between(to_s - window_s, to_s)
            .map(|(_, x)| x)
            .collect();
        let newest = recent.len().saturating_sub(3);
        let reference = median(&mut recent[newest..].to_vec())?;
        let near = |x: f64| (x - reference).abs() <= step;
        let first = recent[..newest]
            .iter()
            .rposition(|&x| !near(x))
            .map_or(0, |i| i + 1);
        let mut kept: Vec<f64> = recent[first..]
            .iter()
            .copied()
            .filter(|&x| near(x))
            .collect();
        median(&mut kept)
    }
}

/// The median (the mean of the middle two for an even count); `None` when empty.
fn median(values: &mut [f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let mid = values.len() / 2;
    Some(if values.len() % 2 == 1 {
        values[mid]
    } else {
        0.5 * (values[mid - 1] + values[mid])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_a_window_and_skips_bad_readings() {
        let mut w = ReadingWindow::new(0.5);
        for k in 0..30 {
            w.push(k as f64 / 30.0, k as f64);
        }
        w.push(0.9, f64::NAN);
        w.push(0.5, 100.0);
        assert_eq!(w.latest(), Some((29.0 / 30.0, 29.0)));
        assert_eq!(w.between(0.0, 1.0).count(), 16, "29/30 − 0.5 s onwards");
        assert_eq!(w.median_between(0.8, 1.0), Some(26.5));
        assert_eq!(w.median_between(2.0, 3.0), None);
    }

    #[test]
    fn a_step_is_not_averaged_with_what_came_before() {
        let mut w = ReadingWindow::new(1.0);
        let values = [0.0, 0.1, -0.1, 0.0, 0.05, 5.0, 5.1, 4.9, 5.0];
        for (k, &v) in values.iter().enumerate() {
            w.push(k as f64 * 0.1, v);
        }
        let now = 0.8;
        assert_eq!(w.median_since_step(now, 1.0, 1.0), Some(5.0));
        assert_eq!(
            w.median_between(0.0, now),
            Some(0.1),
            "the plain median mixes both"
        );
        // One outlier among the newest three does not move the reference.
        w.push(0.9, 9.0);
        assert_eq!(w.median_since_step(0.9, 1.0, 1.0), Some(5.0));
        assert_eq!(w.median_since_step(now, 0.25, 1.0), Some(5.0));
    }
}
