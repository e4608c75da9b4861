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
