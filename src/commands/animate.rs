//! `animate`: render a replay of a plan or a trial directory (GIF + HTML); also used by
//! `plan --animate` and `simulate --animate`.

use std::path::Path;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use tool_manip::report::animation::{render_dir, AnimationFiles, AnimationOptions};

use crate::cli::AnimateArgs;
use crate::error::CliError;
use crate::output::print_text;
use crate::progress::Progress;

/// The progress bar appears only once a render has taken this long.
const QUIET_FOR: Duration = Duration::from_secs(2);

pub fn run(args: &AnimateArgs) -> Result<ExitCode, CliError> {
    let options = AnimationOptions {
        fps: args.fps,
        speed: args.speed,
        width: args.width,
        height: args.height,
    };
    let out = args.out.as_deref().unwrap_or(&args.dir);
    if out.exists() && !out.is_dir() {
        return Err(CliError::InvalidInput(format!(
            "--out: output {} exists and is not a directory",
            out.display()
        )));
    }
    let started = Instant::now();
    let files = render(&args.dir, out, &options)?;
    print_text(&summary(&files, started.elapsed()))?;
    Ok(ExitCode::SUCCESS)
}

/// Renders `dir` into `out`, with a progress bar on stderr for long renders.
pub fn render(
    dir: &Path,
    out: &Path,
    options: &AnimationOptions,
) -> Result<AnimationFiles, CliError> {
    let started = Instant::now();
    let mut bar: Option<Progress> = None;
    let mut shown_percent = None;
    let mut progress = |done: usize, total: usize| {
        // Redrawn once a percent, so a log of stderr stays short.
        let percent = done * 100 / total.max(1);
        if started.elapsed() >= QUIET_FOR && shown_percent != Some(percent) {
            shown_percent = Some(percent);
            bar.get_or_insert_with(|| Progress::new(total))
                .show(done, "frames");
        }
    };
    let result = render_dir(dir, out, options, &mut progress);
    if let Some(b) = bar.as_mut() {
        b.finish("frames");
    }
    Ok(result?)
}

pub fn summary(files: &AnimationFiles, elapsed: Duration) -> String {
    format!(
        "animation   {} frames in {:.1} s\nwrote       {}\n            {}\n",
        files.frames,
        elapsed.as_secs_f64(),
        files.gif.display(),
        files.html.display()
    )
}
