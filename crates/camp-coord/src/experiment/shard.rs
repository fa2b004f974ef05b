//! Shards: an experiment's jobs split round-robin over `N` runs (a cluster's job array), and
//! the merge of their results back into the unsharded order.
//!
//! An experiment's jobs are numbered from 0 in the order the unsharded run takes them (for the
//! suites here, team size or combination first, then trial). Shard `I/N` runs job `j` when
//! `j % N == I - 1`, so every shard gets some of every team size. A job's seeds depend only on
//! the job, so a sharded run computes exactly the results of the unsharded one.

use std::collections::BTreeMap;
use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// Share `index` of `count` of an experiment's jobs, `1 <= index <= count`: the jobs `j`
/// (from 0, in the unsharded order) with `j % count == index - 1`. Written `I/N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(try_from = "ShardFields", into = "ShardFields")]
pub struct Shard {
    index: u64,
    count: u64,
}

/// A [`Shard`] as files hold it, checked when read.
#[derive(Serialize, Deserialize)]
struct ShardFields {
    index: u64,
    count: u64,
}

impl TryFrom<ShardFields> for Shard {
    type Error = ShardError;
    fn try_from(f: ShardFields) -> Result<Self, ShardError> {
        Shard::new(f.index, f.count)
    }
}

impl From<Shard> for ShardFields {
    fn from(s: Shard) -> Self {
        ShardFields {
            index: s.index,
            count: s.count,
        }
    }
}

/// Why a shard could not be made or read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    /// Not of the form `I/N` with whole numbers.
    #[error("expected I/N, two whole numbers with 1 <= I <= N (e.g. 2/4), got '{0}'")]
    Syntax(String),
    /// `index` is 0 or beyond `count`.
    #[error("the shard's index must be within 1..={count}, got {index}/{count}")]
    Range {
        /// The index given.
        index: u64,
        /// The count given.
        count: u64,
    },
}

impl Shard {
    /// The whole experiment: shard 1 of 1.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// Shard `index` of `count`, when `1 <= index <= count`.
    pub fn new(index: u64, count: u64) -> Result<Self, ShardError> {
        if index == 0 || index > count {
            return Err(ShardError::Range { index, count });
        }
        Ok(Shard { index, count })
    }

    /// Which share, from 1.
    pub fn index(&self) -> u64 {
        self.index
    }

    /// How many shares the experiment is split into.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Whether job `job` (from 0) is this shard's.
    pub fn takes(&self, job: u64) -> bool {
        job % self.count == self.index - 1
    }

    /// This shard's jobs among `total`, in increasing order.
    pub fn jobs(&self, total: u64) -> impl Iterator<Item = u64> + use<> {
        let step = usize::try_from(self.count).unwrap_or(usize::MAX);
        (self.index - 1..total).step_by(step)
    }

    /// How many of `total` jobs are this shard's.
    pub fn size(&self, total: u64) -> u64 {
        total.saturating_sub(self.index - 1).div_ceil(self.count)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = ShardError;
    fn from_str(text: &str) -> Result<Self, ShardError> {
        let syntax = || ShardError::Syntax(text.to_string());
        let (i, n) = text.trim().split_once('/').ok_or_else(syntax)?;
        let whole = |s: &str| s.trim().parse::<u64>().map_err(|_| syntax());
        Shard::new(whole(i)?, whole(n)?)
    }
}

/// One job's result, with the job's number in the unsharded order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Job<R> {
    /// The job's number, from 0.
    pub job: u64,
    /// What it gave.
    pub result: R,
}

/// What a shard run gives: which shard, the settings of the whole experiment (everything its
/// results depend on, so that [`merge`] can refuse shards of different experiments), and its
/// jobs' results in increasing job order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardFile<S, R> {
    /// Which shard.
    pub shard: Shard,
    /// The experiment's settings.
    pub settings: S,
    /// The shard's jobs, in increasing order.
    pub jobs: Vec<Job<R>>,
}

/// Why shards could not be merged; each names the shard's file (or whatever label the caller
/// gave it).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MergeError {
    /// Nothing to merge.
    #[error("no shard files given")]
    Empty,
    /// Shards of experiments split differently.
    #[error(
        "{file} is shard {shard}, but {first} is shard {first_shard}: the shards of one run \
         all count the same N"
    )]
    Count {
        /// The file.
        file: String,
        /// Its shard.
        shard: Shard,
        /// The first file.
        first: String,
        /// The first file's shard.
        first_shard: Shard,
    },
    /// Shards of different experiments.
    #[error("{file} is a shard of another experiment than {first}: their settings differ")]
    Settings {
        /// The file.
        file: String,
        /// The first file.
        first: String,
    },
    /// One shard given twice.
    #[error("{file} is shard {shard}, and so is {other}: give each shard once")]
    Duplicate {
        /// The file.
        file: String,
        /// The file holding the same shard.
        other: String,
        /// The shard.
        shard: Shard,
    },
    /// Shards missing.
    #[error("shard {} missing{}: {given} of {count} given", .missing[0], if .missing.len() > 1 { " (and more)" } else { "" })]
    Missing {
        /// The first missing shards (at least one).
        missing: Vec<Shard>,
        /// Files given.
        given: usize,
        /// Shards of the experiment.
        count: u64,
    },
    /// A shard whose jobs are not the ones its number says.
    #[error(
        "{file} is shard {shard} of an experiment of {total} jobs, but holds {found} where it should hold {expected}"
    )]
    Jobs {
        /// The file.
        file: String,
        /// Its shard.
        shard: Shard,
        /// Jobs of the experiment.
        total: u64,
        /// What it holds instead (e.g. `job 7`, `2 jobs`).
        found: String,
        /// What it should hold (e.g. `job 3`, `3 jobs`).
        expected: String,
    },
}

/// Checks that `files` (each with its name for the messages) are shards 1..N of one
/// experiment of `total` jobs, each once, with equal settings, and each holding exactly its
/// own jobs; returns the settings and every job's result in the unsharded order.
pub fn merge<S: PartialEq, R>(
    total: u64,
    files: Vec<(String, ShardFile<S, R>)>,
) -> Result<(S, Vec<R>), MergeError> {
    let Some((first, head)) = files.first() else {
        return Err(MergeError::Empty);
    };
    let count = head.shard.count;
    let mut by_index: BTreeMap<u64, usize> = BTreeMap::new();
    for (i, (file, part)) in files.iter().enumerate() {
        if part.shard.count != count {
            return Err(MergeError::Count {
                file: file.clone(),
                shard: part.shard,
                first: first.clone(),
                first_shard: head.shard,
            });
        }
        if part.settings != head.settings {
            return Err(MergeError::Settings {
                file: file.clone(),
                first: first.clone(),
            });
        }
        if let Some(&other) = by_index.get(&part.shard.index) {
            return Err(MergeError::Duplicate {
                file: file.clone(),
                other: files[other].0.clone(),
                shard: part.shard,
            });
        }
        by_index.insert(part.shard.index, i);
        check_jobs(file, part, total)?;
    }
    if by_index.len() as u64 != count {
        let missing: Vec<Shard> = (1..=count)
            .filter(|i| !by_index.contains_key(i))
            .take(2)
            .map(|index| Shard { index, count })
            .collect();
        return Err(MergeError::Missing {
            missing,
            given: files.len(),
            count,
        });
    }
    // Shard i/N holds jobs i-1, i-1+N, ...: deal them back out in turn.
    let mut slots: Vec<Option<ShardFile<S, R>>> =
        files.into_iter().map(|(_, part)| Some(part)).collect();
    let mut parts: Vec<ShardFile<S, R>> = by_index
        .into_values()
        .filter_map(|i| slots[i].take())
        .collect();
    let mut dealt: Vec<_> = parts
        .iter_mut()
        .map(|part| std::mem::take(&mut part.jobs).into_iter())
        .collect();
    let results = (0..total)
        .filter_map(|j| dealt[(j % count) as usize].next().map(|job| job.result))
        .collect();
    let settings = parts.into_iter().next().ok_or(MergeError::Empty)?.settings;
    Ok((settings, results))
}

/// Checks that `part` holds exactly its shard's jobs among `total`.
fn check_jobs<S, R>(file: &str, part: &ShardFile<S, R>, total: u64) -> Result<(), MergeError> {
    let shard = part.shard;
    let error = |found: String, expected: String| MergeError::Jobs {
        file: file.to_string(),
        shard,
        total,
        found,
        expected,
    };
    if part.jobs.len() as u64 != shard.size(total) {
        return Err(error(
            format!("{} jobs", part.jobs.len()),
            format!("{} jobs", shard.size(total)),
        ));
    }
    match part
        .jobs
        .iter()
        .zip(shard.jobs(total))
        .find(|(job, want)| job.job != *want)
    {
        Some((job, want)) => Err(error(format!("job {}", job.job), format!("job {want}"))),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_print_and_refuse_bad_values() {
        let s: Shard = "2/4".parse().expect("a shard");
        assert_eq!((s.index(), s.count(), s.to_string()), (2, 4, "2/4".into()));
        assert_eq!(" 1 / 1 ".parse::<Shard>(), Ok(Shard::WHOLE));
        for bad in ["0/4", "5/4", "0/0"] {
            assert!(
                matches!(bad.parse::<Shard>(), Err(ShardError::Range { .. })),
                "{bad}"
            );
        }
        for bad in [
            "x",
            "1/",
            "/4",
            "1/4/2",
            "-1/4",
            "1.5/4",
            "",
            "1/18446744073709551616",
        ] {
            assert_eq!(
                bad.parse::<Shard>(),
                Err(ShardError::Syntax(bad.into())),
                "{bad}"
            );
        }
        let json = serde_json::to_string(&s).expect("serializes");
        assert_eq!(json, r#"{"index":2,"count":4}"#);
        assert_eq!(serde_json::from_str::<Shard>(&json).expect("reads"), s);
        assert!(serde_json::from_str::<Shard>(r#"{"index":5,"count":4}"#).is_err());
    }

    #[test]
    fn shards_partition_the_jobs_round_robin() {
        for total in [0, 1, 7, 12, 13] {
            for count in 1..=5 {
                let mut seen = vec![0; total as usize];
                for index in 1..=count {
                    let shard = Shard::new(index, count).expect("a shard");
                    let jobs: Vec<u64> = shard.jobs(total).collect();
                    assert_eq!(jobs.len() as u64, shard.size(total));
                    for &j in &jobs {
                        assert!(shard.takes(j));
                        seen[j as usize] += 1;
                    }
                }
                assert!(seen.iter().all(|&n| n == 1), "{total} in {count}: {seen:?}");
            }
        }
    }

    /// Shard `index/count` of `total` jobs whose results are their numbers.
    fn part(index: u64, count: u64, total: u64, settings: u8) -> ShardFile<u8, u64> {
        let shard = Shard::new(index, count).expect("a shard");
        ShardFile {
            shard,
            settings,
            jobs: shard
                .jobs(total)
                .map(|job| Job { job, result: job })
                .collect(),
        }
    }

    #[test]
    fn merging_restores_the_order_and_names_what_is_wrong() {
        let named = |parts: Vec<ShardFile<u8, u64>>| -> Vec<(String, ShardFile<u8, u64>)> {
            parts
                .into_iter()
                .map(|p| (format!("s{}.json", p.shard.index()), p))
                .collect()
        };
        let files = named(vec![
            part(3, 3, 10, 0),
            part(1, 3, 10, 0),
            part(2, 3, 10, 0),
        ]);
        let (settings, results) = merge(10, files).expect("merges");
        assert_eq!((settings, results), (0, (0..10).collect::<Vec<_>>()));
        let e = |parts, total| merge(total, named(parts)).expect_err("refused").to_string();
        assert_eq!(
            e(vec![part(1, 3, 10, 0), part(3, 3, 10, 0)], 10),
            "shard 2/3 missing: 2 of 3 given"
        );
        assert_eq!(
            e(vec![part(1, 2, 10, 0), part(1, 2, 10, 0)], 10),
            "s1.json is shard 1/2, and so is s1.json: give each shard once"
        );
        assert!(e(vec![part(1, 2, 10, 0), part(2, 2, 10, 1)], 10).contains("settings differ"));
        assert!(
            e(vec![part(1, 2, 10, 0), part(2, 3, 10, 0)], 10)
                .contains("is shard 2/3, but s1.json is shard 1/2")
        );
        assert!(e(vec![part(1, 2, 10, 0), part(2, 2, 10, 0)], 12).contains("s1.json"));
        assert!(
            e(vec![part(1, 1, 9, 0)], 10).contains("holds 9 jobs where it should hold 10 jobs")
        );
        assert_eq!(e(vec![], 10), "no shard files given");
    }
}
