//! Experiments as journals: a JSON-lines file whose first line names the experiment and its
//! configuration and whose every further line is one finished job (`{"job": i, "record": …}`),
//! appended and fsync'd as the job finishes. An interrupted run keeps every finished job; a
//! resumed run reads them back and skips them; shards of one experiment are merged by reading
//! their journals.
//!
//! A line cut short by a crash mid-write can only be the last one; reading drops it (and
//! resuming truncates it away) instead of refusing the whole journal.

use std::collections::BTreeMap;
use std::fmt;
use std::fs::{File, OpenOptions};
use std::io::{self, BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// serde_json writes NaN as `null`; records read it back as NaN.
pub(crate) fn null_as_nan<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// Format version of the header line.
const VERSION: u32 = 1;

/// Why a journal cannot be created, read or appended to.
#[derive(Debug)]
#[non_exhaustive]
pub enum JournalError {
    Io {
        path: PathBuf,
        source: io::Error,
    },
    /// A line (1-based) that is not what a journal holds.
    Corrupt {
        path: PathBuf,
        line: usize,
        reason: String,
    },
    /// The journal belongs to another experiment or another configuration.
    Mismatch {
        path: PathBuf,
        key: String,
        journal: String,
        expected: String,
    },
}

impl fmt::Display for JournalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io { path, source } => write!(f, "journal {}: {source}", path.display()),
            Self::Corrupt { path, line, reason } => {
                write!(f, "journal {} line {line}: {reason}", path.display())
            }
            Self::Mismatch {
                path,
                key,
                journal,
                expected,
            } => write!(
                f,
                "journal {} was written with {key} = {journal}, this run has {expected}",
                path.display()
            ),
        }
    }
}

impl std::error::Error for JournalError {}

fn io_error(path: &Path) -> impl FnOnce(io::Error) -> JournalError + '_ {
    move |source| JournalError::Io {
        path: path.to_owned(),
        source,
    }
}

/// The first line of a journal.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JournalHeader {
    /// Which experiment (`table2`, `catalog`).
    pub experiment: String,
    pub version: u32,
    /// Everything that decides the jobs and their results; equal for all shards.
    pub config: Value,
    /// `[index, count]` of the shard this journal ran.
    pub shard: [usize; 2],
}

impl JournalHeader {
    pub fn new(experiment: &str, config: Value, shard: [usize; 2]) -> Self {
        Self {
            experiment: experiment.to_owned(),
            version: VERSION,
            config,
            shard,
        }
    }

    /// Checks that `other` (a journal's header) is of the same experiment and configuration;
    /// the error names the first differing key. With `same_shard`, the shard must match too.
    pub fn check(&self, other: &Self, path: &Path, same_shard: bool) -> Result<(), JournalError> {
        let mismatch = |key: String, journal: String, expected: String| JournalError::Mismatch {
            path: path.to_owned(),
            key,
            journal,
            expected,
        };
        if other.experiment != self.experiment || other.version != self.version {
            return Err(mismatch(
                "experiment".into(),
                format!("{} v{}", other.experiment, other.version),
                format!("{} v{}", self.experiment, self.version),
            ));
        }
        if let Some((key, a, b)) = first_difference("", &other.config, &self.config) {
            return Err(mismatch(key, a, b));
        }
        if same_shard && other.shard != self.shard {
            let show = |s: [usize; 2]| format!("{}/{}", s[0], s[1]);
            return Err(mismatch(
                "--shard".into(),
                show(other.shard),
                show(self.shard),
            ));
        }
        Ok(())
    }
}

/// The first key (dotted) where `a` and `b` differ, with both values.
fn first_difference(prefix: &str, a: &Value, b: &Value) -> Option<(String, String, String)> {
    if let (Value::Object(x), Value::Object(y)) = (a, b) {
        for (key, va) in x {
            let path = if prefix.is_empty() {
                key.clone()
            } else {
                format!("{prefix}.{key}")
            };
            match y.get(key) {
                Some(vb) => {
                    if let Some(d) = first_difference(&path, va, vb) {
                        return Some(d);
                    }
                }
                None => return Some((path, va.to_string(), "nothing".into())),
            }
        }
        return y
            .keys()
            .find(|k| !x.contains_key(*k))
            .map(|k| (k.clone(), "nothing".into(), y[k].to_string()));
    }
    (a != b).then(|| (prefix.to_owned(), a.to_string(), b.to_string()))
}

#[derive(Serialize, Deserialize)]
struct Entry<R> {
    job: usize,
    record: R,
}

/// A journal's contents: its header and its finished jobs by index.
#[derive(Debug)]
pub struct JournalContents<R> {
    pub header: JournalHeader,
    pub records: BTreeMap<usize, R>,
    /// Bytes of the complete lines (a torn last line is beyond this).
    valid_len: u64,
}

/// Reads a journal; a torn last line is dropped. Records are typed `R`; a job found twice
/// keeps its first record.
pub fn read_journal<R: DeserializeOwned>(path: &Path) -> Result<JournalContents<R>, JournalError> {
    let file = File::open(path).map_err(io_error(path))?;
    let mut reader = BufReader::new(file);
    let mut header = None;
    let mut records = BTreeMap::new();
    let mut first_lines: BTreeMap<usize, (usize, String)> = BTreeMap::new();
    let mut valid_len = 0u64;
    let mut line = String::new();
    for number in 1.. {
        line.clear();
        let n = reader.read_line(&mut line).map_err(io_error(path))?;
        if n == 0 || !line.ends_with('\n') {
            break; // end, or a last line cut short by a crash
        }
        let corrupt = |reason: String| JournalError::Corrupt {
            path: path.to_owned(),
            line: number,
            reason,
        };
        if header.is_none() {
            let h: JournalHeader =
                serde_json::from_str(&line).map_err(|e| corrupt(format!("not a header: {e}")))?;
            let [index, count] = h.shard;
            if index >= count {
                return Err(corrupt(format!(
                    "shard [{index}, {count}] is not one of {count} shards"
                )));
            }
            header = Some(h);
        } else {
            let e: Entry<R> =
                serde_json::from_str(&line).map_err(|e| corrupt(format!("not a record: {e}")))?;
            match first_lines.get(&e.job) {
                None => {
                    first_lines.insert(e.job, (number, line.clone()));
                    records.insert(e.job, e.record);
                }
                // The same job twice is harmless only with the same outcome.
                Some((first, text)) if record_value(text) != record_value(&line) => {
                    return Err(corrupt(format!(
                        "job {} again, with another record than on line {first}",
                        e.job
                    )));
                }
                Some(_) => {}
            }
        }
        valid_len += n as u64;
    }
    let header = header.ok_or_else(|| JournalError::Corrupt {
        path: path.to_owned(),
        line: 1,
        reason: "no header line".into(),
    })?;
    Ok(JournalContents {
        header,
        records,
        valid_len,
    })
}

/// The record of a journal line as JSON (`None` if it has none), to compare two lines.
fn record_value(line: &str) -> Option<Value> {
    serde_json::from_str::<Entry<Value>>(line)
        .ok()
        .map(|e| e.record)
}

/// An open journal that finished jobs are appended to, from any thread.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    file: Mutex<File>,
}

impl Journal {
    /// Starts a new journal at `path` (which must not exist) with `header`.
    pub fn create(path: &Path, header: &JournalHeader) -> Result<Self, JournalError> {
        let mut file = OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(path)
            .map_err(io_error(path))?;
        let mut line = serde_json::to_string(header).map_err(|e| JournalError::Io {
            path: path.to_owned(),
            source: io::Error::other(e),
        })?;
        line.push('\n');
        file.write_all(line.as_bytes())
            .and_then(|()| file.sync_all())
            .map_err(io_error(path))?;
        Ok(Self {
            path: path.to_owned(),
            file: Mutex::new(file),
        })
    }

    /// Reopens the journal at `path` for appending after checking that its header matches
    /// `header` (shard included); returns its finished records. A torn last line is cut off.
    pub fn resume<R: DeserializeOwned>(
        path: &Path,
        header: &JournalHeader,
    ) -> Result<(Self, BTreeMap<usize, R>), JournalError> {
        let contents: JournalContents<R> = read_journal(path)?;
        header.check(&contents.header, path, true)?;
        let file = OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(io_error(path))?;
        file.set_len(contents.valid_len)
            .and_then(|()| file.sync_all())
            .map_err(io_error(path))?;
        let mut file = file;
        io::Seek::seek(&mut file, io::SeekFrom::End(0)).map_err(io_error(path))?;
        Ok((
            Self {
                path: path.to_owned(),
                file: Mutex::new(file),
            },
            contents.records,
        ))
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Appends job `job`'s record as one line and fsyncs it.
    pub fn append<R: Serialize>(&self, job: usize, record: &R) -> Result<(), JournalError> {
        let mut line =
            serde_json::to_string(&Entry { job, record }).map_err(|e| JournalError::Io {
                path: self.path.clone(),
                source: io::Error::other(e),
            })?;
        line.push('\n');
        let mut file = self.file.lock().unwrap_or_else(|p| p.into_inner());
        file.write_all(line.as_bytes())
            .and_then(|()| file.sync_data())
            .map_err(io_error(&self.path))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn scratch(name: &str) -> PathBuf {
        let p = std::env::temp_dir().join(format!("tm-journal-{name}-{}", std::process::id()));
        let _ = std::fs::remove_file(&p);
        p
    }

    #[test]
    fn appends_reads_back_and_resumes_past_a_torn_line() {
        let path = scratch("resume");
        let header = JournalHeader::new("t", json!({"trials": 2, "seed": 5}), [0, 1]);
        let j = Journal::create(&path, &header).unwrap();
        j.append(0, &1.5f64).unwrap();
        j.append(2, &-3.0f64).unwrap();
        drop(j);
        // A crash mid-write leaves a partial last line.
        let mut f = OpenOptions::new().append(true).open(&path).unwrap();
        f.write_all(b"{\"job\":1,\"rec").unwrap();
        drop(f);
        let c: JournalContents<f64> = read_journal(&path).unwrap();
        assert_eq!(c.header, header);
        assert_eq!(
            c.records.into_iter().collect::<Vec<_>>(),
            [(0, 1.5), (2, -3.0)]
        );

        let (j, done) = Journal::resume::<f64>(&path, &header).unwrap();
        assert_eq!(done.len(), 2);
        j.append(1, &7.0f64).unwrap();
        let c: JournalContents<f64> = read_journal(&path).unwrap();
        assert_eq!(
            c.records.values().copied().collect::<Vec<_>>(),
            [1.5, 7.0, -3.0]
        );
        assert!(
            Journal::create(&path, &header).is_err(),
            "never overwritten"
        );
        let _ = std::fs::remove_file(&path);
    }

    /// A job recorded twice is harmless with the same record and an error with another
    /// (the first used to win silently); a header's shard must be one of its count.
    #[test]
    fn a_job_twice_with_two_records_and_an_impossible_shard_are_corrupt() {
        let path = scratch("twice");
        let header = JournalHeader::new("t", json!({"trials": 2}), [0, 1]);
        let j = Journal::create(&path, &header).unwrap();
        j.append(1, &1.5f64).unwrap();
        j.append(1, &1.5f64).unwrap();
        drop(j);
        let c: JournalContents<f64> = read_journal(&path).unwrap();
        assert_eq!(c.records.into_iter().collect::<Vec<_>>(), [(1, 1.5)]);
        Journal::resume::<f64>(&path, &header)
            .unwrap()
            .0
            .append(1, &2.5f64)
            .unwrap();
        let e = read_journal::<f64>(&path).unwrap_err().to_string();
        assert!(
            e.contains("line 4") && e.contains("job 1") && e.contains("line 2"),
            "{e}"
        );
        let _ = std::fs::remove_file(&path);
        for shard in [[5, 2], [0, 0]] {
            let header = JournalHeader::new("t", json!({"trials": 2}), shard);
            Journal::create(&path, &header).unwrap();
            let e = read_journal::<f64>(&path).unwrap_err().to_string();
            assert!(e.contains("shard"), "{e}");
            let _ = std::fs::remove_file(&path);
        }
    }

    #[test]
    fn a_different_configuration_is_named() {
        let path = scratch("mismatch");
        let header = JournalHeader::new("t", json!({"trials": 2, "cells": [0, 1]}), [0, 1]);
        Journal::create(&path, &header).unwrap();
        let other = JournalHeader::new("t", json!({"trials": 3, "cells": [0, 1]}), [0, 1]);
        let e = Journal::resume::<f64>(&path, &other).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "journal {} was written with trials = 2, this run has 3",
                path.display()
            )
        );
        let shard = JournalHeader::new("t", header.config.clone(), [1, 2]);
        let e = Journal::resume::<f64>(&path, &shard).unwrap_err();
        assert!(
            e.to_string().contains("--shard = 0/1, this run has 1/2"),
            "{e}"
        );
        let _ = std::fs::remove_file(&path);
    }
}
