//! Why a replay could not be rendered; every variant names the file (and row) at fault.

use std::fmt;
use std::path::PathBuf;

use crate::tool::ToolShapeError;

#[derive(Debug)]
pub enum AnimationError {
    /// The directory holds neither `plan.csv` + `plan.json` nor `sim.csv` + `summary.json`.
    MissingInput { dir: PathBuf },
    /// A file could not be read or written.
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A CSV row (1-based line number, the header is line 1) or a JSON file is invalid.
    Invalid {
        path: PathBuf,
        line: Option<usize>,
        reason: String,
    },
    /// The scenario's tool cannot be drawn (a tool polygon the plant would refuse too).
    ToolShape(ToolShapeError),
    /// A rendering option is out of range (`--fps`, `--speed`, the frame size).
    Option { name: &'static str, reason: String },
    /// The GIF encoder refused a frame (or could not write it).
    Encode {
        path: PathBuf,
        source: gif::EncodingError,
    },
}

impl AnimationError {
    /// Whether the user's input is at fault (bad files or options), not the machine.
    pub fn is_invalid_input(&self) -> bool {
        matches!(
            self,
            Self::MissingInput { .. }
                | Self::Invalid { .. }
                | Self::Option { .. }
                | Self::ToolShape(_)
        )
    }

    pub(crate) fn invalid(path: &std::path::Path, line: Option<usize>, reason: String) -> Self {
        Self::Invalid {
            path: path.to_path_buf(),
            line,
            reason,
        }
    }
}

impl fmt::Display for AnimationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::MissingInput { dir } => write!(
                f,
                "{}: no plan.csv + plan.json and no sim.csv + summary.json to animate",
                dir.display()
            ),
            Self::Io { path, source } => write!(f, "{}: {source}", path.display()),
            Self::Invalid {
                path,
                line: Some(line),
                reason,
            } => write!(f, "{} line {line}: {reason}", path.display()),
            Self::Invalid {
                path,
                line: None,
                reason,
            } => write!(f, "{}: {reason}", path.display()),
            Self::Option { name, reason } => write!(f, "{name}: {reason}"),
            Self::ToolShape(e) => write!(f, "scenario: invalid `{}`: {e}", e.field()),
            Self::Encode { path, source } => {
                write!(f, "{}: GIF encoding failed: {source}", path.display())
            }
        }
    }
}

impl std::error::Error for AnimationError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            Self::ToolShape(source) => Some(source),
            Self::Encode { source, .. } => Some(source),
            _ => None,
        }
    }
}
