//! Animated replay of a plan or a simulated trial (`tool-manip animate DIR`).
//!
//! * [`trace`] reads `sim.csv` + `summary.json` (or `plan.csv` + `plan.json`) strictly, via
//!   `csv`: errors name the file and line;
//! * [`events`]: disturbances, slip flags and the failure on one timeline;
//! * [`scene`] turns the trace into display lists ([`shapes`]) placed by [`layout`]: the
//!   bodies are the plant's own polygons ([`crate::plant::Polygon`]) at the recorded poses;
//! * [`raster`] (with [`font`]) and [`gif_out`] make the GIF, [`html`] the HTML page;
//! * [`render_dir`] does it all and writes both files atomically, only once everything has
//!   been checked and rendered.

mod csv;
pub mod error;
pub mod events;
pub mod font;
pub mod gif_out;
pub mod html;
pub mod layout;
pub mod raster;
pub mod scene;
pub mod shapes;
pub mod trace;

use super::output_dir::ADDED_LATER;
use std::path::{Path, PathBuf};

pub use error::AnimationError;
pub use events::{Event, EventKind};
pub use layout::{frame_times, Timeline, View};
pub use raster::Canvas;
pub use scene::{Animation, AnimationOptions, Frame};
pub use shapes::{Color, Shape, PALETTE};
pub use trace::{EstimatedBox, Sample, Trace, TraceKind};

/// File names written by [`render_dir`] (an output directory may hold them besides its
/// manifest's files).
pub const GIF_NAME: &str = ADDED_LATER[0];
pub const HTML_NAME: &str = ADDED_LATER[1];

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AnimationFiles {
    pub gif: PathBuf,
    pub html: PathBuf,
    pub frames: usize,
}

/// Renders the run in `dir` to `out/animation.gif` and `out/animation.html`.
/// `progress(done, total)` is called after each GIF frame. Nothing is written unless the
/// input is valid and both files have been rendered.
pub fn render_dir(
    dir: &Path,
    out: &Path,
    options: &AnimationOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<AnimationFiles, AnimationError> {
    let trace = Trace::load(dir)?;
    let animation = Animation::build(&trace, options)?;
    let gif_path = out.join(GIF_NAME);
    let mut gif = Vec::new();
    gif_out::encode_gif(&animation, &mut gif, progress).map_err(|source| {
        AnimationError::Encode {
            path: gif_path.clone(),
            source,
        }
    })?;
    let title = format!("tool-manip replay of {}", dir.display());
    let page = html::html_page(&animation, &title);
    std::fs::create_dir_all(out).map_err(|source| AnimationError::Io {
        path: out.to_path_buf(),
        source,
    })?;
    let html_path = out.join(HTML_NAME);
    write_atomic(&gif_path, &gif)?;
    write_atomic(&html_path, page.as_bytes())?;
    Ok(AnimationFiles {
        gif: gif_path,
        html: html_path,
        frames: animation.frames.len(),
    })
}

/// Writes to a temporary file beside `path`, then renames it: a reader never sees half a
/// file, and a failed write leaves the old one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), AnimationError> {
    let name = path
        .file_name()
        .map_or("out".into(), |n| n.to_string_lossy());
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    let io = |source| AnimationError::Io {
        path: path.to_path_buf(),
        source,
    };
    std::fs::write(&tmp, bytes).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })
}
