//! The offline plan as a function of time: knots interpolated linearly,
//! held at the last knot after the plan ends.

use super::plan::Plan;
use crate::mechanics::{NV, TH_O};

#[derive(Clone, Debug)]
pub struct Reference {
    knots: Vec<[f64; NV]>,
    knot_period_s: f64,
}

impl Reference {
    pub fn new(plan: &Plan) -> Self {
        Self {
            knots: plan.knots.clone(),
            knot_period_s: plan.knot_period_s,
        }
    }

    pub fn duration_s(&self) -> f64 {
        self.knot_period_s * (self.knots.len().saturating_sub(1)) as f64
    }

    /// The interpolated knot at `time_s`.
    pub fn at(&self, time_s: f64) -> [f64; NV] {
        let last = self.knots.len() - 1;
        let s = (time_s / self.knot_period_s).clamp(0.0, last as f64);
        let k = (s.floor() as usize).min(last.saturating_sub(1));
        let w = (s - k as f64).clamp(0.0, 1.0);
        let (a, b) = (&self.knots[k], &self.knots[(k + 1).min(last)]);
        std::array::from_fn(|i| a[i] + w * (b[i] - a[i]))
    }

    pub fn theta_o_rad(&self, time_s: f64) -> f64 {
        self.at(time_s)[TH_O]
    }
}
