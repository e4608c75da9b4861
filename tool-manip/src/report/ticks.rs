//! "Nice" axis ranges: ticks at 1, 2 or 5 × 10^k, so that tick labels stay short and readable
//! and the data fills most of the axis.

/// An axis range with its tick positions (data units).
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    pub min: f64,
    pub max: f64,
    /// Distance between ticks; also decides how many decimals the labels get.
    pub step: f64,
    pub ticks: Vec<f64>,
}

/// Relative slack when snapping a range end to a tick: 1e-9 of a step absorbs the rounding of
/// values such as 0.1 + 0.2, which would otherwise add a whole empty tick interval.
const SNAP: f64 = 1e-9;

impl Axis {
    /// About `intervals` nice intervals covering `[lo, hi]`; the range grows to whole ticks.
    ///
    /// Degenerate input is made drawable rather than rejected: a single value gets a range
    /// around it, non-finite ends fall back to `[0, 1]`.
    pub fn nice(lo: f64, hi: f64, intervals: usize) -> Self {
        let (lo, hi) = drawable_range(lo, hi);
        let step = nice_step((hi - lo) / intervals.max(1) as f64);
        let min = (lo / step + SNAP).floor() * step;
        let max = (hi / step - SNAP).ceil() * step;
        Self::with_ticks(min, max, step, min)
    }

    /// Exactly `[lo, hi]` (an explicit user range), with nice ticks inside it.
    pub fn fixed(lo: f64, hi: f64, intervals: usize) -> Self {
        let (lo, hi) = drawable_range(lo, hi);
        let step = nice_step((hi - lo) / intervals.max(1) as f64);
        let first = (lo / step - SNAP).ceil() * step;
        Self::with_ticks(lo, hi, step, first)
    }

    fn with_ticks(min: f64, max: f64, step: f64, first: f64) -> Self {
        let count = ((max - first) / step + SNAP).floor().max(0.0) as usize;
        let ticks = (0..=count)
            .map(|i| snap_zero(first + i as f64 * step, step))
            .collect();
        Self {
            min,
            max,
            step,
            ticks,
        }
    }

    /// Maps `value` linearly from `[min, max]` onto `[from_px, to_px]` (either direction).
    pub fn map(&self, value: f64, from_px: f64, to_px: f64) -> f64 {
        from_px + (value - self.min) / (self.max - self.min) * (to_px - from_px)
    }

    /// A tick label with just enough decimals for the step (0.25 → "0.25", 20 → "20").
    pub fn label(&self, value: f64) -> String {
        let decimals = (-self.step.log10().floor()).max(0.0) as usize;
        if decimals > 6 || value.abs() >= 1e7 {
            format!("{value:.2e}")
        } else {
            format!("{value:.decimals$}")
        }
    }
}

/// A finite, non-empty, increasing range.
fn drawable_range(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    if hi - lo > 1e-12 * lo.abs().max(hi.abs()) {
        return (lo, hi);
    }
    let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
    (lo - pad, hi + pad)
}

/// The 1, 2, 5 or 10 × 10^k nearest to `raw` (Heckbert's rounding), so that the interval
/// count stays close to the one asked for.
fn nice_step(raw: f64) -> f64 {
    let magnitude = 10f64.powf(raw.log10().floor());
    let normalised = raw / magnitude;
    let factor = [(1.5, 1.0), (3.0, 2.0), (7.0, 5.0)]
        .into_iter()
        .find(|&(below, _)| normalised < below)
        .map_or(10.0, |(_, factor)| factor);
    factor * magnitude
}

/// Rounding leaves ticks like 1e-17 where 0 is meant; they would print as "-0.00".
fn snap_zero(value: f64, step: f64) -> f64 {
    if value.abs() < step * SNAP {
        0.0
    } else {
        value
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_range_covers_data_with_round_ticks() {
        let a = Axis::nice(0.0, 200.0, 5);
        assert_eq!((a.min, a.max, a.step), (0.0, 200.0, 50.0));
        assert_eq!(a.ticks, [0.0, 50.0, 100.0, 150.0, 200.0]);
        let b = Axis::nice(-1.347, 4.196, 6);
        assert_eq!(b.step, 1.0);
        assert_eq!((b.min, b.max), (-2.0, 5.0));
        assert_eq!(b.ticks.len(), 8);
    }

    #[test]
    fn rounding_does_not_add_an_empty_interval() {
        let a = Axis::nice(0.0, 0.1 + 0.2, 3);
        assert_eq!(a.step, 0.1);
        assert!((a.max - 0.3).abs() < 1e-12, "{}", a.max);
        assert!(a.ticks.iter().all(|t| !(*t == 0.0 && t.is_sign_negative())));
    }

    #[test]
    fn degenerate_ranges_are_drawable() {
        let flat = Axis::nice(60.0, 60.0, 5);
        assert!(flat.min < 60.0 && flat.max > 60.0);
        let zero = Axis::nice(0.0, 0.0, 5);
        assert!(zero.min < 0.0 && zero.max > 0.0);
        let nan = Axis::nice(f64::NAN, 1.0, 5);
        assert_eq!((nan.min, nan.max), (0.0, 1.0));
        let swapped = Axis::nice(3.0, 1.0, 4);
        assert!(swapped.min <= 1.0 && swapped.max >= 3.0);
    }

    #[test]
    fn fixed_range_keeps_its_ends() {
        let a = Axis::fixed(-0.3, 1.3, 4);
        assert_eq!((a.min, a.max), (-0.3, 1.3));
        assert!(a.ticks.iter().all(|t| (-0.3..=1.3).contains(t)));
        assert_eq!(a.ticks.first(), Some(&0.0));
    }

    #[test]
    fn labels_and_mapping() {
        let a = Axis::nice(0.0, 1.0, 4);
        assert_eq!(a.step, 0.2);
        assert_eq!(a.label(0.4), "0.4");
        assert_eq!(Axis::nice(0.0, 0.05, 5).label(0.03), "0.03");
        assert_eq!(Axis::nice(0.0, 200.0, 5).label(150.0), "150");
        assert_eq!(a.map(0.5, 100.0, 0.0), 50.0);
    }
}
