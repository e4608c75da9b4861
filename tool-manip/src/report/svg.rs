//! A small line-plot builder that writes SVG by hand: a [`Figure`] of vertically stacked
//! [`Panel`]s, each with [`Series`] of (x, y) points, nice axes, a grid and a legend.
//!
//! Written by hand because the plots are simple and a plotting crate would be a heavy
//! dependency for them. Shared by `plan.svg` and the later simulation figures.
//!
//! ```
//! use tool_manip::report::{Figure, Panel, Series};
//! let t = [0.0, 1.0, 2.0];
//! let svg = Figure::new()
//!     .title("demo")
//!     .panel(
//!         Panel::new("angle")
//!             .x_label("t [s]")
//!             .y_label("θ [deg]")
//!             .series(Series::new("θ", t.iter().map(|&t| (t, 10.0 * t))))
//!             .series(Series::new("goal", [(0.0, 15.0), (2.0, 15.0)]).dashed()),
//!     )
//!     .to_svg();
//! assert!(svg.starts_with("<svg") && svg.contains("polyline"));
//! ```

use std::fmt::Write;
use std::path::Path;

use super::ticks::Axis;

/// Tableau 10: distinguishable colours, also in grey-scale print.
const PALETTE: [&str; 10] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];

/// Margins around each plot area, in px: room for tick labels, axis labels and the legend.
const LEFT_PX: f64 = 80.0;
const RIGHT_PX: f64 = 170.0;
const TOP_PX: f64 = 34.0;
const BOTTOM_PX: f64 = 52.0;
const FIGURE_TITLE_PX: f64 = 30.0;
/// Tick intervals asked of [`Axis::nice`].
const X_INTERVALS: usize = 8;
const Y_INTERVALS: usize = 6;

/// One line: a legend label, its points and its style.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    label: String,
    points: Vec<(f64, f64)>,
    color: Option<String>,
    dashed: bool,
}

impl Series {
    /// A solid line through `points`; non-finite points break the line.
    pub fn new(label: impl Into<String>, points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points: points.into_iter().collect(),
            color: None,
            dashed: false,
        }
    }

    /// Any SVG colour (default: the panel's next palette colour).
    pub fn color(mut self, color: impl Into<String>) -> Self {
        self.color = Some(color.into());
        self
    }

    /// Draws the line dashed (references such as a goal).
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }

    fn finite_points(&self) -> impl Iterator<Item = &(f64, f64)> {
        self.points
            .iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
    }
}

/// One plot area with its axes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Panel {
    title: String,
    x_label: String,
    y_label: String,
    x_range: Option<(f64, f64)>,
    y_range: Option<(f64, f64)>,
    series: Vec<Series>,
}

impl Panel {
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            ..Self::default()
        }
    }

    pub fn x_label(mut self, label: impl Into<String>) -> Self {
        self.x_label = label.into();
        self
    }

    pub fn y_label(mut self, label: impl Into<String>) -> Self {
        self.y_label = label.into();
        self
    }

    /// A fixed x range instead of one fitted to the data.
    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }

    /// A fixed y range instead of one fitted to the data.
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }

    pub fn series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// The fixed range if given, else nice ticks around the data.
    fn axis(&self, fixed: Option<(f64, f64)>, coord: fn(&(f64, f64)) -> f64, n: usize) -> Axis {
        if let Some((lo, hi)) = fixed {
            return Axis::fixed(lo, hi, n);
        }
        let values = self
            .series
            .iter()
            .flat_map(|s| s.finite_points().map(coord));
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        Axis::nice(lo, hi, n)
    }
}

/// Stacked panels sharing one width.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    title: Option<String>,
    width_px: f64,
    panel_height_px: f64,
    panels: Vec<Panel>,
}

impl Default for Figure {
    fn default() -> Self {
        Self::new()
    }
}

impl Figure {
    /// 960 px wide, 320 px per panel.
    pub fn new() -> Self {
        Self {
            title: None,
            width_px: 960.0,
            panel_height_px: 320.0,
            panels: Vec::new(),
        }
    }

    pub fn title(mut self, title: impl Into<String>) -> Self {
        self.title = Some(title.into());
        self
    }

    /// Overall width and the height of each panel, in px.
    pub fn size(mut self, width_px: f64, panel_height_px: f64) -> Self {
        self.width_px = width_px;
        self.panel_height_px = panel_height_px;
        self
    }

    pub fn panel(mut self, panel: Panel) -> Self {
        self.panels.push(panel);
        self
    }

    /// The whole figure as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let top = if self.title.is_some() {
            FIGURE_TITLE_PX
        } else {
            0.0
        };
        let height = top + self.panel_height_px * self.panels.len() as f64;
        let mut out = String::new();
        let _ = writeln!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{height}" viewBox="0 0 {w} {height}" font-family="sans-serif" font-size="12">"#,
            w = self.width_px
        );
        out.push_str("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
        if let Some(title) = &self.title {
            let _ = writeln!(
                out,
                r#"<text x="{}" y="20" text-anchor="middle" font-size="15" font-weight="bold">{}</text>"#,
                self.width_px / 2.0,
                escape(title)
            );
        }
        for (i, panel) in self.panels.iter().enumerate() {
            let frame = Frame {
                left: LEFT_PX,
                right: self.width_px - RIGHT_PX,
                top: top + self.panel_height_px * i as f64 + TOP_PX,
                bottom: top + self.panel_height_px * (i + 1) as f64 - BOTTOM_PX,
            };
            render_panel(&mut out, panel, &frame, i);
        }
        out.push_str("</svg>\n");
        out
    }

    /// Writes [`Self::to_svg`] to `path`.
    pub fn write(&self, path: &Path) -> std::io::Result<()> {
        std::fs::write(path, self.to_svg())
    }
}

/// The plot area of one panel, in px.
struct Frame {
    left: f64,
    right: f64,
    top: f64,
    bottom: f64,
}

fn render_panel(out: &mut String, panel: &Panel, f: &Frame, index: usize) {
    let x_axis = panel.axis(panel.x_range, |p| p.0, X_INTERVALS);
    let y_axis = panel.axis(panel.y_range, |p| p.1, Y_INTERVALS);
    let clip = format!("panel-clip-{index}");
    let _ = writeln!(
        out,
        r#"<defs><clipPath id="{clip}"><rect x="{}" y="{}" width="{}" height="{}"/></clipPath></defs>"#,
        f.left,
        f.top,
        f.right - f.left,
        f.bottom - f.top
    );
    render_axes(out, panel, f, &x_axis, &y_axis);
    let _ = writeln!(out, r#"<g clip-path="url(#{clip})" fill="none">"#);
    for (k, series) in panel.series.iter().enumerate() {
        let color = series
            .color
            .as_deref()
            .unwrap_or(PALETTE[k % PALETTE.len()]);
        render_series(out, series, color, f, &x_axis, &y_axis);
    }
    out.push_str("</g>\n");
    render_legend(out, panel, f);
}

/// Grid, frame, tick marks with labels, axis labels and the panel title.
fn render_axes(out: &mut String, panel: &Panel, f: &Frame, x: &Axis, y: &Axis) {
    for &t in &x.ticks {
        let px = x.map(t, f.left, f.right);
        let _ = writeln!(
            out,
            r##"<line x1="{px:.2}" y1="{}" x2="{px:.2}" y2="{}" stroke="#e6e6e6"/><line x1="{px:.2}" y1="{}" x2="{px:.2}" y2="{}" stroke="black"/><text x="{px:.2}" y="{}" text-anchor="middle">{}</text>"##,
            f.top,
            f.bottom,
            f.bottom,
            f.bottom + 5.0,
            f.bottom + 18.0,
            escape(&x.label(t))
        );
    }
    for &t in &y.ticks {
        let py = y.map(t, f.bottom, f.top);
        let _ = writeln!(
            out,
            r##"<line x1="{}" y1="{py:.2}" x2="{}" y2="{py:.2}" stroke="#e6e6e6"/><line x1="{}" y1="{py:.2}" x2="{}" y2="{py:.2}" stroke="black"/><text x="{}" y="{:.2}" text-anchor="end">{}</text>"##,
            f.left,
            f.right,
            f.left - 5.0,
            f.left,
            f.left - 8.0,
            py + 4.0,
            escape(&y.label(t))
        );
    }
    let (mid_x, mid_y) = ((f.left + f.right) / 2.0, (f.top + f.bottom) / 2.0);
    let _ = writeln!(
        out,
        r#"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="black"/>"#,
        f.left,
        f.top,
        f.right - f.left,
        f.bottom - f.top
    );
    let _ = writeln!(
        out,
        r#"<text x="{mid_x}" y="{}" text-anchor="middle" font-size="13" font-weight="bold">{}</text>"#,
        f.top - 10.0,
        escape(&panel.title)
    );
    let _ = writeln!(
        out,
        r#"<text x="{mid_x}" y="{}" text-anchor="middle">{}</text>"#,
        f.bottom + 38.0,
        escape(&panel.x_label)
    );
    let _ = writeln!(
        out,
        r#"<text transform="translate({} {mid_y}) rotate(-90)" text-anchor="middle">{}</text>"#,
        f.left - 55.0,
        escape(&panel.y_label)
    );
}

/// One `<polyline>` per run of finite points.
fn render_series(out: &mut String, s: &Series, color: &str, f: &Frame, x: &Axis, y: &Axis) {
    let dash = if s.dashed {
        r#" stroke-dasharray="6 4""#
    } else {
        ""
    };
    let runs = s
        .points
        .split(|(px, py)| !(px.is_finite() && py.is_finite()));
    for run in runs.filter(|run| !run.is_empty()) {
        let mut points = String::new();
        for &(px, py) in run {
            let _ = write!(
                points,
                "{:.2},{:.2} ",
                x.map(px, f.left, f.right),
                y.map(py, f.bottom, f.top)
            );
        }
        let _ = writeln!(
            out,
            r#"<polyline points="{}" stroke="{}" stroke-width="1.6"{dash}/>"#,
            points.trim_end(),
            escape(color)
        );
    }
}

/// Legend to the right of the plot area, so it never hides data.
fn render_legend(out: &mut String, panel: &Panel, f: &Frame) {
    let x0 = f.right + 12.0;
    for (k, series) in panel.series.iter().enumerate() {
        let color = series
            .color
            .as_deref()
            .unwrap_or(PALETTE[k % PALETTE.len()]);
        let y = f.top + 12.0 + 18.0 * k as f64;
        let dash = if series.dashed {
            r#" stroke-dasharray="6 4""#
        } else {
            ""
        };
        let _ = writeln!(
            out,
            r#"<line x1="{x0}" y1="{y}" x2="{}" y2="{y}" stroke="{}" stroke-width="2"{dash}/><text x="{}" y="{}">{}</text>"#,
            x0 + 24.0,
            escape(color),
            x0 + 30.0,
            y + 4.0,
            escape(&series.label)
        );
    }
}

/// Escapes text for XML content and attribute values.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn demo() -> Figure {
        Figure::new().title("a < b").panel(
            Panel::new("p")
                .x_label("t [s]")
                .y_label("y")
                .series(Series::new(
                    "one",
                    [
                        (0.0, 0.0),
                        (1.0, 2.0),
                        (f64::NAN, 1.0),
                        (2.0, 1.0),
                        (3.0, 0.0),
                    ],
                ))
                .series(
                    Series::new("ref & goal", [(0.0, 1.5), (3.0, 1.5)])
                        .dashed()
                        .color("black"),
                ),
        )
    }

    #[test]
    fn writes_one_polyline_per_finite_run_and_escapes_text() {
        let svg = demo().to_svg();
        assert!(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""));
        assert!(svg.trim_end().ends_with("</svg>"));
        assert_eq!(svg.matches("<polyline").count(), 3, "{svg}");
        assert!(svg.contains("a &lt; b") && svg.contains("ref &amp; goal"));
        assert!(svg.contains("stroke-dasharray"));
        assert!(!svg.contains("NaN"));
    }

    #[test]
    fn panels_stack_and_ticks_are_labelled() {
        let fig = demo().panel(Panel::new("second").y_range(-1.0, 1.0));
        let svg = fig.to_svg();
        assert!(svg.contains("height=\"670\""), "30 px title + 2 × 320 px");
        assert!(svg.contains(">-1.0<") || svg.contains(">-1<"), "{svg}");
        assert!(svg.contains("panel-clip-1"));
    }
}
