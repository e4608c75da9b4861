//! Trace → frames: the background (floor, θ_S timeline) and, per frame, the bodies to scale
//! from the plant's own polygons, the estimator's ghost box with its 95 % band, the faint
//! reference pose, contact points with force arrows, the disturbance, clock and events.

use crate::planar::{add, rotate, Vec2};
use crate::plant::{Body, ContactMode, Polygon};
use crate::scenario::Scenario;

use super::error::AnimationError;
use super::events::{events, Event, EventKind};
use super::layout::{frame_times, Timeline, View, HEADER_PX, STRIP_PX};
use super::shapes::{Color, Px, Shape};
use super::trace::{Sample, Trace, TraceKind};

/// Finger thickness beside the tool and palm depth behind the pads (m): drawing only, the
/// plant's gripper is a pose.
const FINGER_M: f64 = 0.006;
/// The largest force of the trial is drawn this long, as a fraction of the scene's size.
const ARROW_FRACTION: f64 = 0.18;
const HEADER_TEXT: f64 = 14.0;
const SMALL_TEXT: f64 = 7.0;

/// How to sample and size the replay.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnimationOptions {
    /// Frames per second of playback.
    pub fps: f64,
    /// Simulated seconds per second of playback.
    pub speed: f64,
    pub width: u32,
    pub height: u32,
}

impl Default for AnimationOptions {
    /// 10 frames a second at 20× speed: a frame every 2 simulated seconds, 10 s for P0.
    fn default() -> Self {
        Self {
            fps: 10.0,
            speed: 20.0,
            width: 640,
            height: 520,
        }
    }
}

impl AnimationOptions {
    pub fn validate(&self) -> Result<(), AnimationError> {
        let positive = |name, v: f64, max: f64| {
            if v.is_finite() && v > 0.0 && v <= max {
                Ok(())
            } else {
                Err(AnimationError::Option {
                    name,
                    reason: format!("{v} must be in (0, {max}]"),
                })
            }
        };
        positive("--fps", self.fps, 100.0)?;
        positive("--speed", self.speed, 1e4)?;
        for (name, v) in [("--width", self.width), ("--height", self.height)] {
            if !(200..=4000).contains(&v) {
                return Err(AnimationError::Option {
                    name,
                    reason: format!("{v} px must be in 200..=4000"),
                });
            }
        }
        if f64::from(self.height) < HEADER_PX + STRIP_PX + 100.0 {
            return Err(AnimationError::Option {
                name: "--height",
                reason: "too small for the header and the timeline".into(),
            });
        }
        Ok(())
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub t_s: f64,
    pub shapes: Vec<Shape>,
}

/// A replay ready to render: the same display lists go to the GIF and the HTML page.
#[derive(Clone, Debug)]
pub struct Animation {
    pub width: u32,
    pub height: u32,
    pub options: AnimationOptions,
    pub view: View,
    pub timeline: Timeline,
    pub background: Vec<Shape>,
    pub frames: Vec<Frame>,
    pub events: Vec<Event>,
    /// Arrow length per newton (px/N).
    pub px_per_n: f64,
}

/// The drawn bodies, in their own frames: the plant's polygons and the gripper fingers.
struct Bodies {
    object: Polygon,
    tool: Polygon,
    fingers: [Polygon; 3],
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon {
    Polygon {
        vertices: [[x0, y0], [x1, y0], [x1, y1], [x0, y1]],
    }
}

impl Bodies {
    fn new(s: &Scenario) -> Result<Self, AnimationError> {
        let t = &s.tool;
        let tool = Polygon::tool(&s.tool_geometry()).map_err(AnimationError::ToolShape)?;
        // Σ_G: y_G along the tool axis towards the tip; pads of length ℓ_C either side.
        let (half, pad) = (t.tip_width_m / 2.0, t.pad_length_m / 2.0);
        Ok(Self {
            object: Polygon::object(s.object.width_m, s.object.height_m),
            tool,
            fingers: [
                rect(half, -pad, half + FINGER_M, pad),
                rect(-half - FINGER_M, -pad, -half, pad),
                rect(-half - FINGER_M, -pad - FINGER_M, half + FINGER_M, -pad),
            ],
        })
    }

    fn object_at(&self, pose: [f64; 3]) -> Vec<Vec2> {
        self.object.world(pose).to_vec()
    }

    fn tool_at(&self, pose: [f64; 3]) -> Vec<Vec2> {
        self.tool.world(pose).to_vec()
    }
}

fn bounds(points: impl Iterator<Item = Vec2>) -> [f64; 4] {
    points.fold(
        [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ],
        |b, p| {
            [
                b[0].min(p[0]),
                b[1].min(p[1]),
                b[2].max(p[0]),
                b[3].max(p[1]),
            ]
        },
    )
}

fn to_world(pose: [f64; 3], v: Vec2) -> Vec2 {
    add([pose[0], pose[1]], rotate(pose[2], v))
}

impl Animation {
    pub fn build(trace: &Trace, options: &AnimationOptions) -> Result<Self, AnimationError> {
        options.validate()?;
        let bodies = Bodies::new(&trace.scenario)?;
        let (w, h) = (f64::from(options.width), f64::from(options.height));
        let floor_y = trace.scenario.object.pivot_m[1];
        let world = bounds(trace.samples.iter().flat_map(|s| {
            let mut pts = bodies.object_at(s.object_pose);
            pts.extend(bodies.tool_at(s.tool_pose));
            pts.push([s.object_pose[0], floor_y]);
            pts
        }));
        let view = View::fit(world, [0.0, HEADER_PX, w, h - STRIP_PX]);
        let timeline = timeline(trace, w, h);
        let max_force = trace
            .samples
            .iter()
            .flat_map(|s| s.forces_n.iter().map(|f| f[0].hypot(f[1])))
            .filter(|f| f.is_finite())
            .fold(1e-6, f64::max);
        let scene_px = (world[2] - world[0]).max(world[3] - world[1]) * view.px_per_m;
        let px_per_n = ARROW_FRACTION * scene_px / max_force;
        let events = events(trace);
        let mut animation = Self {
            width: options.width,
            height: options.height,
            options: *options,
            view,
            timeline,
            background: Vec::new(),
            frames: Vec::new(),
            events,
            px_per_n,
        };
        animation.background = animation.background_shapes(trace, floor_y);
        let step = options.speed / options.fps;
        check_frame_count(trace.end_s() - trace.start_s(), options)?;
        animation.frames = frame_times(trace.start_s(), trace.end_s(), step)
            .into_iter()
            .map(|t| Frame {
                t_s: t,
                shapes: animation.frame_shapes(trace, &bodies, t),
            })
            .collect();
        Ok(animation)
    }

    /// Seconds of playback per frame.
    pub fn frame_delay_s(&self) -> f64 {
        1.0 / self.options.fps
    }

    fn background_shapes(&self, trace: &Trace, floor_y: f64) -> Vec<Shape> {
        let w = f64::from(self.width);
        let y = self.view.px([0.0, floor_y])[1];
        let mut out = vec![Shape::Polygon {
            points: vec![[0.0, y], [w, y], [w, y + 6.0], [0.0, y + 6.0]],
            fill: Some(Color::Floor),
            stroke: None,
        }];
        out.extend(self.timeline_shapes(trace));
        out
    }

    fn timeline_shapes(&self, trace: &Trace) -> Vec<Shape> {
        let tl = &self.timeline;
        let [l, t, r, b] = tl.area;
        let mut out = vec![Shape::outline(
            vec![[l, t], [r, t], [r, b], [l, b]],
            Color::Muted,
            1.0,
        )];
        out.push(Shape::line(
            [l, tl.y(0.0)],
            [r, tl.y(0.0)],
            Color::Reference,
            1.0,
        ));
        for e in &self.events {
            let color = event_color(e.kind);
            let (x0, x1) = (tl.x(e.start_s), tl.x(e.end_s).max(tl.x(e.start_s) + 1.0));
            if e.kind == EventKind::Failure {
                out.push(Shape::line([x0, t], [x0, b], color, 2.0));
            } else {
                // Disturbances on the top lane, slips below them.
                let y = if e.kind == EventKind::Slip {
                    t + 6.0
                } else {
                    t
                };
                out.push(Shape::Polygon {
                    points: vec![[x0, y], [x1, y], [x1, y + 5.0], [x0, y + 5.0]],
                    fill: Some(color),
                    stroke: None,
                });
            }
        }
        let series = |f: fn(&Sample) -> f64| segments(trace, tl, f);
        for points in series(|s| s.theta_s_meas_rad.to_degrees()) {
            out.push(Shape::Polyline {
                points,
                color: Color::Band,
                width: 1.5,
            });
        }
        for points in series(|s| s.theta_s_rad.to_degrees()) {
            out.push(Shape::Polyline {
                points,
                color: Color::Ink,
                width: 1.5,
            });
        }
        let [v0, v1] = tl.value_range_deg;
        let label = |y, text: String| Shape::text([4.0, y], text, Color::Muted, SMALL_TEXT);
        out.push(label(t, format!("{v1:+.1}")));
        out.push(label(b - SMALL_TEXT, format!("{v0:+.1}")));
        out.push(Shape::text(
            [l, t - SMALL_TEXT - 4.0],
            format!(
                "{}: theta_S true (black), measured (blue), deg; {:.0}-{:.0} s",
                match trace.kind {
                    TraceKind::Plan => "plan",
                    TraceKind::Trial => "trial",
                },
                tl.t_range_s[0],
                tl.t_range_s[1]
            ),
            Color::Muted,
            SMALL_TEXT,
        ));
        out
    }

    fn frame_shapes(&self, trace: &Trace, bodies: &Bodies, t: f64) -> Vec<Shape> {
        let s = trace.at(t);
        let v = &self.view;
        let px = |pts: Vec<Vec2>| pts.into_iter().map(|p| v.px(p)).collect::<Vec<Px>>();
        let mut out = Vec::new();
        if trace.kind == TraceKind::Trial {
            out.extend(self.reference_shapes(trace, bodies, s));
        }
        out.push(Shape::Polygon {
            points: px(bodies.object_at(s.object_pose)),
            fill: Some(Color::BoxFill),
            stroke: Some((Color::BoxEdge, 2.0)),
        });
        if let Some(e) = &s.estimate {
            out.extend(self.estimate_shapes(trace, e));
        }
        out.push(Shape::Polygon {
            points: px(bodies.tool_at(s.tool_pose)),
            fill: Some(Color::Tool),
            stroke: None,
        });
        for finger in &bodies.fingers {
            out.push(Shape::Polygon {
                points: px(finger.world(s.gripper_pose).to_vec()),
                fill: Some(Color::Gripper),
                stroke: None,
            });
        }
        out.extend(self.contact_shapes(bodies, s));
        out.extend(self.disturbance_shapes(trace, s, t));
        out.extend(self.header_shapes(trace, s, t));
        let tl = &self.timeline;
        let x = tl.x(t);
        out.push(Shape::line(
            [x, tl.area[1]],
            [x, tl.area[3]],
            Color::Failure,
            1.0,
        ));
        out.push(Shape::Disc {
            center: [x, tl.y(s.theta_s_rad.to_degrees())],
            radius: 3.0,
            color: Color::Ink,
        });
        out
    }

    /// The plan's pose at this time, faint: box at θ̄_O on the nominal pivot, tool at
    /// θ̄_T = θ̄_G + γ_T (θ_S = 0 in the plan) with its tip on the reference B.
    fn reference_shapes(&self, trace: &Trace, bodies: &Bodies, s: &Sample) -> Vec<Shape> {
        let sc = &trace.scenario;
        let pivot = sc.object.pivot_m;
        let pose = [pivot[0], pivot[1], s.reference_rad[0]];
        let b = to_world(pose, [sc.object.width_m, sc.object.height_m]);
        let tool = [b[0], b[1], s.reference_rad[1] + sc.tool.gamma_rad];
        let px = |pts: Vec<Vec2>| pts.into_iter().map(|p| self.view.px(p)).collect();
        vec![
            Shape::outline(px(bodies.object_at(pose)), Color::Reference, 1.5),
            Shape::outline(px(bodies.tool_at(tool)), Color::Reference, 1.5),
        ]
    }

    /// The estimator's box as an outline, and the arc its corner B̂ sweeps over
    /// θ̂_O ± 1.96 σ (the 95 % band).
    fn estimate_shapes(&self, trace: &Trace, e: &super::trace::EstimatedBox) -> Vec<Shape> {
        let floor = trace.scenario.object.pivot_m[1];
        let pose = [e.pivot_x_m, floor, e.theta_o_rad];
        let ghost = Polygon::object(e.size_m[0], e.size_m[1]).world(pose);
        let half = 1.96 * e.theta_o_std_rad;
        let arc: Vec<Px> = (0..=16)
            .map(|i| {
                let a = e.theta_o_rad - half + 2.0 * half * f64::from(i) / 16.0;
                self.view.px(to_world([e.pivot_x_m, floor, a], e.size_m))
            })
            .collect();
        vec![
            Shape::Polyline {
                points: arc,
                color: Color::Band,
                width: 5.0,
            },
            Shape::outline(
                ghost.iter().map(|p| self.view.px(*p)).collect(),
                Color::Estimate,
                1.5,
            ),
        ]
    }

    fn contact_shapes(&self, bodies: &Bodies, s: &Sample) -> Vec<Shape> {
        let corners = bodies.object.world(s.object_pose);
        let points = [
            corners[0],
            corners[2],
            [s.gripper_pose[0], s.gripper_pose[1]],
        ];
        let mut out = Vec::new();
        for (k, (p, name)) in points.iter().zip(["A", "B", "C"]).enumerate() {
            let at = self.view.px(*p);
            let f = s.forces_n[k];
            let d = [self.px_per_n * f[0], -self.px_per_n * f[1]];
            let color = mode_color(s.modes[k]);
            // The force on the object at B is drawn pushing into B, along the tool.
            let (tail, tip) = if k == 1 {
                ([at[0] - d[0], at[1] - d[1]], at)
            } else {
                (at, [at[0] + d[0], at[1] + d[1]])
            };
            out.extend(Shape::arrow(tail, tip, color, 2.5));
            out.push(Shape::Disc {
                center: at,
                radius: 3.5,
                color: Color::Ink,
            });
            out.push(Shape::text(
                [at[0] + 6.0, at[1] + 4.0],
                name,
                Color::Ink,
                SMALL_TEXT,
            ));
        }
        out
    }

    fn disturbance_shapes(&self, trace: &Trace, s: &Sample, t: f64) -> Vec<Shape> {
        let mut out = Vec::new();
        for p in &trace.pulses {
            if let Some(f) = p.external_force(t, s.tool_pose[2]) {
                let pose = match f.body {
                    Body::Tool => s.tool_pose,
                    Body::Object => s.object_pose,
                };
                let at = self.view.px(to_world(pose, f.point_body_m));
                let d = [
                    self.px_per_n * f.force_world_n[0],
                    -self.px_per_n * f.force_world_n[1],
                ];
                out.extend(Shape::arrow(
                    [at[0] - d[0], at[1] - d[1]],
                    at,
                    Color::Disturbance,
                    3.0,
                ));
            }
        }
        out
    }

    fn header_shapes(&self, trace: &Trace, s: &Sample, t: f64) -> Vec<Shape> {
        let mut out = vec![Shape::text(
            [8.0, 6.0],
            format!(
                "t = {t:.1} s / {:.0} s  theta_O = {:.1} deg",
                trace.end_s(),
                s.object_pose[2].to_degrees()
            ),
            Color::Ink,
            HEADER_TEXT,
        )];
        // One line: the failure once it has happened, else a disturbance while it lasts, else
        // the latest slip (each lingers 2 s after its end so a frame can catch it).
        let started = |e: &&Event| e.start_s <= t + 1e-9;
        let lasting = |e: &&Event| e.kind == EventKind::Failure || t <= e.end_s + 2.0;
        let current = [EventKind::Failure, EventKind::Disturbance, EventKind::Slip]
            .into_iter()
            .find_map(|kind| {
                self.events
                    .iter()
                    .rev()
                    .filter(started)
                    .filter(lasting)
                    .find(|e| e.kind == kind)
            });
        if let Some(e) = current {
            out.push(Shape::text(
                [8.0, 26.0],
                format!("{:.1} s {}", e.start_s, e.label),
                event_color(e.kind),
                HEADER_TEXT,
            ));
        }
        out
    }
}

fn mode_color(mode: ContactMode) -> Color {
    match mode {
        ContactMode::Stick => Color::Stick,
        ContactMode::Slip => Color::Slip,
        ContactMode::Separated => Color::Separated,
    }
}

fn event_color(kind: EventKind) -> Color {
    match kind {
        EventKind::Disturbance => Color::Disturbance,
        EventKind::Slip => Color::Slip,
        EventKind::Failure => Color::Failure,
    }
}

fn timeline(trace: &Trace, w: f64, h: f64) -> Timeline {
    let values = trace
        .samples
        .iter()
        .flat_map(|s| [s.theta_s_rad, s.theta_s_meas_rad])
        .filter(|v| v.is_finite())
        .map(f64::to_degrees);
    let (lo, hi) = values.fold((-1.0f64, 1.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let pad = 0.1 * (hi - lo);
    Timeline {
        area: [40.0, h - STRIP_PX + 22.0, w - 12.0, h - 8.0],
        t_range_s: [trace.start_s(), trace.end_s()],
        value_range_deg: [lo - pad, hi + pad],
    }
}

/// Polylines of `f` over the trace, one point per timeline pixel at most, broken at NaN.
fn segments(trace: &Trace, tl: &Timeline, f: fn(&Sample) -> f64) -> Vec<Vec<Px>> {
    let mut out: Vec<Vec<Px>> = vec![Vec::new()];
    let mut last_x = f64::NEG_INFINITY;
    for s in &trace.samples {
        let value = f(s);
        if !value.is_finite() {
            if out.last().is_some_and(|l| !l.is_empty()) {
                out.push(Vec::new());
            }
            continue;
        }
        let x = tl.x(s.t_s);
        if x - last_x >= 1.0 {
            out.last_mut().expect("never empty").push([x, tl.y(value)]);
            last_x = x;
        }
    }
    out.retain(|l| l.len() >= 2);
    out
}

/// Most frames a replay may have: 10⁴ frames are 1000 s of playback at 10 fps, and each
/// frame is kept in memory until the GIF is written.
pub const MAX_FRAMES: f64 = 1e4;

/// Refuses a replay whose frame count (span × fps / speed) is above [`MAX_FRAMES`], before
/// any frame is built: a tiny `--speed` or a trace spanning 1e308 s would exhaust memory.
fn check_frame_count(span_s: f64, options: &AnimationOptions) -> Result<(), AnimationError> {
    let frames = span_s * options.fps / options.speed;
    if frames.is_finite() && frames <= MAX_FRAMES {
        return Ok(());
    }
    Err(AnimationError::Option {
        name: "--speed",
        reason: format!(
            "{} s of replay at --speed {} and --fps {} is {frames:.3e} frames, above {MAX_FRAMES}; raise --speed",
            span_s, options.speed, options.fps
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::testing::p0_reference;
    use crate::planner::Plan;
    use crate::report::{plan_csv, plan_json};

    /// P0's reference plan written as `plan` would, read back as a trace.
    /// `name` keeps the directories of tests running in parallel apart.
    fn p0_trace(name: &str) -> Trace {
        let dir =
            std::env::temp_dir().join(format!("tool-manip-anim-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let plan = Plan {
            knots: p0_reference(),
            knot_period_s: 1.25,
            objective: 0.0,
            tracking_cost: 0.0,
            force_cost: 0.0,
            status: ipopt::Status::SolveSucceeded,
            iterations: 0,
            solve_time_s: 0.0,
            max_equality_residual: 0.0,
            max_inequality_violation: 0.0,
            stats: Default::default(),
        };
        std::fs::write(dir.join("plan.csv"), plan_csv(&plan)).unwrap();
        std::fs::write(dir.join("plan.json"), plan_json(&plan, &Scenario::p0())).unwrap();
        let trace = Trace::load(&dir).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        trace
    }

    #[test]
    fn plan_frames_put_the_tool_tip_on_b_and_the_box_to_scale() {
        let trace = p0_trace("frames");
        assert_eq!(trace.kind, TraceKind::Plan);
        assert_eq!(trace.samples.len(), 161);
        let a = Animation::build(&trace, &AnimationOptions::default()).unwrap();
        // A frame every 2 s over 0..200 s, the last at 200 s.
        assert_eq!(a.frames.len(), 101);
        assert_eq!(a.frames[100].t_s, 200.0);
        let last = &trace.samples[160];
        // The knot's tool tip c is the box's corner B (the planner's kinematics).
        let b = to_world(last.object_pose, [0.10, 0.15]);
        assert!((b[0] - last.tool_pose[0]).abs() < 1e-12);
        assert!((b[1] - last.tool_pose[1]).abs() < 1e-12);
        // The last frame's box is the plant's rectangle at θ_O(200 s) ≈ 60°, in pixels.
        let Shape::Polygon { points, .. } = &a.frames[100].shapes[0] else {
            panic!("the box comes first in a plan frame");
        };
        let expected: Vec<Px> = Polygon::object(0.10, 0.15)
            .world(last.object_pose)
            .iter()
            .map(|p| a.view.px(*p))
            .collect();
        assert_eq!(points, &expected);
        let edge = (points[1][0] - points[0][0]).hypot(points[1][1] - points[0][1]);
        assert!((edge - 0.10 * a.view.px_per_m).abs() < 1e-9);
        assert!((last.object_pose[2].to_degrees() - 60.0).abs() < 0.5);
    }

    #[test]
    fn bad_options_name_the_flag() {
        let trace = p0_trace("options");
        for (options, flag) in [
            (
                AnimationOptions {
                    fps: 0.0,
                    ..Default::default()
                },
                "--fps",
            ),
            (
                AnimationOptions {
                    speed: f64::NAN,
                    ..Default::default()
                },
                "--speed",
            ),
            (
                AnimationOptions {
                    width: 10,
                    ..Default::default()
                },
                "--width",
            ),
            // 200 s at 1e-9 s per second of playback: 2e12 frames, refused before any.
            (
                AnimationOptions {
                    speed: 1e-9,
                    ..Default::default()
                },
                "--speed",
            ),
        ] {
            let e = Animation::build(&trace, &options).err().unwrap();
            assert!(
                e.is_invalid_input() && e.to_string().starts_with(flag),
                "{e}"
            );
        }
    }
}
