//! Where things go on the canvas: a header for the clock and events, the scene fitted to
//! scale (one uniform metres → pixels factor, y up), and a θ_S timeline strip at the bottom.

use super::shapes::Px;

pub const HEADER_PX: f64 = 46.0;
pub const STRIP_PX: f64 = 96.0;
/// Free space around the scene's bounding box, as a fraction of its larger side.
const MARGIN: f64 = 0.06;

/// Σ_W → pixels: uniform scale, y flipped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    pub px_per_m: f64,
    /// Pixel position of the world origin.
    pub origin_px: Px,
}

impl View {
    /// Fits the world box `[x_min, y_min, x_max, y_max]` into the pixel rectangle
    /// `[left, top, right, bottom]`, centred.
    pub fn fit(world: [f64; 4], area: [f64; 4]) -> Self {
        let [x0, y0, x1, y1] = world;
        let pad = MARGIN * (x1 - x0).max(y1 - y0).max(1e-3);
        let (x0, y0, x1, y1) = (x0 - pad, y0 - pad, x1 + pad, y1 + pad);
        let [left, top, right, bottom] = area;
        let px_per_m = ((right - left) / (x1 - x0)).min((bottom - top) / (y1 - y0));
        let cx = (left + right) / 2.0 - px_per_m * (x0 + x1) / 2.0;
        let cy = (top + bottom) / 2.0 + px_per_m * (y0 + y1) / 2.0;
        Self {
            px_per_m,
            origin_px: [cx, cy],
        }
    }

    pub fn px(&self, p: [f64; 2]) -> Px {
        [
            self.origin_px[0] + self.px_per_m * p[0],
            self.origin_px[1] - self.px_per_m * p[1],
        ]
    }
}

/// The timeline strip: time → x, θ_S in degrees → y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timeline {
    /// `[left, top, right, bottom]` of the plot area in px.
    pub area: [f64; 4],
    pub t_range_s: [f64; 2],
    pub value_range_deg: [f64; 2],
}

impl Timeline {
    pub fn x(&self, t_s: f64) -> f64 {
        let [t0, t1] = self.t_range_s;
        let u = if t1 > t0 { (t_s - t0) / (t1 - t0) } else { 0.0 };
        self.area[0] + u.clamp(0.0, 1.0) * (self.area[2] - self.area[0])
    }

    pub fn y(&self, deg: f64) -> f64 {
        let [v0, v1] = self.value_range_deg;
        let u = ((deg - v0) / (v1 - v0)).clamp(0.0, 1.0);
        self.area[3] - u * (self.area[3] - self.area[1])
    }
}

/// Frame times from `start` to `end` every `step` (all in simulated seconds), the last one
/// exactly at `end` so the final state is always shown.
pub fn frame_times(start_s: f64, end_s: f64, step_s: f64) -> Vec<f64> {
    let mut times = Vec::new();
    let mut k = 0usize;
    loop {
        let t = start_s + k as f64 * step_s;
        if t >= end_s - 1e-9 {
            break;
        }
        times.push(t);
        k += 1;
    }
    times.push(end_s);
    times
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_keeps_the_aspect_and_centres() {
        let v = View::fit([0.0, 0.0, 1.0, 0.5], [0.0, 0.0, 200.0, 200.0]);
        let pad = MARGIN;
        assert!((v.px_per_m - 200.0 / (1.0 + 2.0 * pad)).abs() < 1e-9);
        let c = v.px([0.5, 0.25]);
        assert!((c[0] - 100.0).abs() < 1e-9 && (c[1] - 100.0).abs() < 1e-9);
        // y up in the world is up on the screen.
        assert!(v.px([0.0, 0.5])[1] < v.px([0.0, 0.0])[1]);
    }

    #[test]
    fn frame_times_end_at_the_end() {
        assert_eq!(frame_times(0.0, 5.0, 2.0), vec![0.0, 2.0, 4.0, 5.0]);
        assert_eq!(frame_times(0.0, 4.0, 2.0), vec![0.0, 2.0, 4.0]);
        assert_eq!(frame_times(1.0, 1.0, 2.0), vec![1.0]);
    }
}
