//! Output directories that appear whole or not at all.
//!
//! A run writes every file into a hidden staging directory beside its target
//! (`.NAME.staging-PID`), fsyncs them, adds `manifest.json` naming the run and its files, and
//! only then renames the staging directory onto the target. A reader of the target sees the
//! previous complete run, then (for the instant between two renames) nothing, then the new
//! complete run: never a torn file, never files of two runs side by side.
//!
//! The target is checked when the [`OutputDir`] is created, before any work: it must be absent,
//! an empty directory, or a previous output (a directory holding `manifest.json` and only the
//! files it lists, or [`ADDED_LATER`]), so that a mistyped `--out` can never replace a
//! directory of someone else's files, nor a file someone put into an earlier output.

use std::fmt;
use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

/// The file that marks a directory as a complete output of this tool.
pub const MANIFEST: &str = "manifest.json";

/// Files `animate` adds to a finished output (its default `--out` is the run's directory);
/// a new run may replace them with the rest.
pub const ADDED_LATER: [&str; 2] = ["animation.gif", "animation.html"];

/// Why an output directory cannot be used or written.
#[derive(Debug)]
#[non_exhaustive]
pub enum OutputError {
    /// The target exists and is not a directory.
    NotADirectory(PathBuf),
    /// The target is a non-empty directory without `manifest.json`: not ours to replace.
    NotAnOutput(PathBuf),
    /// The target is an earlier output that also holds a file its manifest does not list
    /// (or its manifest cannot be read): someone else's file, not ours to delete.
    ForeignFile { dir: PathBuf, name: String },
    /// A file system operation failed.
    Io { path: PathBuf, source: io::Error },
}

impl OutputError {
    /// Whether the error is about the path the user chose (rather than the file system).
    pub fn is_bad_target(&self) -> bool {
        matches!(
            self,
            Self::NotADirectory(_) | Self::NotAnOutput(_) | Self::ForeignFile { .. }
        )
    }

    fn io(path: &Path, source: io::Error) -> Self {
        Self::Io {
            path: path.to_owned(),
            source,
        }
    }
}

impl fmt::Display for OutputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotADirectory(p) => {
                write!(f, "output {} exists and is not a directory", p.display())
            }
            Self::NotAnOutput(p) => write!(
                f,
                "output directory {} is not empty and holds no {MANIFEST} of an earlier run: \
                 refusing to replace it (choose another directory or remove it)",
                p.display()
            ),
            Self::ForeignFile { dir, name } => write!(
                f,
                "output directory {} holds {name}, which its {MANIFEST} does not list: \
                 refusing to replace it (move the file, or choose another directory)",
                dir.display()
            ),
            Self::Io { path, source } => write!(f, "cannot write {}: {source}", path.display()),
        }
    }
}

impl std::error::Error for OutputError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl From<OutputError> for io::Error {
    fn from(e: OutputError) -> Self {
        let kind = match &e {
            OutputError::Io { source, .. } => source.kind(),
            _ => io::ErrorKind::InvalidInput,
        };
        io::Error::new(kind, e.to_string())
    }
}

/// `manifest.json`: what run made the directory, and its files. No sizes or times: the same
/// command writes the same manifest (a wall-time file such as timing.csv varies in length).
#[derive(Serialize)]
struct Manifest<'a> {
    tool: &'static str,
    version: &'static str,
    run: &'a str,
    files: &'a [String],
}

/// A target directory and the staging directory its files are written into.
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    staging: PathBuf,
    files: Vec<String>,
    committed: bool,
}

impl OutputDir {
    /// Checks `target` (see the module docs) and creates the staging directory beside it, so
    /// that an unusable or unwritable `--out` fails before any work.
    pub fn create(target: &Path) -> Result<Self, OutputError> {
        check_target(target)?;
        let staging = sibling(target, "staging");
        if let Some(parent) = staging.parent() {
            fs::create_dir_all(parent).map_err(|e| OutputError::io(parent, e))?;
        }
        remove_stale_siblings(target);
        // A staging directory left by a killed run with the same pid is stale.
        let _ = fs::remove_dir_all(&staging);
        fs::create_dir(&staging).map_err(|e| OutputError::io(&staging, e))?;
        Ok(Self {
            target: target.to_owned(),
            staging,
            files: Vec::new(),
            committed: false,
        })
    }

    /// The target directory.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Where `name` will be once the run is committed.
    pub fn final_path(&self, name: &str) -> PathBuf {
        self.target.join(name)
    }

    /// Writes `name` into the staging directory (flushed to disk); returns its final path.
    pub fn write(&mut self, name: &str, contents: &[u8]) -> Result<PathBuf, OutputError> {
        let path = self.staging.join(name);
        write_synced(&path, contents).map_err(|e| OutputError::io(&self.final_path(name), e))?;
        self.add(name);
        Ok(self.final_path(name))
    }

    /// The staging path of `name`, for a file another program or a rename puts there; call
    /// [`OutputDir::adopt`] once it exists.
    pub fn staging_path(&self, name: &str) -> PathBuf {
        self.staging.join(name)
    }

    /// Takes `name`, put into the staging directory by someone else, into the run; returns its
    /// final path.
    pub fn adopt(&mut self, name: &str) -> Result<PathBuf, OutputError> {
        let path = self.staging.join(name);
        File::open(&path)
            .and_then(|f| f.sync_all())
            .map_err(|e| OutputError::io(&path, e))?;
        self.add(name);
        Ok(self.final_path(name))
    }

    fn add(&mut self, name: &str) {
        if !self.files.iter().any(|f| f == name) {
            self.files.push(name.to_owned());
        }
    }

    /// Writes the manifest naming `run` and renames the staging directory onto the target
    /// (replacing a previous output there).
    pub fn commit(mut self, run: &str) -> Result<PathBuf, OutputError> {
        let manifest = self.manifest(run)?;
        self.write(MANIFEST, manifest.as_bytes())?;
        sync_dir(&self.staging).map_err(|e| OutputError::io(&self.staging, e))?;
        // Checked again: the target may have changed while the run worked.
        check_target(&self.target)?;
        let old = sibling(&self.target, "old");
        let replaced = self.target.exists();
        if replaced {
            let _ = fs::remove_dir_all(&old);
            fs::rename(&self.target, &old).map_err(|e| OutputError::io(&self.target, e))?;
        }
        if let Err(e) = fs::rename(&self.staging, &self.target) {
            if replaced {
                // Put the previous run back rather than leave no output at all.
                let _ = fs::rename(&old, &self.target);
            }
            return Err(OutputError::io(&self.target, e));
        }
        self.committed = true;
        if replaced {
            let _ = fs::remove_dir_all(&old);
        }
        if let Some(parent) = self.target.parent() {
            let _ = sync_dir(parent);
        }
        Ok(self.target.clone())
    }

    fn manifest(&self, run: &str) -> Result<String, OutputError> {
        let m = Manifest {
            tool: "tool-manip",
            version: env!("CARGO_PKG_VERSION"),
            run,
            files: &self.files,
        };
        let mut text = serde_json::to_string_pretty(&m)
            .map_err(|e| OutputError::io(&self.staging, io::Error::other(e)))?;
        text.push('\n');
        Ok(text)
    }
}

impl Drop for OutputDir {
    /// An uncommitted run leaves nothing behind (the target is untouched).
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}

/// Absent, an empty directory, or a directory holding a manifest.
fn check_target(target: &Path) -> Result<(), OutputError> {
    let meta = match fs::metadata(target) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(OutputError::io(target, e)),
    };
    if !meta.is_dir() {
        return Err(OutputError::NotADirectory(target.to_owned()));
    }
    if target.join(MANIFEST).is_file() {
        return check_listed(target);
    }
    let mut entries = fs::read_dir(target).map_err(|e| OutputError::io(target, e))?;
    if entries.next().is_some() {
        return Err(OutputError::NotAnOutput(target.to_owned()));
    }
    Ok(())
}

/// The files of an earlier output's manifest (their first path component).
#[derive(Deserialize)]
struct ListedFiles {
    files: Vec<String>,
}

/// Every entry of the earlier output `target` is its manifest, a file the manifest lists or
/// one of [`ADDED_LATER`] (with the hidden temporary files of an interrupted `animate`).
fn check_listed(target: &Path) -> Result<(), OutputError> {
    let foreign = |name: &str| OutputError::ForeignFile {
        dir: target.to_owned(),
        name: name.to_owned(),
    };
    let text = fs::read_to_string(target.join(MANIFEST)).map_err(|_| foreign(MANIFEST))?;
    let listed: ListedFiles = serde_json::from_str(&text).map_err(|_| foreign(MANIFEST))?;
    let ours = |name: &str| {
        name == MANIFEST
            || ADDED_LATER
                .iter()
                .any(|a| name == *a || (name.starts_with(&format!(".{a}.tmp-"))))
            || listed
                .files
                .iter()
                .any(|f| Path::new(f).components().next() == Path::new(name).components().next())
    };
    for entry in fs::read_dir(target).map_err(|e| OutputError::io(target, e))? {
        let entry = entry.map_err(|e| OutputError::io(target, e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if !ours(&name) {
            return Err(foreign(&name));
        }
    }
    Ok(())
}

/// `.NAME.WHAT-PID` in the target's parent directory (the same file system, so the rename is
/// atomic).
fn sibling(target: &Path, what: &str) -> PathBuf {
    let name = target
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let hidden = format!(".{name}.{what}-{}", std::process::id());
    match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.join(hidden),
        _ => PathBuf::from(hidden),
    }
}

/// Removes `.NAME.staging-PID` and `.NAME.old-PID` directories of processes that no longer
/// run (killed mid-write: SIGKILL, a file-size limit), so they do not pile up.
fn remove_stale_siblings(target: &Path) {
    let Some(name) = target.file_name().map(|n| n.to_string_lossy().into_owned()) else {
        return;
    };
    let parent = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
        _ => PathBuf::from("."),
    };
    let Ok(entries) = fs::read_dir(&parent) else {
        return;
    };
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let pid = ["staging", "old"]
            .iter()
            .find_map(|what| file.strip_prefix(&format!(".{name}.{what}-")))
            .and_then(|pid| pid.parse::<u32>().ok());
        let alive = |pid: u32| Path::new(&format!("/proc/{pid}")).exists();
        if pid.is_some_and(|pid| pid != std::process::id() && !alive(pid)) {
            let _ = fs::remove_dir_all(entry.path());
        }
    }
}

/// Creates (or truncates) `path`, writes `contents` and fsyncs it.
pub fn write_synced(path: &Path, contents: &[u8]) -> io::Result<()> {
    let mut f = File::create(path)?;
    f.write_all(contents)?;
    f.sync_all()
}

/// fsyncs a directory, so that the renames and creations inside it are durable.
pub fn sync_dir(dir: &Path) -> io::Result<()> {
    File::open(dir)?.sync_all()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("tm-outdir-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn nothing_appears_before_commit_and_everything_after() {
        let root = scratch("commit");
        let target = root.join("run");
        let mut out = OutputDir::create(&target).unwrap();
        let path = out.write("a.txt", b"first").unwrap();
        assert_eq!(path, target.join("a.txt"));
        assert!(!target.exists());
        out.commit("test run 1").unwrap();
        assert_eq!(fs::read_to_string(target.join("a.txt")).unwrap(), "first");
        let manifest = fs::read_to_string(target.join(MANIFEST)).unwrap();
        assert!(manifest.contains("\"run\": \"test run 1\""), "{manifest}");
        assert!(
            manifest.contains("\"files\": [\n    \"a.txt\"\n  ]"),
            "{manifest}"
        );

        // A second run replaces the first whole: its old file does not survive.
        let mut out = OutputDir::create(&target).unwrap();
        out.write("b.txt", b"second").unwrap();
        drop(out);
        assert!(
            target.join("a.txt").exists(),
            "an uncommitted run changes nothing"
        );
        let mut out = OutputDir::create(&target).unwrap();
        out.write("b.txt", b"second").unwrap();
        out.commit("test run 2").unwrap();
        assert!(!target.join("a.txt").exists());
        assert_eq!(fs::read_to_string(target.join("b.txt")).unwrap(), "second");
        let leftovers: Vec<_> = fs::read_dir(&root).unwrap().collect();
        assert_eq!(leftovers.len(), 1, "no staging or old directory is left");
        let _ = fs::remove_dir_all(&root);
    }

    #[test]
    fn refuses_files_and_foreign_directories_before_any_work() {
        let root = scratch("refuse");
        let file = root.join("file");
        fs::write(&file, "x").unwrap();
        let e = OutputDir::create(&file).unwrap_err();
        assert!(matches!(e, OutputError::NotADirectory(_)) && e.is_bad_target());
        let foreign = root.join("foreign");
        fs::create_dir(&foreign).unwrap();
        fs::write(foreign.join("notes.txt"), "mine").unwrap();
        let e = OutputDir::create(&foreign).unwrap_err();
        assert!(matches!(e, OutputError::NotAnOutput(_)), "{e}");
        assert_eq!(
            fs::read_to_string(foreign.join("notes.txt")).unwrap(),
            "mine"
        );
        // An earlier output with a file its manifest does not list is refused too, and the
        // file kept; the animation `animate` adds to an output is replaced with it.
        let earlier = root.join("earlier");
        let mut out = OutputDir::create(&earlier).unwrap();
        out.write("a.txt", b"run").unwrap();
        out.commit("r").unwrap();
        for name in ADDED_LATER {
            fs::write(earlier.join(name), "replay").unwrap();
        }
        OutputDir::create(&earlier).unwrap();
        fs::write(earlier.join("notes.txt"), "mine").unwrap();
        let e = OutputDir::create(&earlier).unwrap_err();
        assert!(
            e.is_bad_target() && e.to_string().contains("notes.txt"),
            "{e}"
        );
        assert_eq!(
            fs::read_to_string(earlier.join("notes.txt")).unwrap(),
            "mine"
        );
        fs::remove_file(earlier.join("notes.txt")).unwrap();
        fs::write(earlier.join(MANIFEST), "not json").unwrap();
        let e = OutputDir::create(&earlier).unwrap_err();
        assert!(e.to_string().contains(MANIFEST), "{e}");
        // An empty directory is fine.
        let empty = root.join("empty");
        fs::create_dir(&empty).unwrap();
        OutputDir::create(&empty).unwrap().commit("r").unwrap();
        assert!(empty.join(MANIFEST).is_file());
        let _ = fs::remove_dir_all(&root);
    }
}
