//! PNG copies of the SVG figures, through `rsvg-convert` (Debian's
//! librsvg2-bin) when it is installed: a rasteriser with text rendering is
//! not worth a dependency here.

use std::path::Path;
use std::process::Command;

/// Renders `svg` to `png`; Ok(false) when rsvg-convert is not available.
pub fn svg_to_png(svg: &Path, png: &Path) -> std::io::Result<bool> {
    let status = Command::new("rsvg-convert")
        .arg("-o")
        .arg(png)
        .arg(svg)
        .status();
    match status {
        Ok(s) if s.success() => Ok(true),
        Ok(s) => Err(std::io::Error::other(format!(
            "rsvg-convert failed ({s}) on {}",
            svg.display()
        ))),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(false),
        Err(e) => Err(e),
    }
}
