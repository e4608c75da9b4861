//! A small rasteriser on an indexed canvas (one palette index per pixel): filled polygons
//! (scanline, even-odd), thick polylines as quads with round joins, discs and bitmap text.
//! No anti-aliasing: the GIF is indexed anyway, and edges stay exact for the pixel tests.

use super::font::{glyph, GLYPH_H, GLYPH_W};
use super::shapes::{Color, Px, Shape};

#[derive(Clone, Debug, PartialEq)]
pub struct Canvas {
    pub width: usize,
    pub height: usize,
    pub pixels: Vec<u8>,
}

impl Canvas {
    pub fn new(width: usize, height: usize, background: Color) -> Self {
        Self {
            width,
            height,
            pixels: vec![background as u8; width * height],
        }
    }

    pub fn get(&self, x: usize, y: usize) -> u8 {
        self.pixels[y * self.width + x]
    }

    pub fn draw(&mut self, shape: &Shape) {
        match shape {
            Shape::Polygon {
                points,
                fill,
                stroke,
            } => {
                if let Some(c) = fill {
                    self.fill_polygon(points, *c);
                }
                if let Some((c, w)) = stroke {
                    let mut closed = points.clone();
                    closed.extend(points.first().copied());
                    self.polyline(&closed, *c, *w);
                }
            }
            Shape::Polyline {
                points,
                color,
                width,
            } => self.polyline(points, *color, *width),
            Shape::Disc {
                center,
                radius,
                color,
            } => self.disc(*center, *radius, *color),
            Shape::Text {
                at,
                text,
                color,
                size,
            } => self.text(*at, text, *color, *size),
        }
    }

    /// Even-odd fill sampled at pixel centres.
    pub fn fill_polygon(&mut self, points: &[Px], color: Color) {
        if points.len() < 3 {
            return;
        }
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p[1]), hi.max(p[1]))
            });
        let y0 = (lo - 0.5).ceil().max(0.0) as usize;
        let y1 = ((hi - 0.5).floor()).min(self.height as f64 - 1.0);
        if y1 < 0.0 {
            return;
        }
        let mut xs = Vec::with_capacity(8);
        for y in y0..=y1 as usize {
            let yc = y as f64 + 0.5;
            xs.clear();
            for (i, a) in points.iter().enumerate() {
                let b = points[(i + 1) % points.len()];
                if (a[1] <= yc) != (b[1] <= yc) {
                    xs.push(a[0] + (yc - a[1]) / (b[1] - a[1]) * (b[0] - a[0]));
                }
            }
            xs.sort_by(f64::total_cmp);
            for pair in xs.chunks_exact(2) {
                self.span(y, pair[0], pair[1], color);
            }
        }
    }

    /// Pixels whose centre lies in [x0, x1] on row y.
    fn span(&mut self, y: usize, x0: f64, x1: f64, color: Color) {
        let a = (x0 - 0.5).ceil().max(0.0);
        let b = (x1 - 0.5).floor().min(self.width as f64 - 1.0);
        if b < a {
            return;
        }
        let row = y * self.width;
        self.pixels[row + a as usize..=row + b as usize].fill(color as u8);
    }

    pub fn polyline(&mut self, points: &[Px], color: Color, width: f64) {
        let half = (width / 2.0).max(0.5);
        for pair in points.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let d = [b[0] - a[0], b[1] - a[1]];
            let len = d[0].hypot(d[1]);
            if len < 1e-9 {
                continue;
            }
            let n = [-d[1] / len * half, d[0] / len * half];
            self.fill_polygon(
                &[
                    [a[0] + n[0], a[1] + n[1]],
                    [b[0] + n[0], b[1] + n[1]],
                    [b[0] - n[0], b[1] - n[1]],
                    [a[0] - n[0], a[1] - n[1]],
                ],
                color,
            );
        }
        if width >= 2.0 {
            for p in points {
                self.disc(*p, half, color);
            }
        }
    }

    pub fn disc(&mut self, c: Px, r: f64, color: Color) {
        let y0 = (c[1] - r).floor().max(0.0) as usize;
        let y1 = (c[1] + r).ceil().min(self.height as f64 - 1.0);
        if y1 < 0.0 {
            return;
        }
        for y in y0..=y1 as usize {
            let dy = y as f64 + 0.5 - c[1];
            if dy.abs() <= r {
                let dx = (r * r - dy * dy).sqrt();
                self.span(y, c[0] - dx, c[0] + dx, color);
            }
        }
    }

    /// Bitmap text, each font pixel a square of `round(size / 7)` px.
    pub fn text(&mut self, at: Px, text: &str, color: Color, size: f64) {
        let scale = (size / GLYPH_H as f64).round().max(1.0) as usize;
        let (x0, y0) = (at[0].round() as i64, at[1].round() as i64);
        for (i, c) in text.chars().enumerate() {
            let gx = x0 + (i * (GLYPH_W + 1) * scale) as i64;
            for (row, bits) in glyph(c).iter().enumerate() {
                for col in 0..GLYPH_W {
                    if bits & (0x10 >> col) != 0 {
                        let x = gx + (col * scale) as i64;
                        let y = y0 + (row * scale) as i64;
                        self.block(x, y, scale, color);
                    }
                }
            }
        }
    }

    fn block(&mut self, x: i64, y: i64, size: usize, color: Color) {
        for yy in y.max(0)..(y + size as i64).min(self.height as i64) {
            for xx in x.max(0)..(x + size as i64).min(self.width as i64) {
                self.pixels[yy as usize * self.width + xx as usize] = color as u8;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_fills_exactly_its_pixels() {
        let mut c = Canvas::new(10, 10, Color::Background);
        c.fill_polygon(
            &[[2.0, 2.0], [6.0, 2.0], [6.0, 5.0], [2.0, 5.0]],
            Color::Ink,
        );
        let filled = c.pixels.iter().filter(|&&p| p == Color::Ink as u8).count();
        assert_eq!(filled, 4 * 3);
        assert_eq!(c.get(2, 2), Color::Ink as u8);
        assert_eq!(c.get(6, 2), Color::Background as u8);
    }

    #[test]
    fn shapes_off_the_canvas_are_clipped() {
        let mut c = Canvas::new(8, 8, Color::Background);
        c.fill_polygon(&[[-5.0, -5.0], [20.0, -5.0], [20.0, 20.0]], Color::Ink);
        c.disc([-10.0, -10.0], 3.0, Color::Ink);
        c.text([6.0, 6.0], "88", Color::Ink, 14.0);
        c.polyline(&[[-3.0, 4.0], [30.0, 4.0]], Color::Slip, 3.0);
        assert_eq!(c.get(4, 4), Color::Slip as u8);
    }

    #[test]
    fn disc_area_is_close_to_pi_r_squared() {
        let mut c = Canvas::new(40, 40, Color::Background);
        c.disc([20.0, 20.0], 10.0, Color::Ink);
        let n = c.pixels.iter().filter(|&&p| p != 0).count() as f64;
        assert!((n - std::f64::consts::PI * 100.0).abs() < 15.0, "{n}");
    }
}
