//! A tactile slip trigger (issue 10 part 5): the GelSlim reads θ_S at 30 Hz, the MPC
//! re-plans at 2 Hz. When θ_S moves away from the value the last MPC solve used, the
//! closed loop re-plans at the next plant step (with a fresh estimate) instead of waiting
//! up to one period: after a knock late in the task the box is lost about 0.1 s after the
//! slip becomes visible.

use super::closed_loop::ClosedLoopError;

/// When a tactile reading forces an MPC re-plan. A change is measured between the median
/// of the readings of the last `window_s` and the θ_S of the last MPC solve, so one noisy
/// sample (σ_S = 0.2°) does not trigger.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlipTrigger {
    /// A change of θ_S above this since the last solve triggers a re-plan (rad, > 0).
    pub threshold_rad: f64,
    /// The median of the readings of this span is compared (s, in [1/30, 0.5]).
    pub window_s: f64,
    /// At least this long between a solve and a triggered re-plan (s, ≥ the 0.05 s plant
    /// step), so a slip in progress is followed at a bounded rate.
    pub min_interval_s: f64,
    /// Run the tactile estimator before a triggered re-plan (else it uses the latest
    /// periodic estimate, up to a period old).
    pub refresh_estimate: bool,
    /// Past the balance angle, also trigger when the encoders' gripper position moves more
    /// than this over `window_s` while the command is held (m; `None` = off). The stiffness
    /// controller holds the gripper still between solves, so that motion is an external
    /// force on the tool (300 N/m: a 1 N knock moves it millimetres, the encoders' σ is
    /// 0.1 mm); it shows 0.1-0.2 s before the grasp slips. Only past the balance angle,
    /// where the tool holds the box back and a knock drops it within 0.5 s: before it,
    /// re-planning in the middle of a knock lost Table II trials (D2 40 s seeds 4, 5).
    pub encoder_move_m: Option<f64>,
    /// Before the balance angle, trigger when the held gripper moves more than this over
    /// `window_s` along the tip face's normal y_T, towards the box (m; `None` = off): the
    /// tool–box contact unloading. A push that takes the box away from the tool lets the
    /// stiffness controller's spring carry the gripper after it (0.3-0.7 mm per 50 ms step
    /// while the contact force falls); a knock on the tool moves it along the face or
    /// back, away from the box, which this direction does not count.
    pub unload_move_m: Option<f64>,
}

impl Default for SlipTrigger {
    fn default() -> Self {
        Self {
            threshold_rad: 0.6f64.to_radians(),
            window_s: 0.1,
            min_interval_s: 0.1,
            refresh_estimate: true,
            encoder_move_m: Some(0.5e-3),
            unload_move_m: None,
        }
    }
}

impl SlipTrigger {
    /// Range checks; the error names the field.
    pub fn validate(&self) -> Result<(), ClosedLoopError> {
        let bad =
            |field: &'static str, reason: String| Err(ClosedLoopError::Invalid { field, reason });
        let deg = self.threshold_rad.to_degrees();
        if !(deg.is_finite() && (0.05..=10.0).contains(&deg)) {
            return bad(
                "slip_trigger.threshold_rad",
                format!("{deg}° must be in [0.05°, 10°]"),
            );
        }
        if !(self.window_s.is_finite() && (1.0 / 30.0 - 1e-9..=0.5).contains(&self.window_s)) {
            return bad(
                "slip_trigger.window_s",
                format!("{} must be in [1/30, 0.5] s", self.window_s),
            );
        }
        for (field, value) in [
            ("slip_trigger.encoder_move_m", self.encoder_move_m),
            ("slip_trigger.unload_move_m", self.unload_move_m),
        ] {
            if let Some(m) = value {
                if !(m.is_finite() && (0.2e-3..=0.02).contains(&m)) {
                    return bad(field, format!("{m} must be in [0.2e-3, 0.02] m"));
                }
            }
        }
        let i = self.min_interval_s;
        if !(i.is_finite() && (0.05 - 1e-9..=0.5).contains(&i)) {
            return bad(
                "slip_trigger.min_interval_s",
                format!("{i} must be in [0.05, 0.5] s"),
            );
        }
        Ok(())
    }

    /// One line for a table's header: what fires the trigger.
    pub fn describe(&self) -> String {
        let encoder = self.encoder_move_m.map_or(String::new(), |m| {
            format!(
                " or, past the balance angle, the held gripper moves {:.2} mm",
                m * 1e3
            )
        });
        let unload = self.unload_move_m.map_or(String::new(), |m| {
            format!(
                " or, before the balance angle, the held gripper moves {:.2} mm towards the box",
                m * 1e3
            )
        });
        format!(
            "re-plan when θ_S moves {:.2}° (median of {:.2} s){encoder}{unload}, ≥ {:.2} s apart{}",
            self.threshold_rad.to_degrees(),
            self.window_s,
            self.min_interval_s,
            if self.refresh_estimate {
                ", fresh estimate"
            } else {
                ""
            }
        )
    }

    /// Whether the gripper, moving `moved_m` over the window although its command was held
    /// since the solve at `solved_at_s`, should re-plan at `time_s`.
    pub fn encoder_fires(&self, time_s: f64, moved_m: f64, solved_at_s: f64) -> bool {
        self.interval_passed(time_s, solved_at_s)
            && self.encoder_move_m.is_some_and(|m| moved_m > m)
    }

    /// Whether the gripper, moving `towards_box_m` along y_T over the window although its
    /// command was held since the solve at `solved_at_s`, should re-plan at `time_s`.
    pub fn unload_fires(&self, time_s: f64, towards_box_m: f64, solved_at_s: f64) -> bool {
        self.interval_passed(time_s, solved_at_s)
            && self.unload_move_m.is_some_and(|m| towards_box_m > m)
    }

    /// Whether θ_S (`recent_rad`, the median of the last window) has moved from the
    /// last solve's `solved_rad`, solved at `solved_at_s`, enough to re-plan at `time_s`.
    pub fn fires(&self, time_s: f64, recent_rad: f64, solved_rad: f64, solved_at_s: f64) -> bool {
        self.interval_passed(time_s, solved_at_s)
            && (recent_rad - solved_rad).abs() > self.threshold_rad
    }

    fn interval_passed(&self, time_s: f64, solved_at_s: f64) -> bool {
        time_s + 1e-9 >= solved_at_s + self.min_interval_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fires_on_a_large_change_after_the_interval_only() {
        let t = SlipTrigger::default();
        let big = 1.0f64.to_radians();
        assert!(t.fires(10.1, big, 0.0, 10.0));
        assert!(!t.fires(10.05, big, 0.0, 10.0), "too soon after the solve");
        assert!(!t.fires(10.5, 0.5f64.to_radians(), 0.0, 10.0), "below 0.6°");
        assert!(t.fires(10.5, -big, 0.0, 10.0), "either sign");
    }

    #[test]
    fn validation_names_the_field() {
        let cases = [
            (
                SlipTrigger {
                    threshold_rad: f64::NAN,
                    ..SlipTrigger::default()
                },
                "slip_trigger.threshold_rad",
            ),
            (
                SlipTrigger {
                    window_s: 0.01,
                    ..SlipTrigger::default()
                },
                "slip_trigger.window_s",
            ),
            (
                SlipTrigger {
                    min_interval_s: 0.0,
                    ..SlipTrigger::default()
                },
                "slip_trigger.min_interval_s",
            ),
        ];
        for (trigger, field) in cases {
            match trigger.validate() {
                Err(ClosedLoopError::Invalid { field: f, .. }) => assert_eq!(f, field),
                other => panic!("{field}: {other:?}"),
            }
        }
        assert!(SlipTrigger::default().validate().is_ok());
    }
}
