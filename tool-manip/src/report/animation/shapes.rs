//! The display list both renderers draw: shapes in pixel coordinates (x right, y down) with
//! colours from one fixed palette, so the GIF can be indexed without quantisation and the
//! SVG uses the very same colours.

/// Pixel position (x right, y down).
pub type Px = [f64; 2];

/// The palette (index = GIF colour index).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Color {
    Background,
    Ink,
    Floor,
    BoxFill,
    BoxEdge,
    Estimate,
    Band,
    Reference,
    Tool,
    Gripper,
    Stick,
    Slip,
    Failure,
    Disturbance,
    Muted,
    Separated,
}

pub const PALETTE: [(Color, [u8; 3]); 16] = [
    (Color::Background, [255, 255, 255]),
    (Color::Ink, [20, 20, 20]),
    (Color::Floor, [150, 140, 130]),
    (Color::BoxFill, [232, 200, 154]),
    (Color::BoxEdge, [140, 90, 40]),
    (Color::Estimate, [30, 90, 200]),
    (Color::Band, [150, 185, 240]),
    (Color::Reference, [200, 200, 200]),
    (Color::Tool, [70, 70, 80]),
    (Color::Gripper, [90, 130, 160]),
    (Color::Stick, [20, 150, 60]),
    (Color::Slip, [240, 140, 0]),
    (Color::Failure, [210, 30, 30]),
    (Color::Disturbance, [150, 40, 170]),
    (Color::Muted, [110, 110, 110]),
    (Color::Separated, [170, 170, 170]),
];

impl Color {
    pub fn rgb(self) -> [u8; 3] {
        PALETTE[self as usize].1
    }

    pub fn hex(self) -> String {
        let [r, g, b] = self.rgb();
        format!("#{r:02x}{g:02x}{b:02x}")
    }
}

/// One drawing primitive.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A closed polygon, filled and/or outlined (outline width in px).
    Polygon {
        points: Vec<Px>,
        fill: Option<Color>,
        stroke: Option<(Color, f64)>,
    },
    Polyline {
        points: Vec<Px>,
        color: Color,
        width: f64,
    },
    Disc {
        center: Px,
        radius: f64,
        color: Color,
    },
    /// Text with its top-left corner at `at`, `size` = cap height in px.
    Text {
        at: Px,
        text: String,
        color: Color,
        size: f64,
    },
}

impl Shape {
    pub fn outline(points: Vec<Px>, color: Color, width: f64) -> Self {
        Self::Polygon {
            points,
            fill: None,
            stroke: Some((color, width)),
        }
    }

    pub fn line(a: Px, b: Px, color: Color, width: f64) -> Self {
        Self::Polyline {
            points: vec![a, b],
            color,
            width,
        }
    }

    pub fn text(at: Px, text: impl Into<String>, color: Color, size: f64) -> Self {
        Self::Text {
            at,
            text: text.into(),
            color,
            size,
        }
    }

    /// An arrow from `tail` to `tip`: a shaft and a filled head (nothing if shorter than
    /// the head).
    pub fn arrow(tail: Px, tip: Px, color: Color, width: f64) -> Vec<Self> {
        let d = [tip[0] - tail[0], tip[1] - tail[1]];
        let len = d[0].hypot(d[1]);
        let head = 4.0 + 2.5 * width;
        if len < head {
            return Vec::new();
        }
        let u = [d[0] / len, d[1] / len];
        let n = [-u[1], u[0]];
        let base = [tip[0] - head * u[0], tip[1] - head * u[1]];
        let half = head * 0.45;
        vec![
            Self::line(tail, base, color, width),
            Self::Polygon {
                points: vec![
                    tip,
                    [base[0] + half * n[0], base[1] + half * n[1]],
                    [base[0] - half * n[0], base[1] - half * n[1]],
                ],
                fill: Some(color),
                stroke: None,
            },
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_is_indexed_by_the_enum() {
        for (i, (c, _)) in PALETTE.iter().enumerate() {
            assert_eq!(*c as usize, i);
        }
        assert_eq!(Color::BoxFill.hex(), "#e8c89a");
    }
}
