//! A deterministic slice of an experiment's jobs: shard `I/N` runs the jobs whose index is
//! I modulo N. Round-robin rather than contiguous, so that every shard gets a share of each
//! cell (whose trials take similar times) and the shards finish together.

use std::fmt;
use std::str::FromStr;

/// Most shards accepted: far above any job array this experiment fills.
pub const MAX_SHARDS: usize = 10_000;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    index: usize,
    count: usize,
}

/// A `--shard` that is not `I/N` with 0 ≤ I < N ≤ [`MAX_SHARDS`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShardError {
    pub spec: String,
    pub reason: &'static str,
}

impl fmt::Display for ShardError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "shard `{}`: {}", self.spec, self.reason)
    }
}

impl std::error::Error for ShardError {}

impl Shard {
    /// All the jobs: shard 0/1.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    pub fn new(index: usize, count: usize) -> Result<Self, ShardError> {
        let fail = |reason| ShardError {
            spec: format!("{index}/{count}"),
            reason,
        };
        if count == 0 || count > MAX_SHARDS {
            return Err(fail("N must be in 1..=10000"));
        }
        if index >= count {
            return Err(fail("I must be below N (shards are numbered 0..N-1)"));
        }
        Ok(Self { index, count })
    }

    pub fn index(self) -> usize {
        self.index
    }

    pub fn count(self) -> usize {
        self.count
    }

    /// `[index, count]`, as journals store it.
    pub fn pair(self) -> [usize; 2] {
        [self.index, self.count]
    }

    /// Whether job `job` belongs to this shard.
    pub fn contains(self, job: usize) -> bool {
        job % self.count == self.index
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = ShardError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let fail = |reason| ShardError {
            spec: s.to_owned(),
            reason,
        };
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| fail("expected I/N, e.g. 0/4"))?;
        let number = |v: &str| {
            v.trim()
                .parse::<usize>()
                .map_err(|_| fail("I and N must be whole numbers"))
        };
        let (i, n) = (number(i)?, number(n)?);
        Shard::new(i, n).map_err(|e| ShardError {
            spec: s.to_owned(),
            ..e
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_jobs() {
        let shards: Vec<Shard> = (0..3).map(|i| Shard::new(i, 3).unwrap()).collect();
        for job in 0..20 {
            assert_eq!(shards.iter().filter(|s| s.contains(job)).count(), 1);
        }
        assert!(shards[1].contains(4) && !shards[1].contains(5));
        assert_eq!("2/3".parse::<Shard>().unwrap(), shards[2]);
        assert_eq!(shards[2].to_string(), "2/3");
        for bad in ["3/3", "0/0", "1", "a/2", "-1/2", "0/20000", "1/2/3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }
}
