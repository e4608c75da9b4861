//! What the journaled experiments (`experiment table2`, `catalog`) share: where the journal
//! lives while a run works, the resume rules, the shard flag and reading shards to merge.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::Serialize;
use tool_manip::experiments::{read_journal, JournalContents, JournalError, JournalHeader, Shard};
use tool_manip::report::OutputDir;

use crate::error::CliError;

/// The journal's name inside a finished output directory.
pub const JOURNAL: &str = "journal.jsonl";

impl From<JournalError> for CliError {
    /// A journal of another configuration, or a damaged one, is the user's input to fix.
    fn from(e: JournalError) -> Self {
        match e {
            JournalError::Io { .. } => CliError::Other(e.to_string()),
            _ => CliError::InvalidInput(e.to_string()),
        }
    }
}

/// `--shard I/N`.
pub fn shard(spec: &str) -> Result<Shard, CliError> {
    spec.parse()
        .map_err(|e| CliError::InvalidInput(format!("--shard: {e}")))
}

/// OUT.journal.jsonl, beside the output directory.
pub fn journal_path(out: &Path) -> PathBuf {
    let mut name = out.as_os_str().to_owned();
    name.push(".journal.jsonl");
    PathBuf::from(name)
}

/// The header of the journal to resume (`--resume`), or `None` for a fresh run; a journal
/// left by an interrupted run is never started over silently.
pub fn earlier_journal(path: &Path, resume: bool) -> Result<Option<JournalHeader>, CliError> {
    match (path.exists(), resume) {
        (true, true) => Ok(Some(read_any(path)?.header)),
        (false, false) => Ok(None),
        (true, false) => Err(CliError::InvalidInput(format!(
            "{} holds {} finished jobs of an interrupted run: add --resume to continue it, or \
             remove the file to start over",
            path.display(),
            read_any(path)?.records.len()
        ))),
        (false, true) => Err(CliError::InvalidInput(format!(
            "--resume: there is no journal {} to continue",
            path.display()
        ))),
    }
}

fn read_any(path: &Path) -> Result<JournalContents<serde_json::Value>, CliError> {
    Ok(read_journal(path)?)
}

/// The interruption message: how far the run got and how to go on.
pub fn interrupted(done: usize, total: usize, journal: &Path) -> CliError {
    CliError::Interrupted(format!(
        "interrupted: {done} of {total} jobs finished; they are kept in {}. Run the same \
         command with --resume to continue",
        journal.display()
    ))
}

/// Copies the finished journal into `out` (it stays where --resume finds it until the commit
/// has succeeded; [`remove_journal`] then deletes it).
pub fn stage_journal(out: &mut OutputDir, path: &Path) -> Result<(), CliError> {
    std::fs::copy(path, out.staging_path(JOURNAL))
        .map_err(|e| CliError::Other(format!("cannot copy {}: {e}", path.display())))?;
    out.adopt(JOURNAL)?;
    Ok(())
}

pub fn remove_journal(path: &Path) -> Result<(), CliError> {
    std::fs::remove_file(path)
        .map_err(|e| CliError::Other(format!("cannot remove {}: {e}", path.display())))
}

/// The journals of `inputs` (directories holding journal.jsonl, or journal files): the first
/// header (all must agree but for the shard) and every job's record; a job in two journals
/// must have the same record in both.
pub fn read_shards<R: DeserializeOwned + Serialize>(
    inputs: &[PathBuf],
) -> Result<(JournalHeader, BTreeMap<usize, R>), CliError> {
    let mut first: Option<JournalHeader> = None;
    let mut records: BTreeMap<usize, R> = BTreeMap::new();
    for input in inputs {
        let path = if input.is_dir() {
            input.join(JOURNAL)
        } else {
            input.clone()
        };
        let c: JournalContents<R> = read_journal(&path).map_err(|e| match e {
            JournalError::Io { .. } => CliError::InvalidInput(e.to_string()),
            other => other.into(),
        })?;
        match &first {
            None => first = Some(c.header.clone()),
            Some(h) => h.check(&c.header, &path, false)?,
        }
        for (job, record) in c.records {
            add_record(&mut records, job, record, &path)?;
        }
    }
    let first = first.ok_or_else(|| CliError::InvalidInput("nothing to merge".into()))?;
    Ok((first, records))
}

fn add_record<R: Serialize>(
    records: &mut BTreeMap<usize, R>,
    job: usize,
    record: R,
    path: &Path,
) -> Result<(), CliError> {
    let json = |r: &R| serde_json::to_string(r).unwrap_or_default();
    match records.get(&job) {
        Some(prev) if json(prev) != json(&record) => Err(CliError::InvalidInput(format!(
            "{}: job {job} has a different record than in an earlier journal",
            path.display()
        ))),
        Some(_) => Ok(()),
        None => {
            records.insert(job, record);
            Ok(())
        }
    }
}
