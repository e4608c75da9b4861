//! The trial's events on one timeline: disturbance pulses on and off, the initial slip,
//! the estimator's slip flag and in-grasp slip (runs shorter than a gap merged), and the
//! failure with its reason.

use crate::plant::{Body, ContactMode};

use super::trace::Trace;

/// Flag runs closer than this are one event (the flags chatter step to step).
const MERGE_GAP_S: f64 = 1.0;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    Disturbance,
    Slip,
    Failure,
}

/// Something that starts at `start_s` and, unless it is a failure, ends at `end_s`.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    pub kind: EventKind,
    pub start_s: f64,
    pub end_s: f64,
    pub label: String,
}

pub fn events(trace: &Trace) -> Vec<Event> {
    let mut out = Vec::new();
    if let Some(theta) = trace.initial_slip_rad {
        out.push(Event {
            kind: EventKind::Disturbance,
            start_s: 0.0,
            end_s: 0.0,
            label: format!("initial slip {:+.1} deg", theta.to_degrees()),
        });
    }
    for p in &trace.pulses {
        let what = match p.body {
            Body::Tool => "knock on tool",
            Body::Object => "push on object",
        };
        out.push(Event {
            kind: EventKind::Disturbance,
            start_s: p.start_s,
            end_s: p.start_s + p.duration_s,
            label: format!("{what} {:+.2} N", p.peak_n),
        });
    }
    for (start, end) in runs(trace, |s| s.slip_flag) {
        out.push(Event {
            kind: EventKind::Slip,
            start_s: start,
            end_s: end,
            label: "estimator slip flag".into(),
        });
    }
    for (start, end) in runs(trace, |s| s.modes[2] == ContactMode::Slip) {
        out.push(Event {
            kind: EventKind::Slip,
            start_s: start,
            end_s: end,
            label: "tool slips in grasp".into(),
        });
    }
    if let Some(s) = trace.samples.iter().find(|s| s.failure.is_some()) {
        out.push(Event {
            kind: EventKind::Failure,
            start_s: s.t_s,
            end_s: trace.end_s(),
            label: format!("FAILED: {}", s.failure.as_deref().unwrap_or("")),
        });
    }
    out.sort_by(|a, b| a.start_s.total_cmp(&b.start_s));
    out
}

/// Intervals where `flag` holds, gaps below [`MERGE_GAP_S`] closed.
fn runs(trace: &Trace, flag: impl Fn(&super::trace::Sample) -> bool) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    for s in trace.samples.iter().filter(|s| flag(s)) {
        match out.last_mut() {
            Some(last) if s.t_s - last.1 <= MERGE_GAP_S => last.1 = s.t_s,
            _ => out.push((s.t_s, s.t_s)),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;
    use crate::simulation::ForcePulse;

    use super::super::trace::{Sample, TraceKind};

    fn sample(t_s: f64, slip_flag: bool, grasp_slip: bool, failure: bool) -> Sample {
        Sample {
            t_s,
            object_pose: [0.0; 3],
            tool_pose: [0.0; 3],
            gripper_pose: [0.0; 3],
            theta_s_rad: 0.0,
            theta_s_meas_rad: f64::NAN,
            reference_rad: [0.0; 2],
            estimate: None,
            forces_n: [[0.0; 2]; 3],
            modes: [
                ContactMode::Stick,
                ContactMode::Stick,
                if grasp_slip {
                    ContactMode::Slip
                } else {
                    ContactMode::Stick
                },
            ],
            slip_flag,
            failure: failure.then(|| "contact lost".to_owned()),
        }
    }

    #[test]
    fn flags_merge_into_runs_and_the_failure_names_its_reason() {
        // Slip flag on at 1.0-1.5 s and again at 2.0 s (gap 0.5 s: one run), then at 5 s.
        let flags = [1.0, 1.5, 2.0, 5.0];
        let samples: Vec<Sample> = (0..=80)
            .map(|k| {
                let t = k as f64 * 0.1;
                let on = flags.iter().any(|f| (f - t).abs() < 1e-9);
                sample(t, on, (3.0..3.35).contains(&t), t >= 7.0)
            })
            .collect();
        let trace = Trace {
            kind: TraceKind::Trial,
            scenario: Scenario::p0(),
            samples,
            pulses: vec![ForcePulse {
                body: Body::Tool,
                start_s: 2.5,
                duration_s: 0.5,
                peak_n: -1.0,
                direction: [1.0, 0.0],
                point_body_m: [0.0, -0.05],
            }],
            initial_slip_rad: Some(10f64.to_radians()),
        };
        let events = events(&trace);
        let summary: Vec<_> = events
            .iter()
            .map(|e| (e.kind, e.start_s, e.end_s, e.label.as_str()))
            .collect();
        assert_eq!(summary.len(), 6, "{summary:?}");
        assert_eq!(
            summary[0],
            (EventKind::Disturbance, 0.0, 0.0, "initial slip +10.0 deg")
        );
        assert_eq!(
            summary[1],
            (EventKind::Slip, 1.0, 2.0, "estimator slip flag")
        );
        assert_eq!(
            summary[2],
            (EventKind::Disturbance, 2.5, 3.0, "knock on tool -1.00 N")
        );
        assert_eq!(summary[3].0, EventKind::Slip);
        assert_eq!(summary[3].3, "tool slips in grasp");
        assert!((summary[3].1 - 3.0).abs() < 1e-9 && (summary[3].2 - 3.3).abs() < 1e-9);
        assert_eq!(
            summary[4],
            (EventKind::Slip, 5.0, 5.0, "estimator slip flag")
        );
        assert_eq!(
            summary[5],
            (EventKind::Failure, 7.0, 8.0, "FAILED: contact lost")
        );
    }
}
