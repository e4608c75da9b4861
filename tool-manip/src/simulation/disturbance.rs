//! Disturbances of MODEL.md §3.6, parsed from the CLI syntax:
//!
//! - `slip:10deg` (or `slip:0.17rad`): initial in-grasp rotation θ_S0;
//! - `push:object:t=40:F=1.5[:T=0.5][:dir=0][:at=0.05,0.075]`: a force on the
//!   object, F(t) = F sin²(π(t − t_d)/T) on [t_d, t_d + T], along the world
//!   direction `dir` (degrees, 0 = +x: restoring; negative F pushes the other
//!   way), applied at `at` in Σ_O (default: the COM; `at=B`: the corner the tool pushes);
//! - `knock:tool:t=40:F=-1.0[:T=0.5][:at=0.05]`: the same profile on the tool,
//!   along the tip-plane tangent x_T (⟂ to the push), `at` metres behind the
//!   tip along the tool axis (default 0.05 m).
//!
//! Several may be combined.

use std::f64::consts::PI;
use std::ops::RangeInclusive;

use crate::plant::{Body, ExternalForce};
use crate::scenario::Scenario;

/// Largest initial in-grasp rotation: the pads still hold the tool (Table II uses ≤ 15°).
pub const MAX_SLIP_DEG: f64 = 60.0;
/// Largest pulse peak: P0's contact force bound F_max (Disturbance 2 is about 1 N).
pub const MAX_PULSE_N: f64 = 50.0;
/// Pulse durations: at least one plant step (0.05 s), so that the pulse acts at all.
pub const PULSE_DURATION_S: RangeInclusive<f64> = 0.05..=10.0;

#[derive(Clone, Debug, PartialEq)]
pub enum Disturbance {
    InitialSlip { theta_s0_rad: f64 },
    Push(ForcePulse),
}

/// A sin² force pulse on one body.
#[derive(Clone, Debug, PartialEq)]
pub struct ForcePulse {
    pub body: Body,
    pub start_s: f64,
    pub duration_s: f64,
    pub peak_n: f64,
    /// Unit direction: world frame for the object, Σ_T for the tool.
    pub direction: [f64; 2],
    /// Application point in the body frame.
    pub point_body_m: [f64; 2],
}

impl ForcePulse {
    pub fn magnitude_n(&self, time_s: f64) -> f64 {
        let u = (time_s - self.start_s) / self.duration_s;
        if (0.0..=1.0).contains(&u) {
            self.peak_n * (PI * u).sin().powi(2)
        } else {
            0.0
        }
    }

    /// The force at `time_s`, given the tool angle (for tool-frame directions).
    pub fn external_force(&self, time_s: f64, theta_t_rad: f64) -> Option<ExternalForce> {
        let f = self.magnitude_n(time_s);
        if f == 0.0 {
            return None;
        }
        let d = match self.body {
            Body::Tool => {
                let (s, c) = theta_t_rad.sin_cos();
                [
                    c * self.direction[0] - s * self.direction[1],
                    s * self.direction[0] + c * self.direction[1],
                ]
            }
            Body::Object => self.direction,
        };
        Some(ExternalForce {
            body: self.body,
            point_body_m: self.point_body_m,
            force_world_n: [f * d[0], f * d[1]],
        })
    }
}

/// A disturbance spec that cannot be parsed, with the reason.
#[derive(Clone, Debug, PartialEq)]
pub struct DisturbanceError {
    pub spec: String,
    pub reason: String,
}

impl std::fmt::Display for DisturbanceError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "disturbance `{}`: {}", self.spec, self.reason)
    }
}

impl std::error::Error for DisturbanceError {}

pub fn parse(spec: &str, s: &Scenario) -> Result<Disturbance, DisturbanceError> {
    let fail = |reason: &str| DisturbanceError {
        spec: spec.to_owned(),
        reason: reason.to_owned(),
    };
    let mut parts = spec.split(':');
    match parts.next() {
        Some("slip") => {
            let value = parts
                .next()
                .ok_or_else(|| fail("expected slip:<angle>deg"))?;
            if let Some(junk) = parts.next() {
                return Err(fail(&format!("unexpected `:{junk}` after the angle")));
            }
            let theta = parse_angle(value).ok_or_else(|| {
                fail("angle must be a finite number followed by deg or rad, e.g. 10deg")
            })?;
            if theta.to_degrees().abs() > MAX_SLIP_DEG {
                return Err(fail(&format!(
                    "|angle| must be at most {MAX_SLIP_DEG}° (the grasp holds the tool), got {:?}°",
                    theta.to_degrees()
                )));
            }
            Ok(Disturbance::InitialSlip {
                theta_s0_rad: theta,
            })
        }
        Some(kind @ ("push" | "knock")) => {
            let body = match parts.next() {
                Some("object") => Body::Object,
                Some("tool") => Body::Tool,
                _ => return Err(fail("expected push:object:... or knock:tool:...")),
            };
            let fields: Vec<&str> = parts.collect();
            pulse(kind, body, &fields, s)
                .map(Disturbance::Push)
                .map_err(|r| fail(&r))
        }
        _ => Err(fail("must start with slip:, push: or knock:")),
    }
}

fn parse_angle(value: &str) -> Option<f64> {
    let number = |v: &str| v.parse::<f64>().ok().filter(|x| x.is_finite());
    if let Some(deg) = value.strip_suffix("deg") {
        number(deg).map(f64::to_radians)
    } else {
        value.strip_suffix("rad").and_then(number)
    }
}

fn pulse(kind: &str, body: Body, fields: &[&str], s: &Scenario) -> Result<ForcePulse, String> {
    let mut p = ForcePulse {
        body,
        start_s: f64::NAN,
        duration_s: 0.5,
        peak_n: f64::NAN,
        direction: [1.0, 0.0],
        point_body_m: default_point(body, s),
    };
    let mut seen: Vec<&str> = Vec::new();
    for field in fields {
        let (key, value) = field
            .split_once('=')
            .ok_or(format!("`{field}` is not key=value"))?;
        if seen.contains(&key) {
            return Err(format!("`{key}` is given twice"));
        }
        seen.push(key);
        let num = || {
            value
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or(format!("`{key}` needs a number"))
        };
        match key {
            "t" => p.start_s = num()?,
            "F" => p.peak_n = num()?,
            "T" => p.duration_s = num()?,
            "dir" if kind == "push" => {
                let deg = num()?;
                // Far beyond a turn, sin/cos of the degrees lose every digit.
                if deg.abs() > 360.0 {
                    return Err(format!("dir = {deg:?}°: must be in [-360, 360]"));
                }
                let a = deg.to_radians();
                p.direction = [a.cos(), a.sin()];
            }
            "at" => p.point_body_m = point(value, body, s)?,
            other => {
                return Err(format!(
                    "unknown field `{other}` (t, F, T, {}at)",
                    if kind == "push" { "dir, " } else { "" }
                ))
            }
        }
    }
    if p.start_s.is_nan() || p.peak_n.is_nan() {
        return Err("needs t=<s> and F=<N>".into());
    }
    check_pulse(&p)?;
    Ok(p)
}

/// The limits of a pulse that do not depend on the run's length (see
/// [`Disturbance::check_inside`] for those that do).
fn check_pulse(p: &ForcePulse) -> Result<(), String> {
    if p.start_s < 0.0 {
        return Err(format!(
            "t = {:?} s: must be ≥ 0 (the run starts at 0)",
            p.start_s
        ));
    }
    if !(p.peak_n.abs() <= MAX_PULSE_N && p.peak_n != 0.0) {
        return Err(format!(
            "F = {:?} N: must be non-zero and at most {MAX_PULSE_N} N in size",
            p.peak_n
        ));
    }
    if !PULSE_DURATION_S.contains(&p.duration_s) {
        return Err(format!(
            "T = {:?} s: must be in [{}, {}] s (at least one plant step)",
            p.duration_s,
            PULSE_DURATION_S.start(),
            PULSE_DURATION_S.end()
        ));
    }
    Ok(())
}

impl Disturbance {
    /// Checks that the disturbance acts inside a run of `duration_s` seconds: a pulse must
    /// start and end before the run does (one at t = 1e9 would silently do nothing).
    pub(crate) fn check_inside(&self, duration_s: f64) -> Result<(), String> {
        match self {
            Disturbance::InitialSlip { .. } => Ok(()),
            Disturbance::Push(p) if p.start_s + p.duration_s <= duration_s => Ok(()),
            Disturbance::Push(p) => Err(format!(
                "the pulse at t = {:?} s lasting {:?} s ends after the run ({duration_s} s)",
                p.start_s, p.duration_s
            )),
        }
    }
}

fn tool_axis(s: &Scenario) -> [f64; 2] {
    let [x, y] = s.tool.grasp_m;
    let n = x.hypot(y).max(1e-12);
    [x / n, y / n]
}

/// Where a knock acts when the spec has no `at`: this far behind the tip (m).
const DEFAULT_KNOCK_AT_M: f64 = 0.05;

fn default_point(body: Body, s: &Scenario) -> [f64; 2] {
    match body {
        Body::Tool => {
            // 5 cm behind the tip, or the stick's end on a shorter tool.
            let (a, d) = (tool_axis(s), DEFAULT_KNOCK_AT_M.min(s.tool.length_m));
            [d * a[0], d * a[1]]
        }
        Body::Object => s.object.com_m,
    }
}

/// The application point: on the tool's axis between tip and end, or on or inside the box
/// (`B` = the pushed corner (w, h)).
fn point(value: &str, body: Body, s: &Scenario) -> Result<[f64; 2], String> {
    if body == Body::Object && value == "B" {
        return Ok([s.object.width_m, s.object.height_m]);
    }
    let nums: Result<Vec<f64>, _> = value.split(',').map(str::parse::<f64>).collect();
    let nums = nums.map_err(|_| "`at` needs numbers".to_owned())?;
    let (w, h, length) = (s.object.width_m, s.object.height_m, s.tool.length_m);
    match (body, nums.as_slice()) {
        (Body::Tool, [d]) if (0.0..=length).contains(d) => {
            let a = tool_axis(s);
            Ok([d * a[0], d * a[1]])
        }
        (Body::Tool, [d]) => Err(format!(
            "`at` = {d:?}: must be in [0, {length}] m behind the tip (tool.length_m)"
        )),
        (Body::Object, [x, y]) if (0.0..=w).contains(x) && (0.0..=h).contains(y) => Ok([*x, *y]),
        (Body::Object, [x, y]) => Err(format!(
            "`at` = ({x:?}, {y:?}): must lie on the box, [0, {w}] × [0, {h}] m in Σ_O"
        )),
        _ => Err("`at` is <d> behind the tip for the tool, <x>,<y> in Σ_O for the object".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_documented_forms() {
        let s = Scenario::p0();
        assert_eq!(
            parse("slip:10deg", &s).unwrap(),
            Disturbance::InitialSlip {
                theta_s0_rad: 10f64.to_radians()
            }
        );
        assert_eq!(
            parse("slip:-0.1rad", &s).unwrap(),
            Disturbance::InitialSlip { theta_s0_rad: -0.1 }
        );
        let Disturbance::Push(p) = parse("push:object:t=40:F=3", &s).unwrap() else {
            panic!()
        };
        assert_eq!(
            (p.start_s, p.peak_n, p.point_body_m),
            (40.0, 3.0, s.object.com_m)
        );
        assert!((p.magnitude_n(40.25) - 3.0).abs() < 1e-12);
        assert_eq!(p.magnitude_n(39.9), 0.0);
        let Disturbance::Push(k) = parse("knock:tool:t=150:F=-1.0:T=0.5:at=0.08", &s).unwrap()
        else {
            panic!()
        };
        assert!(
            (k.point_body_m[1] + 0.08).abs() < 1e-12,
            "{:?}",
            k.point_body_m
        );
        for bad in [
            "slip:10",
            "push:table:t=1:F=1",
            "push:object:F=1",
            "knock:tool:t=1:F=x",
            "push:object:t=1:F=1:T=0",
            "wobble",
            "slip:10deg:junk",
            "slip:1e9deg",
            "push:object:t=10:F=1:at=nan,nan",
            "push:object:t=10:F=1:at=inf,0",
            "push:object:t=10:F=1:at=0.5,0.05",
            "knock:tool:t=10:F=1:at=nan",
            "knock:tool:t=10:F=1:at=2",
            "push:object:t=-5:F=1",
            "push:object:t=5:F=1e300",
            "push:object:t=5:F=0",
            "push:object:t=5:F=1:T=1e-300",
            "push:object:t=5:F=1:t=6",
            "push:object:t=1:F=1:dir=1e308",
            "push:object:t=1:F=1:dir=-361",
        ] {
            assert!(parse(bad, &s).is_err(), "{bad}");
        }
        let late = parse("push:object:t=1e9:F=1", &s).unwrap();
        assert!(late.check_inside(200.0).is_err());
        assert_eq!(
            parse("push:object:t=199.5:F=1", &s)
                .unwrap()
                .check_inside(200.0),
            Ok(())
        );
        assert!(parse("push:object:t=199.6:F=1", &s)
            .unwrap()
            .check_inside(200.0)
            .is_err());
    }
}
