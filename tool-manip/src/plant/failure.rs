//! Failure flags of a trial (MODEL.md §3.6): contact lost, object fallen, pivot slipped.
//! The estimator-residual flag belongs to the estimator and is not checked here.

use super::driver::StepReport;
use super::geometry::{norm, sub, Vec2};
use super::state::OBJECT;

/// What went wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FailureKind {
    /// Tool–object normal force below the threshold for longer than the allowed time (the
    /// paper's "contact broken").
    ContactLost,
    /// θ_O < 1° while the reference is past 5°, or θ_O beyond the goal by more than 20°,
    /// for longer than the allowed time (a box knocked down that rises again has not fallen).
    ObjectFallen,
    /// Corner A moved more than 5 mm from its start.
    PivotSlipped,
}

/// The first failure of a trial.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Failure {
    pub kind: FailureKind,
    /// Time of the report that triggered it (s).
    pub time_s: f64,
}

/// Thresholds of MODEL.md §3.6.
#[derive(Clone, Debug, PartialEq)]
pub struct FailureThresholds {
    /// Tool–object normal force below which the contact counts as lost (N).
    pub contact_force_n: f64,
    /// How long the force may stay below it (s); failure when strictly longer.
    pub contact_lost_s: f64,
    /// "Fallen back": θ_O below this …
    pub fallen_theta_o_rad: f64,
    /// … while the reference θ̄_O is above this.
    pub reference_active_rad: f64,
    /// "Fallen over": θ_O above the goal by more than this.
    pub overshoot_rad: f64,
    /// How long θ_O may stay fallen (s); failure when strictly longer.
    pub fallen_s: f64,
    /// Largest tolerated displacement of A (m).
    pub pivot_slip_m: f64,
}

impl Default for FailureThresholds {
    fn default() -> Self {
        Self {
            contact_force_n: 0.02,
            contact_lost_s: 0.5,
            fallen_theta_o_rad: 1f64.to_radians(),
            reference_active_rad: 5f64.to_radians(),
            overshoot_rad: 20f64.to_radians(),
            fallen_s: 0.5,
            pivot_slip_m: 0.005,
        }
    }
}

/// A condition that counts only once it has held for longer than a given time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Persistent {
    /// Time of the first report of the current run of the condition.
    since_s: Option<f64>,
}

impl Persistent {
    /// Whether `condition` has held from an earlier report through `time_s` for strictly
    /// longer than `hold_s`; a report without it resets the run.
    fn held(&mut self, condition: bool, time_s: f64, hold_s: f64) -> bool {
        if !condition {
            self.since_s = None;
            return false;
        }
        let since = *self.since_s.get_or_insert(time_s);
        time_s - since > hold_s
    }
}

/// Watches step reports; latches the first failure.
#[derive(Clone, Debug, PartialEq)]
pub struct FailureMonitor {
    thresholds: FailureThresholds,
    pivot_start_m: Vec2,
    weak_contact: Persistent,
    fallen: Persistent,
    failure: Option<Failure>,
}

impl FailureMonitor {
    /// A monitor with the default thresholds; `pivot_start_m` is A at t = 0.
    pub fn new(pivot_start_m: Vec2) -> Self {
        Self::with_thresholds(pivot_start_m, FailureThresholds::default())
    }

    pub fn with_thresholds(pivot_start_m: Vec2, thresholds: FailureThresholds) -> Self {
        Self {
            thresholds,
            pivot_start_m,
            weak_contact: Persistent::default(),
            fallen: Persistent::default(),
            failure: None,
        }
    }

    /// The first failure so far.
    pub fn failure(&self) -> Option<Failure> {
        self.failure
    }

    /// Feeds one report with the reference θ̄_O at its time and the goal θ_O,g; returns the
    /// (latched) first failure. Checks run in the order contact, fallen, pivot.
    pub fn observe(
        &mut self,
        report: &StepReport,
        theta_o_reference_rad: f64,
        theta_o_goal_rad: f64,
    ) -> Option<Failure> {
        if self.failure.is_some() {
            return self.failure;
        }
        // Every persistent condition sees every report, so none of their runs has gaps.
        let contact = self.contact_lost(report);
        let fallen = self.fallen(report, theta_o_reference_rad, theta_o_goal_rad);
        let kind = contact.or(fallen).or_else(|| self.pivot_slipped(report));
        self.failure = kind.map(|kind| Failure {
            kind,
            time_s: report.time_s,
        });
        self.failure
    }

    fn contact_lost(&mut self, report: &StepReport) -> Option<FailureKind> {
        // Written as "not strong" so that a NaN force also counts as weak.
        let strong = report.tool_object_normal_n >= self.thresholds.contact_force_n;
        let hold = self.thresholds.contact_lost_s;
        self.weak_contact
            .held(!strong, report.time_s, hold)
            .then_some(FailureKind::ContactLost)
    }

    fn fallen(&mut self, report: &StepReport, reference: f64, goal: f64) -> Option<FailureKind> {
        let theta_o = report.q[OBJECT + 2];
        let t = &self.thresholds;
        let fell_back = theta_o < t.fallen_theta_o_rad && reference > t.reference_active_rad;
        let fell_over = theta_o > goal + t.overshoot_rad;
        let hold = t.fallen_s;
        self.fallen
            .held(fell_back || fell_over, report.time_s, hold)
            .then_some(FailureKind::ObjectFallen)
    }

    fn pivot_slipped(&self, report: &StepReport) -> Option<FailureKind> {
        let moved = norm(sub(report.pivot_a_m, self.pivot_start_m));
        (moved > self.thresholds.pivot_slip_m).then_some(FailureKind::PivotSlipped)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report(time_s: f64, normal: f64, theta_o: f64, pivot: Vec2) -> StepReport {
        let mut q = [0.0; 9];
        q[OBJECT + 2] = theta_o;
        StepReport {
            time_s,
            q,
            contacts: Vec::new(),
            tool_object_normal_n: normal,
            pivot_a_m: pivot,
            grasp_pose: [0.0; 3],
            theta_s_rad: 0.0,
            grasp_wrench: [0.0; 3],
            grasp_slipping: false,
            step_limited: false,
            solver_iterations: 0,
            solver_reduced_accuracy: false,
            penetration_held: false,
        }
    }

    #[test]
    fn contact_lost_after_more_than_half_a_second() {
        let mut m = FailureMonitor::new([0.0, 0.0]);
        let goal = 1.0;
        // A short dip (0.3 s) is forgiven.
        for k in 1..=6 {
            let t = 0.05 * k as f64;
            assert_eq!(m.observe(&report(t, 0.01, 0.1, [0.0; 2]), 0.1, goal), None);
        }
        assert_eq!(
            m.observe(&report(0.35, 0.5, 0.1, [0.0; 2]), 0.1, goal),
            None
        );
        let mut failed = None;
        for k in 8..40 {
            let t = 0.05 * k as f64;
            if let Some(f) = m.observe(&report(t, 0.0, 0.1, [0.0; 2]), 0.1, goal) {
                failed = Some(f);
                break;
            }
        }
        let f = failed.expect("contact lost");
        assert_eq!(f.kind, FailureKind::ContactLost);
        // Weak from t = 0.40; 0.5 s later is 0.90, failure on the first report after that.
        assert!((f.time_s - 0.95).abs() < 1e-9, "{}", f.time_s);
        // Latched.
        assert_eq!(
            m.observe(&report(3.0, 1.0, 0.1, [0.0; 2]), 0.1, goal),
            Some(f)
        );
    }

    /// Feeds `theta_o(t)` every 0.05 s from `from_s` for `steps`; the first failure.
    fn run(
        m: &mut FailureMonitor,
        from_s: f64,
        steps: usize,
        reference: f64,
        goal: f64,
        theta_o: impl Fn(f64) -> f64,
    ) -> Option<Failure> {
        (0..steps).find_map(|k| {
            let t = from_s + 0.05 * k as f64;
            m.observe(&report(t, 1.0, theta_o(t), [0.0; 2]), reference, goal)
        })
    }

    #[test]
    fn fallen_after_more_than_half_a_second_and_not_on_a_transient() {
        let goal = 60f64.to_radians();
        let mut m = FailureMonitor::new([0.0, 0.0]);
        assert_eq!(
            m.observe(&report(0.05, 1.0, 0.0, [0.0; 2]), 0.0, goal),
            None
        );
        // Knocked down for 0.4 s, then back up: not fallen.
        let dip = |t: f64| if t < 0.5 { 0.01 } else { 0.2 };
        assert_eq!(run(&mut m, 0.1, 20, 0.1, goal, dip), None);
        // Down for good: fallen on the first report more than 0.5 s after it went down.
        let f = run(&mut m, 1.1, 40, 0.1, goal, |_| 0.01).unwrap();
        assert_eq!(f.kind, FailureKind::ObjectFallen);
        assert!((f.time_s - 1.65).abs() < 1e-9, "{}", f.time_s);
        // Over the goal by more than 20°, held: fallen over.
        let mut m = FailureMonitor::new([0.0, 0.0]);
        let f = run(&mut m, 0.1, 40, goal, goal, |_| goal + 0.4).unwrap();
        assert_eq!(f.kind, FailureKind::ObjectFallen);
        assert!((f.time_s - 0.65).abs() < 1e-9, "{}", f.time_s);
    }

    #[test]
    fn pivot_flag() {
        let goal = 60f64.to_radians();
        let mut m = FailureMonitor::new([0.0, 0.0]);
        assert_eq!(
            m.observe(&report(0.1, 1.0, 0.2, [-0.004, 0.0]), 0.2, goal),
            None
        );
        let f = m
            .observe(&report(0.15, 1.0, 0.2, [-0.0051, 0.0]), 0.2, goal)
            .unwrap();
        assert_eq!(f.kind, FailureKind::PivotSlipped);
    }
}
