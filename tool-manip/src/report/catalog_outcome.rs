//! One catalogue combination's planning outcome, classified by *why* it did or did not plan,
//! and tallies of outcomes.

use std::fmt;
use std::time::Duration;

use ipopt::Status;
use serde::{Deserialize, Serialize};

use crate::planner::{solve_failure_text, Plan, PlanError, RowViolation};

/// How planning one combination ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    /// Ipopt returned a plan.
    Planned,
    /// Rejected before solving: the scenario is invalid, or the start or goal screen found a
    /// physical reason (e.g. the friction at A the start needs).
    Refused,
    /// Ipopt declared the problem locally infeasible.
    Infeasible,
    /// Any other solver outcome (iteration limit, restoration failure, ...).
    Failed,
}

impl Outcome {
    pub const ALL: [Outcome; 4] = [
        Outcome::Planned,
        Outcome::Refused,
        Outcome::Infeasible,
        Outcome::Failed,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::Planned => "planned",
            Outcome::Refused => "refused",
            Outcome::Infeasible => "infeasible",
            Outcome::Failed => "failed",
        }
    }
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One row of the catalogue sweep (also one record of its journal).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CatalogRow {
    pub object: String,
    pub tool: String,
    pub floor: String,
    pub goal_theta_o_rad: f64,
    pub outcome: Outcome,
    /// J of the plan (planned only).
    pub objective: Option<f64>,
    /// Ipopt iterations (planned only: a failed solve does not report them).
    pub iterations: Option<usize>,
    /// Wall time of the whole planning call: screens, set-up and solve.
    pub time_ms: f64,
    /// Why it did not plan (the physical reason or the worst rows); for a plan, its status
    /// when that is not a clean `SolveSucceeded`.
    pub reason: String,
}

impl CatalogRow {
    /// Classifies the result of planning the combination `(object, tool, floor)`.
    pub fn new(
        ids: [&str; 3],
        goal_theta_o_rad: f64,
        result: &Result<Plan, PlanError>,
        elapsed: Duration,
    ) -> Self {
        let (outcome, reason) = classify(result);
        let plan = result.as_ref().ok();
        Self {
            object: ids[0].to_owned(),
            tool: ids[1].to_owned(),
            floor: ids[2].to_owned(),
            goal_theta_o_rad,
            outcome,
            objective: plan.map(|p| p.objective),
            iterations: plan.map(|p| p.iterations),
            time_ms: elapsed.as_secs_f64() * 1e3,
            reason,
        }
    }
}

fn classify(result: &Result<Plan, PlanError>) -> (Outcome, String) {
    match result {
        Ok(plan) if plan.status == Status::SolveSucceeded => (Outcome::Planned, String::new()),
        Ok(plan) => (Outcome::Planned, plan.status.to_string()),
        Err(
            e @ (PlanError::Scenario(_)
            | PlanError::StartInfeasible(_)
            | PlanError::GoalInfeasible(_)),
        ) => (Outcome::Refused, e.to_string()),
        Err(PlanError::Solve {
            status: status @ Status::InfeasibleProblemDetected,
            worst_rows,
        }) => (
            Outcome::Infeasible,
            rows_text(worst_rows, &solve_failure_text(*status)),
        ),
        Err(e) => (Outcome::Failed, e.to_string()),
    }
}

/// "E3 ... at knot 0 violated by 1.2e-2; ..." or, without rows, Ipopt's message.
fn rows_text(rows: &[RowViolation], fallback: &str) -> String {
    if rows.is_empty() {
        return fallback.to_owned();
    }
    rows.iter()
        .map(|r| format!("{} violated by {:.3e}", r.row, r.violation))
        .collect::<Vec<_>>()
        .join("; ")
}

/// How many rows ended in each [`Outcome`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct OutcomeCounts {
    pub planned: usize,
    pub refused: usize,
    pub infeasible: usize,
    pub failed: usize,
}

impl OutcomeCounts {
    pub fn of<'a>(rows: impl IntoIterator<Item = &'a CatalogRow>) -> Self {
        let mut counts = Self::default();
        for row in rows {
            counts.add(row.outcome);
        }
        counts
    }

    pub fn add(&mut self, outcome: Outcome) {
        *self.get_mut(outcome) += 1;
    }

    pub fn get(&self, outcome: Outcome) -> usize {
        match outcome {
            Outcome::Planned => self.planned,
            Outcome::Refused => self.refused,
            Outcome::Infeasible => self.infeasible,
            Outcome::Failed => self.failed,
        }
    }

    fn get_mut(&mut self, outcome: Outcome) -> &mut usize {
        match outcome {
            Outcome::Planned => &mut self.planned,
            Outcome::Refused => &mut self.refused,
            Outcome::Infeasible => &mut self.infeasible,
            Outcome::Failed => &mut self.failed,
        }
    }

    pub fn total(&self) -> usize {
        self.planned + self.refused + self.infeasible + self.failed
    }
}

/// "95 planned / 100 refused / 30 infeasible / 15 failed".
impl fmt::Display for OutcomeCounts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} planned / {} refused / {} infeasible / {} failed",
            self.planned, self.refused, self.infeasible, self.failed
        )
    }
}

/// Counts per value of `key` (e.g. the floor id), in order of first appearance.
pub fn count_by<'a>(
    rows: &'a [CatalogRow],
    key: impl Fn(&'a CatalogRow) -> &'a str,
) -> Vec<(&'a str, OutcomeCounts)> {
    let mut groups: Vec<(&str, OutcomeCounts)> = Vec::new();
    for row in rows {
        let id = key(row);
        match groups.iter_mut().find(|(g, _)| *g == id) {
            Some((_, counts)) => counts.add(row.outcome),
            None => {
                let mut counts = OutcomeCounts::default();
                counts.add(row.outcome);
                groups.push((id, counts));
            }
        }
    }
    groups
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::{Condition, Violation};

    fn row(result: Result<Plan, PlanError>) -> CatalogRow {
        CatalogRow::new(["O1", "T1", "S1"], 1.0, &result, Duration::from_millis(12))
    }

    #[test]
    fn screen_failures_are_refused_with_the_physical_reason() {
        let v = Violation {
            condition: Condition::FloorFriction,
            actual: 0.367,
            limit: 0.35,
            severity: 0.05,
        };
        let r = row(Err(PlanError::StartInfeasible(vec![v])));
        assert_eq!(r.outcome, Outcome::Refused);
        assert!(r.reason.contains("friction at A"), "{}", r.reason);
        assert_eq!((r.objective, r.iterations), (None, None));
        assert!((r.time_ms - 12.0).abs() < 1e-9);
    }

    #[test]
    fn ipopt_infeasibility_names_the_worst_rows_and_other_failures_fail() {
        let infeasible = row(Err(PlanError::Solve {
            status: Status::InfeasibleProblemDetected,
            worst_rows: vec![RowViolation {
                row: "E3 object moment about A at knot 4".into(),
                violation: 0.02,
            }],
        }));
        assert_eq!(infeasible.outcome, Outcome::Infeasible);
        assert_eq!(
            infeasible.reason,
            "E3 object moment about A at knot 4 violated by 2.000e-2"
        );
        let failed = row(Err(PlanError::Solve {
            status: Status::MaximumIterationsExceeded,
            worst_rows: vec![],
        }));
        assert_eq!(failed.outcome, Outcome::Failed);
        assert_eq!(
            row(Err(PlanError::Ipopt(ipopt::ProblemError::CreateFailed))).outcome,
            Outcome::Failed
        );
    }

    #[test]
    fn counts_total_and_group() {
        let mut rows = vec![row(Err(PlanError::Ipopt(
            ipopt::ProblemError::CreateFailed,
        )))];
        rows.push(CatalogRow {
            floor: "S3".into(),
            outcome: Outcome::Planned,
            ..rows[0].clone()
        });
        let counts = OutcomeCounts::of(&rows);
        assert_eq!((counts.total(), counts.failed, counts.planned), (2, 1, 1));
        assert_eq!(
            counts.to_string(),
            "1 planned / 0 refused / 0 infeasible / 1 failed"
        );
        let by_floor = count_by(&rows, |r| &r.floor);
        assert_eq!(by_floor.len(), 2);
        assert_eq!(
            by_floor[1],
            (
                "S3",
                OutcomeCounts {
                    planned: 1,
                    ..Default::default()
                }
            )
        );
    }
}
