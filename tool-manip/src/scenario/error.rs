//! The one error type of the scenario layer.

use std::fmt;
use std::path::PathBuf;

/// Everything that can go wrong while reading, overriding or validating a scenario.
///
/// Messages name the dotted key (`task.knots`) or, for TOML syntax and unknown keys, keep
/// toml's own message with line, column and a source excerpt.
#[derive(Debug)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The scenario file could not be read.
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// Malformed TOML, an unknown key or a value of the wrong type (toml's message has the line).
    Parse {
        /// The file, when the text came from one.
        path: Option<PathBuf>,
        source: Box<toml::de::Error>,
    },
    /// A section names a catalogue entry that does not exist.
    UnknownCatalogEntry {
        /// `object`, `tool` or `floor`.
        kind: &'static str,
        id: String,
        valid: Vec<String>,
    },
    /// An override names a key that no section has.
    UnknownKey { key: String, valid: Vec<String> },
    /// An override that is not `key=value` (`source` is `None`) or whose value is not a valid
    /// TOML value of the right type (`source` is toml's error).
    BadOverride {
        spec: String,
        source: Option<Box<toml::de::Error>>,
    },
    /// A value outside its physical or numerical range (see [`super::Scenario::validate`]).
    Invalid { field: String, reason: String },
}

impl ScenarioError {
    pub(crate) fn invalid(field: &str, reason: impl Into<String>) -> Self {
        Self::Invalid {
            field: field.to_owned(),
            reason: reason.into(),
        }
    }

    /// The dotted key the error is about, when it is about one key.
    pub fn field(&self) -> Option<&str> {
        match self {
            Self::Invalid { field, .. } => Some(field),
            Self::UnknownKey { key, .. } => Some(key),
            Self::UnknownCatalogEntry { kind, .. } => Some(kind),
            _ => None,
        }
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io { path, source } => {
                write!(f, "cannot read scenario {}: {source}", path.display())
            }
            Self::Parse {
                path: Some(path),
                source,
            } => write!(f, "{}: {source}", path.display()),
            Self::Parse { path: None, source } => write!(f, "{source}"),
            Self::UnknownCatalogEntry { kind, id, valid } => write!(
                f,
                "unknown {kind} catalogue entry \"{id}\"; valid ids: {}",
                valid.join(", ")
            ),
            Self::UnknownKey { key, valid } => {
                write!(f, "unknown key `{key}`; valid keys: {}", valid.join(", "))
            }
            Self::BadOverride { spec, source: None } => {
                write!(
                    f,
                    "bad override `{spec}`: expected key=value, e.g. task.knots=200"
                )
            }
            Self::BadOverride {
                spec,
                source: Some(e),
            } => {
                // toml's message can be empty (a missing value, a trailing comment).
                let message = e.message().trim_end();
                let reason = if message.is_empty() {
                    "the value after `=` is not a TOML value (a number, a string in quotes, \
                     [a, b] or true/false; no comments)"
                } else {
                    message
                };
                write!(f, "bad override `{spec}`: {reason}")
            }
            Self::Invalid { field, reason } => write!(f, "invalid `{field}`: {reason}"),
        }
    }
}

impl std::error::Error for ScenarioError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            Self::Parse { source, .. } => Some(source.as_ref()),
            Self::BadOverride {
                source: Some(source),
                ..
            } => Some(source.as_ref()),
            _ => None,
        }
    }
}
