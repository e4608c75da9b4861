//! Where each variable and row of a horizon lives, and what a row is called.

use crate::mechanics::{NR, NV, ROW_NAMES, TH_O, TH_T, VAR_NAMES};

/// The knot variables whose change per interval is rate-bounded, in row order.
pub const RATE_VARS: [usize; 2] = [TH_O, TH_T];
/// Rate rows per interval.
pub const RATE_ROWS: usize = RATE_VARS.len();

/// Elastic slacks of the first rate rows ([`Start::Elastic`]), in variable order after
/// the knots: σ_O⁺, σ_O⁻, σ_T⁺, σ_T⁻ ≥ 0.
pub const SLACK_O_PLUS: usize = 0;
pub const SLACK_O_MINUS: usize = 1;
pub const SLACK_T_PLUS: usize = 2;
pub const SLACK_T_MINUS: usize = 3;
pub const SLACKS: usize = 4;
/// (σ⁺, σ⁻) of each rate row, in [`RATE_VARS`] order.
pub(crate) const SLACK_PAIRS: [[usize; 2]; RATE_ROWS] =
    [[SLACK_O_PLUS, SLACK_O_MINUS], [SLACK_T_PLUS, SLACK_T_MINUS]];

/// How the horizon begins.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Start {
    /// The first knot is a variable (boundary conditions are bounds on it); rate rows join
    /// each pair of consecutive knots: `knots − 1` intervals, no slacks.
    Fixed,
    /// The first knot follows a measured state that is not a variable: `knots` intervals,
    /// the first one elastic (θ_1 + σ⁺ − σ⁻ within the measured θ ± Δ), four slacks.
    Elastic,
}

/// Index arithmetic: variables knot-major (NV per knot) then the slacks; rows NR per knot,
/// then [`RATE_ROWS`] per interval.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HorizonLayout {
    pub knots: usize,
    pub start: Start,
}

impl HorizonLayout {
    pub fn fixed(knots: usize) -> Self {
        Self {
            knots,
            start: Start::Fixed,
        }
    }
    pub fn elastic(knots: usize) -> Self {
        Self {
            knots,
            start: Start::Elastic,
        }
    }
    pub fn slacks(&self) -> usize {
        match self.start {
            Start::Fixed => 0,
            Start::Elastic => SLACKS,
        }
    }
    pub fn intervals(&self) -> usize {
        match self.start {
            Start::Fixed => self.knots.saturating_sub(1),
            Start::Elastic => self.knots,
        }
    }
    pub fn num_variables(&self) -> usize {
        NV * self.knots + self.slacks()
    }
    pub fn num_rows(&self) -> usize {
        NR * self.knots + RATE_ROWS * self.intervals()
    }
    /// Variable `var` (`TH_O`..`U_Y`) of knot `k` (0-based within the horizon).
    pub fn knot_var(&self, k: usize, var: usize) -> usize {
        NV * k + var
    }
    pub fn slack_var(&self, slack: usize) -> usize {
        NV * self.knots + slack
    }
    pub fn knot_row(&self, k: usize, row: usize) -> usize {
        NR * k + row
    }
    pub fn first_rate_row(&self) -> usize {
        NR * self.knots
    }
    /// Rate row of `interval`; `which` 0 is θ_O, 1 is θ_T. With [`Start::Elastic`],
    /// interval 0 runs from the measured state to knot 0.
    pub fn rate_row(&self, interval: usize, which: usize) -> usize {
        self.first_rate_row() + RATE_ROWS * interval + which
    }
    /// The knots an interval joins: (from, to); `None` as `from` for the measured state.
    pub fn interval_knots(&self, interval: usize) -> (Option<usize>, usize) {
        match self.start {
            Start::Fixed => (Some(interval), interval + 1),
            Start::Elastic => (interval.checked_sub(1), interval),
        }
    }

    /// A row's name for diagnostics: "E3 object moment about A at knot 7", "rate of
    /// theta_t over interval 4", "rate of theta_o from the measured state".
    pub fn row_name(&self, i: usize) -> String {
        if i < self.first_rate_row() {
            return format!("{} at knot {}", ROW_NAMES[i % NR], i / NR);
        }
        let j = i - self.first_rate_row();
        let (interval, which) = (j / RATE_ROWS, j % RATE_ROWS);
        let angle = VAR_NAMES[RATE_VARS[which]];
        match self.interval_knots(interval) {
            (None, _) => format!("rate of {angle} from the measured state"),
            _ => format!("rate of {angle} over interval {interval}"),
        }
    }

    /// A variable's name: "f_n at knot 3", "slack 2".
    pub fn variable_name(&self, i: usize) -> String {
        if i < NV * self.knots {
            format!("{} at knot {}", VAR_NAMES[i % NV], i / NV)
        } else {
            format!("slack {}", i - NV * self.knots)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_and_names_of_both_starts() {
        let to = HorizonLayout::fixed(3);
        assert_eq!((to.num_variables(), to.num_rows()), (27, 42 + 4));
        assert_eq!(
            to.row_name(to.rate_row(1, 1)),
            "rate of theta_t over interval 1"
        );
        assert_eq!(to.interval_knots(1), (Some(1), 2));
        let mpc = HorizonLayout::elastic(3);
        assert_eq!((mpc.num_variables(), mpc.num_rows()), (31, 42 + 6));
        assert_eq!(
            mpc.row_name(mpc.rate_row(0, 0)),
            "rate of theta_o from the measured state"
        );
        assert_eq!(mpc.interval_knots(2), (Some(1), 2));
        assert_eq!(mpc.row_name(NR + 2), "E3 object moment about A at knot 1");
        assert_eq!(mpc.variable_name(mpc.slack_var(SLACK_T_PLUS)), "slack 2");
    }
}
