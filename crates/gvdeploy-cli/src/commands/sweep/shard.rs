//! A part of a sweep run on its own (a task of a Slurm job array, a pod of a Kubernetes Indexed
//! Job, a Ray task): which seeds it flies, where it learnt which part it is, and `shard.json`,
//! the record a merge puts the parts back together from.

use super::row::{Keep, Row};
use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::path::{Path, PathBuf};

/// The format line of `shard.json`.
pub(super) const SHARD_FORMAT: &str = "gvdeploy-sweep-shard 1";

/// Shard `index` of `count` (counting from 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl std::str::FromStr for Shard {
    type Err = String;

    /// `I/M`.
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("`{s}` is not I/M (shard I of M, counting from 0: 0/4 to 3/4)");
        let (i, m) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse().map_err(|_| bad())?,
            m.trim().parse().map_err(|_| bad())?,
        );
        Shard::new(index, count)
    }
}

impl Shard {
    /// Checked: at least one shard, and the index below their number.
    pub fn new(index: u64, count: u64) -> Result<Self, String> {
        if count == 0 {
            return Err("a sweep has at least 1 shard".into());
        }
        if index >= count {
            return Err(format!(
                "shard {index} of {count} does not exist: shards count from 0, to {}",
                count - 1
            ));
        }
        Ok(Self { index, count })
    }

    /// The runs (counted from 0; run `i` flies seed `seed + i`) of this shard of a sweep of
    /// `runs`: consecutive blocks whose sizes differ by at most one, every run in exactly one.
    pub fn runs(&self, runs: u64) -> Range<u64> {
        let at = |k: u64| (u128::from(k) * u128::from(runs) / u128::from(self.count)) as u64;
        at(self.index)..at(self.index + 1)
    }

    /// The folder it writes in, inside the sweep's: `shard-I-of-M`, `I` padded so that the
    /// folders sort in order.
    pub fn folder(&self) -> String {
        let width = (self.count - 1).to_string().len();
        format!("shard-{:0width$}-of-{}", self.index, self.count)
    }
}

/// Where a shard learnt which it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Source {
    /// `--shard I/M`.
    #[serde(rename = "--shard")]
    Flag,
    /// `SLURM_ARRAY_TASK_ID` and `SLURM_ARRAY_TASK_COUNT` (a Slurm job array).
    #[serde(rename = "SLURM_ARRAY_TASK_ID")]
    Slurm,
    /// `JOB_COMPLETION_INDEX` and `--shards M` (a Kubernetes Indexed Job).
    #[serde(rename = "JOB_COMPLETION_INDEX")]
    Kubernetes,
}

impl Source {
    /// How the output says it.
    pub fn describe(self, shard: Shard, env: &dyn Fn(&str) -> Option<String>) -> String {
        let var = |k: &str| format!("{k}={}", env(k).unwrap_or_default());
        match self {
            Source::Flag => format!("--shard {}/{}", shard.index, shard.count),
            Source::Slurm => format!(
                "{}, {}",
                var("SLURM_ARRAY_TASK_ID"),
                var("SLURM_ARRAY_TASK_COUNT")
            ),
            Source::Kubernetes => {
                format!("{}, --shards {}", var("JOB_COMPLETION_INDEX"), shard.count)
            }
        }
    }
}

fn number(env: &dyn Fn(&str) -> Option<String>, key: &str) -> Result<Option<u64>> {
    let Some(v) = env(key) else { return Ok(None) };
    let n = (v.trim().parse::<u64>())
        .with_context(|| format!("{key}={v:?} in the environment is not a whole number ≥ 0"))?;
    Ok(Some(n))
}

/// The shard of a sweep of `runs`: `--shard`, else the environment's Slurm array task, else a
/// Kubernetes Indexed Job's completion index with `--shards`; `None`: the whole sweep.
pub fn resolve(
    flag: Option<Shard>,
    shards: Option<u64>,
    runs: u64,
    env: &dyn Fn(&str) -> Option<String>,
) -> Result<Option<(Shard, Source)>> {
    let found = match (flag, shards) {
        (Some(_), Some(_)) => bail!(
            "--shard I/M and --shards M are one or the other: --shards is for JOB_COMPLETION_INDEX"
        ),
        (Some(s), None) => Some((s, Source::Flag)),
        (None, shards) => from_env(shards, env)?,
    };
    if let Some((s, _)) = found {
        if runs < s.count {
            bail!(
                "--runs {runs} cannot be split into {} shards: a shard would have no run (at most {runs} shards)",
                s.count
            );
        }
    }
    Ok(found)
}

fn from_env(
    shards: Option<u64>,
    env: &dyn Fn(&str) -> Option<String>,
) -> Result<Option<(Shard, Source)>> {
    let slurm = number(env, "SLURM_ARRAY_TASK_ID")?;
    if let (Some(id), None) = (slurm, shards) {
        let count = number(env, "SLURM_ARRAY_TASK_COUNT")?
            .context("SLURM_ARRAY_TASK_ID is set but not SLURM_ARRAY_TASK_COUNT: not a Slurm job array gvdeploy can split a sweep over")?;
        // an array of `--array=1-4` or `--array=0-15:4` numbers its tasks from MIN by STEP
        let min = number(env, "SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        let step = number(env, "SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
        let offset = id.checked_sub(min).filter(|o| o % step == 0).with_context(|| {
            format!("SLURM_ARRAY_TASK_ID={id} is not one of the array's tasks (from SLURM_ARRAY_TASK_MIN={min} by SLURM_ARRAY_TASK_STEP={step})")
        })?;
        let shard = Shard::new(offset / step, count).map_err(|e| {
            anyhow::anyhow!("SLURM_ARRAY_TASK_ID={id}, SLURM_ARRAY_TASK_COUNT={count}: {e}")
        })?;
        return Ok(Some((shard, Source::Slurm)));
    }
    match (number(env, "JOB_COMPLETION_INDEX")?, shards) {
        (Some(index), Some(count)) => {
            let shard = Shard::new(index, count)
                .map_err(|e| anyhow::anyhow!("JOB_COMPLETION_INDEX={index}, --shards {count}: {e}"))?;
            Ok(Some((shard, Source::Kubernetes)))
        }
        (Some(index), None) => bail!("JOB_COMPLETION_INDEX={index} is set but not --shards M: give the Indexed Job's number of completions as --shards"),
        (None, Some(_)) => bail!("--shards M needs JOB_COMPLETION_INDEX (a Kubernetes Indexed Job's) in the environment; for a shard by hand, --shard I/M"),
        (None, None) => Ok(None),
    }
}

/// `shard.json`: what a shard ran, with its rows' exact numbers.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ShardFile {
    pub format: String,
    /// The gvdeploy that ran it.
    pub gvdeploy: String,
    /// The scenario file as given (for the command that reruns the shard).
    pub scenario: PathBuf,
    /// The scenario's SHA-256 (`gvdeploy_scenario::scenario_sha256`).
    pub scenario_sha256: String,
    /// The sweep's `--runs`.
    pub runs: u64,
    /// The seed of the sweep's run 0 (the scenario's `seed`).
    pub first_seed: u64,
    pub shard: Shard,
    pub source: Source,
    /// The sweep's `--out` (the shard wrote in its `shard-I-of-M` folder).
    pub out: PathBuf,
    pub keep: Keep,
    pub wall_time_s: f64,
    pub rows: Vec<Row>,
}

impl ShardFile {
    /// The shard finished in `dir`: its `shard.json`, read and checked against itself.
    pub fn read(dir: &Path) -> Result<Self> {
        let path = dir.join("shard.json");
        let text = std::fs::read_to_string(&path).with_context(|| {
            format!(
                "{} holds no finished shard of a sweep (no shard.json)",
                dir.display()
            )
        })?;
        let file: ShardFile = serde_json::from_str(&text)
            .with_context(|| format!("{} is not a shard's record", path.display()))?;
        if file.format != SHARD_FORMAT {
            bail!(
                "{}: format {:?}, not {SHARD_FORMAT:?}",
                path.display(),
                file.format
            );
        }
        Shard::new(file.shard.index, file.shard.count)
            .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        let expected = file
            .shard
            .runs(file.runs)
            .map(|i| file.first_seed.wrapping_add(i));
        if !file.rows.iter().map(|r| r.seed).eq(expected) {
            bail!(
                "{}: its rows are not the seeds of shard {} of {} of a sweep of {} runs",
                path.display(),
                file.shard.index,
                file.shard.count,
                file.runs
            );
        }
        Ok(file)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gvdeploy::rng::SplitMix64;

    /// Every run in exactly one shard, in order, sizes ⌊N/M⌋ or ⌈N/M⌉, none empty: checked by
    /// counting, over every N ≤ 120 and M ≤ N and 2,000 draws up to a million runs.
    #[test]
    fn shards_partition_the_runs_evenly() {
        let check = |runs: u64, count: u64| {
            let mut next = 0;
            for index in 0..count {
                let r = Shard::new(index, count).unwrap().runs(runs);
                assert_eq!(r.start, next, "N {runs} M {count} shard {index}");
                let size = r.end - r.start;
                assert!(
                    size == runs / count || size == runs.div_ceil(count),
                    "N {runs} M {count}: {size}"
                );
                assert!(size >= 1);
                next = r.end;
            }
            assert_eq!(next, runs);
        };
        for runs in 1..=120 {
            (1..=runs).for_each(|count| check(runs, count));
        }
        let mut rng = SplitMix64::new(36);
        for _ in 0..2_000 {
            let runs = 1 + (rng.uniform() * 1e6) as u64;
            let count = 1 + (rng.uniform() * (runs.min(5_000) as f64)) as u64;
            check(runs, count.min(runs));
        }
    }

    #[test]
    fn the_environment_names_the_shard() {
        let env = |vars: &'static [(&'static str, &'static str)]| {
            move |k: &str| {
                vars.iter()
                    .find(|(n, _)| *n == k)
                    .map(|(_, v)| v.to_string())
            }
        };
        let slurm = env(&[
            ("SLURM_ARRAY_TASK_ID", "12"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
            ("SLURM_ARRAY_TASK_STEP", "4"),
        ]);
        let got = resolve(None, None, 10, &slurm).unwrap();
        assert_eq!(got, Some((Shard { index: 3, count: 4 }, Source::Slurm)));
        let off_step = env(&[
            ("SLURM_ARRAY_TASK_ID", "13"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_STEP", "4"),
        ]);
        assert!(resolve(None, None, 10, &off_step).is_err());
        let k8s = env(&[("JOB_COMPLETION_INDEX", "2")]);
        let got = resolve(None, Some(3), 10, &k8s).unwrap();
        assert_eq!(
            got,
            Some((Shard { index: 2, count: 3 }, Source::Kubernetes))
        );
        assert!(
            resolve(None, Some(2), 10, &k8s).is_err(),
            "index 2 of 2 shards"
        );
        // the flag wins over the environment
        let flag = Shard { index: 0, count: 2 };
        assert_eq!(
            resolve(Some(flag), None, 10, &slurm).unwrap(),
            Some((flag, Source::Flag))
        );
        assert_eq!(resolve(None, None, 10, &env(&[])).unwrap(), None);
    }
}
