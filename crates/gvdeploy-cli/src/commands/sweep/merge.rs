//! `gvdeploy sweep merge DIR… --out DIR`: a sweep's shards put back together into exactly what
//! one machine's sweep writes, or a one-line refusal (exit 2, nothing written) naming the shards
//! missing, twice, or of another sweep, with the command that reruns a missing one.

use super::shard::ShardFile;
use crate::outputs::Staging;
use anyhow::{bail, Context, Result};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The shards' folders (`shard-I-of-M`, as `gvdeploy sweep --shard` wrote them), or folders
    /// holding them.
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// Where to write the merged sweep.
    #[arg(long)]
    out: PathBuf,
    /// Print the sweep's summary as JSON (and an error as `{"error": {...}}`).
    #[arg(long)]
    json: bool,
}

impl MergeArgs {
    pub fn json(&self) -> bool {
        self.json
    }
}

/// The shards' folders: each given folder that holds a `shard.json`, else its `shard-*`
/// folders (each then counted, finished or not).
fn folders(given: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for dir in given {
        if dir.join("shard.json").is_file() {
            out.push(dir.clone());
            continue;
        }
        if unfinished_shard(dir) {
            // a shard that died (or runs still): missing, and named as such
            eprintln!(
                "gvdeploy: {} holds no finished shard (no shard.json): counted as missing",
                dir.display()
            );
            continue;
        }
        let inner: Vec<PathBuf> = std::fs::read_dir(dir)
            .map(|entries| {
                (entries.flatten())
                    .filter(|e| e.file_name().to_string_lossy().starts_with("shard-"))
                    .map(|e| e.path())
                    .filter(|p| p.join("shard.json").is_file())
                    .collect()
            })
            .unwrap_or_default();
        if inner.is_empty() {
            bail!(
                "{} is not a finished shard of a sweep (no shard.json) and holds none (no shard-*/shard.json)",
                dir.display()
            );
        }
        out.extend(inner);
    }
    out.sort();
    Ok(out)
}

/// Whether `dir` is named as a shard's folder (`shard-I-of-M`).
fn unfinished_shard(dir: &Path) -> bool {
    let name = dir.file_name().map(|n| n.to_string_lossy().into_owned());
    let numbers = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    (name.as_deref().and_then(|n| n.strip_prefix("shard-")))
        .and_then(|rest| rest.split_once("-of-"))
        .is_some_and(|(i, m)| numbers(i) && numbers(m))
}

/// The shards read and checked to be all of one sweep, each once, none missing: by index.
fn gather(dirs: &[PathBuf]) -> Result<BTreeMap<u64, (PathBuf, ShardFile)>> {
    let mut by_index: BTreeMap<u64, (PathBuf, ShardFile)> = BTreeMap::new();
    for dir in dirs {
        let file = ShardFile::read(dir)?;
        if let Some((_, (first_dir, first))) = by_index.first_key_value() {
            same_sweep(first_dir, first, dir, &file)?;
        }
        if let Some((other, _)) = by_index.get(&file.shard.index) {
            bail!(
                "shard {} of {} is given twice: {} and {}",
                file.shard.index,
                file.shard.count,
                other.display(),
                dir.display()
            );
        }
        by_index.insert(file.shard.index, (dir.clone(), file));
    }
    let Some((_, (_, any))) = by_index.first_key_value() else {
        bail!("no finished shard to merge: each given folder lacks its shard.json");
    };
    let missing: Vec<String> = (0..any.shard.count)
        .filter(|i| !by_index.contains_key(i))
        .map(|i| i.to_string())
        .collect();
    if !missing.is_empty() {
        bail!(
            "{} of {} shards missing ({}): rerun each with `gvdeploy sweep {} --runs {} --shard I/{} --out {}{}`",
            missing.len(),
            any.shard.count,
            missing.join(", "),
            any.scenario.display(),
            any.runs,
            any.shard.count,
            any.out.display(),
            keep_flag(any)
        );
    }
    Ok(by_index)
}

fn keep_flag(f: &ShardFile) -> &'static str {
    match f.keep {
        super::row::Keep::All => " --keep all",
        super::row::Keep::Unsafe => "",
    }
}

/// Refuses `b` unless it is a shard of the same sweep as `a`.
fn same_sweep(a_dir: &Path, a: &ShardFile, b_dir: &Path, b: &ShardFile) -> Result<()> {
    let (a_name, b_name) = (a_dir.display(), b_dir.display());
    if a.scenario_sha256 != b.scenario_sha256 {
        bail!(
            "{b_name} is a shard of another scenario (SHA-256 {}…) than {a_name} ({}…)",
            &b.scenario_sha256.get(..12).unwrap_or_default(),
            &a.scenario_sha256.get(..12).unwrap_or_default()
        );
    }
    let differ = |what: &str, x: String, y: String| -> Result<()> {
        match x == y {
            true => Ok(()),
            false => bail!("shards of different {what}: {a_name} has {x}, {b_name} {y}"),
        }
    };
    differ("--runs N", a.runs.to_string(), b.runs.to_string())?;
    differ(
        "numbers of shards M",
        a.shard.count.to_string(),
        b.shard.count.to_string(),
    )?;
    differ("--keep", format!("{:?}", a.keep), format!("{:?}", b.keep))?;
    differ("gvdeploy versions", a.gvdeploy.clone(), b.gvdeploy.clone())
}

pub fn run(args: &MergeArgs) -> Result<()> {
    let dirs = folders(&args.shards)?;
    let out = std::path::absolute(&args.out).unwrap_or_else(|_| args.out.clone());
    if let Some(d) = dirs
        .iter()
        .find(|d| std::path::absolute(d).is_ok_and(|d| d == out))
    {
        bail!(
            "--out {} is one of the shards: merge into a folder of its own",
            d.display()
        );
    }
    let shards = gather(&dirs)?;
    let mut staging = Staging::new(&args.out)?;
    let runs_dir = staging.tmp_path("runs");
    let (mut rows, mut wall, mut kept) = (Vec::new(), 0.0, false);
    let mut runs = 0;
    for (dir, file) in shards.into_values() {
        for row in &file.rows {
            if row.kept {
                copy_run(dir.as_path(), &runs_dir, row.seed)?;
                kept = true;
            }
        }
        runs = file.runs;
        wall += file.wall_time_s;
        rows.extend(file.rows);
    }
    if kept {
        staging.register("runs");
    }
    super::conclude(staging, &rows, runs, wall, None, args.json, &args.out)
}

/// Copies a shard's `runs/seed-S.toml` into the merge's.
fn copy_run(shard_dir: &Path, runs_dir: &Path, seed: u64) -> Result<()> {
    let name = format!("seed-{seed}.toml");
    let from = shard_dir.join("runs").join(&name);
    let text = std::fs::read(&from).with_context(|| {
        format!(
            "{} lists run {seed} as kept but has no {}",
            shard_dir.display(),
            from.display()
        )
    })?;
    std::fs::create_dir_all(runs_dir)
        .and_then(|_| std::fs::write(runs_dir.join(&name), text))
        .with_context(|| format!("cannot write {}", runs_dir.display()))
}
