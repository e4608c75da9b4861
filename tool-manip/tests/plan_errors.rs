//! Impossible or invalid scenarios give errors that name their cause.

use tool_manip::mechanics::Condition;
use tool_manip::planner::{plan, PlanError, PlannerOptions};
use tool_manip::scenario::Scenario;

fn plan_with(sets: &[&str]) -> Result<tool_manip::planner::Plan, PlanError> {
    let mut s = Scenario::p0();
    for set in sets {
        s.apply_override(set).map_err(PlanError::Scenario)?;
    }
    plan(&s, &PlannerOptions::default())
}

#[test]
fn goal_at_90_degrees_needs_more_floor_friction() {
    let err =
        plan_with(&["task.goal_theta_o_rad=1.5707963267948966", "task.knots=220"]).unwrap_err();
    match &err {
        PlanError::GoalInfeasible(v) => {
            assert!(
                v.iter().any(|x| x.condition == Condition::FloorFriction),
                "{err}"
            );
        }
        other => panic!("expected GoalInfeasible, got {other}"),
    }
    assert!(err.to_string().contains("mu_A"), "{err}");
    // With enough friction it plans.
    assert!(plan_with(&[
        "task.goal_theta_o_rad=1.5707963267948966",
        "task.knots=220",
        "floor.mu=0.95"
    ])
    .is_ok());
}

#[test]
fn start_below_required_floor_friction() {
    let err = plan_with(&["floor.mu=0.34"]).unwrap_err();
    assert!(matches!(err, PlanError::StartInfeasible(_)), "{err}");
    let text = err.to_string();
    assert!(text.contains("0.367"), "{text}");
}

#[test]
fn invalid_values_name_their_field() {
    for (set, field) in [
        ("object.mass_kg=nan", "object.mass_kg"),
        ("object.mass_kg=-1.0", "object.mass_kg"),
        ("tool.mu=-0.1", "tool.mu"),
        ("floor.mu=-0.5", "floor.mu"),
        ("object.width_m=0.0", "object.width_m"),
        ("task.knots=1", "task.knots"),
        ("bounds.kappa_rad=0.9", "bounds.kappa_rad"),
    ] {
        let err = plan_with(&[set]).unwrap_err();
        assert!(matches!(err, PlanError::Scenario(_)), "{set}: {err}");
        assert!(err.to_string().contains(field), "{set}: {err}");
    }
}

#[test]
fn ipopt_infeasibility_names_the_worst_rows() {
    // A moment budget disables the exact screens, so Ipopt must find it.
    let err = plan_with(&["floor.mu=0.1", "grasp.moment_max_nm=0.001"]).unwrap_err();
    match &err {
        PlanError::Solve { worst_rows, .. } => {
            assert!(!worst_rows.is_empty(), "{err}");
            assert!(err.to_string().contains("at knot"), "{err}");
        }
        other => panic!("expected a solve failure, got {other}"),
    }
    // A good plan afterwards is unaffected.
    assert!(plan_with(&[]).is_ok());
}
