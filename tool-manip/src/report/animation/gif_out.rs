//! The animated GIF: the background rasterised once, each frame drawn over a copy, encoded
//! with the `gif` crate on the fixed palette (no quantisation), looping forever.

use std::io::Write;

use super::raster::Canvas;
use super::scene::Animation;
use super::shapes::{Color, PALETTE};

/// The frame's pixels: background, then its shapes.
pub fn rasterize(animation: &Animation, base: &Canvas, frame: usize) -> Canvas {
    let mut canvas = base.clone();
    for shape in &animation.frames[frame].shapes {
        canvas.draw(shape);
    }
    canvas
}

pub fn background(animation: &Animation) -> Canvas {
    let mut canvas = Canvas::new(
        animation.width as usize,
        animation.height as usize,
        Color::Background,
    );
    for shape in &animation.background {
        canvas.draw(shape);
    }
    canvas
}

/// Encodes every frame into `out`; `progress(done, total)` after each.
pub fn encode_gif<W: Write>(
    animation: &Animation,
    out: W,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<(), gif::EncodingError> {
    let palette: Vec<u8> = PALETTE.iter().flat_map(|(_, rgb)| *rgb).collect();
    let (w, h) = (animation.width as u16, animation.height as u16);
    let mut encoder = gif::Encoder::new(out, w, h, &palette)?;
    encoder.set_repeat(gif::Repeat::Infinite)?;
    // GIF delays are in centiseconds.
    let delay = (100.0 * animation.frame_delay_s())
        .round()
        .clamp(1.0, 65535.0) as u16;
    let base = background(animation);
    let total = animation.frames.len();
    let mut previous: Option<Canvas> = None;
    for k in 0..total {
        let canvas = rasterize(animation, &base, k);
        let mut frame = changed_part(previous.as_ref(), &canvas);
        // The last frame holds a little longer so the end state can be read.
        frame.delay = if k + 1 == total {
            delay.saturating_mul(10)
        } else {
            delay
        };
        encoder.write_frame(&frame)?;
        previous = Some(canvas);
        progress(k + 1, total);
    }
    Ok(())
}

/// The rectangle of `now` that differs from `before` (the whole canvas for the first frame),
/// kept over the previous frame: most of the picture (floor, timeline) never changes, and
/// this makes the GIF several times smaller.
fn changed_part(before: Option<&Canvas>, now: &Canvas) -> gif::Frame<'static> {
    let (w, h) = (now.width, now.height);
    let [x0, y0, x1, y1] = match before {
        None => [0, 0, w - 1, h - 1],
        Some(b) => {
            let mut r = [usize::MAX, usize::MAX, 0, 0];
            for y in 0..h {
                for x in 0..w {
                    if b.pixels[y * w + x] != now.pixels[y * w + x] {
                        r = [r[0].min(x), r[1].min(y), r[2].max(x), r[3].max(y)];
                    }
                }
            }
            // An identical frame still needs one pixel to carry its delay.
            if r[0] == usize::MAX {
                [0, 0, 0, 0]
            } else {
                r
            }
        }
    };
    let mut pixels = Vec::with_capacity((x1 - x0 + 1) * (y1 - y0 + 1));
    for y in y0..=y1 {
        pixels.extend_from_slice(&now.pixels[y * w + x0..=y * w + x1]);
    }
    let mut frame =
        gif::Frame::from_indexed_pixels((x1 - x0 + 1) as u16, (y1 - y0 + 1) as u16, pixels, None);
    frame.left = x0 as u16;
    frame.top = y0 as u16;
    frame.dispose = gif::DisposalMethod::Keep;
    frame
}
