//! `gvdeploy sweep`: a Monte-Carlo campaign on the user's own scenario. Run `i` takes the seed
//! `seed + i` (the random start and the noise draws) and, per the `[sweep]` section, fault start
//! times and magnitudes within `R0`; runs go in parallel on all cores, one CSV row each in seed order
//! (with what was drawn), the same rows in Parquet, then a summary with percentiles and a histogram of the
//! margins. Each unsafe run (each run with `--keep all`) is written as `runs/seed-S.toml`, the
//! scenario exactly as flown; an unsafe run makes the sweep exit with code 3, naming that file.

//!
//! A sweep splits into shards (`--shard I/M`, or a Slurm array task's or Kubernetes Indexed
//! Job's environment), each run anywhere, and `gvdeploy sweep merge` puts them back together into
//! exactly what one machine writes (docs/clusters.md).

use crate::figures::plot;
use crate::outputs::files::print_stdout;
use crate::outputs::summary::UnsafeRun;
use crate::outputs::Staging;
use anyhow::{Context, Result};
use gvdeploy_scenario::ScenarioFile;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

mod draws;
mod merge;
mod parquet;
mod progress;
mod row;
mod shard;

use row::{Keep, Row, Status};
use shard::{Shard, ShardFile, Source};

#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    command: Option<SweepCommand>,
    /// The scenario file (its `[sweep]` section says what else to randomise).
    #[arg(required = true)]
    scenario: Option<PathBuf>,
    /// Number of runs.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    runs: u64,
    /// Parallel workers (default: the machine's cores).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=256))]
    jobs: Option<u64>,
    /// Output directory (default: the scenario's output directory, then `sweep/`); a shard
    /// writes in its folder `shard-I-of-M` inside it.
    #[arg(long)]
    out: Option<PathBuf>,
    /// No progress bar (and no progress lines in a log).
    #[arg(long)]
    quiet: bool,
    /// Print the sweep's summary as JSON (and an error as `{"error": {...}}`).
    #[arg(long)]
    json: bool,
    /// Which runs get their scenario, exactly as flown, in `runs/seed-S.toml` (so that
    /// `gvdeploy run runs/seed-S.toml` replays that row to the bit).
    #[arg(long, value_enum, default_value_t = Keep::Unsafe)]
    keep: Keep,
    /// Run only shard I of M (counting from 0): consecutive runs, the shards' sizes differing
    /// by at most one. Without it, a Slurm array task's SLURM_ARRAY_TASK_ID and
    /// SLURM_ARRAY_TASK_COUNT say which, or JOB_COMPLETION_INDEX with --shards M.
    #[arg(long, value_name = "I/M")]
    shard: Option<Shard>,
    /// The number of shards of a Kubernetes Indexed Job (its completions), the shard's index
    /// being JOB_COMPLETION_INDEX.
    #[arg(long, value_name = "M", value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    shards: Option<u64>,
}

#[derive(Debug, clap::Subcommand)]
enum SweepCommand {
    /// Put a sweep's shards back together: exactly what one machine's sweep writes (the wall
    /// time aside, the shards' sum), and its exit code. `gvdeploy sweep merge DIR/shard-* --out
    /// DIR` (a folder holding the shards works as well).
    Merge(merge::MergeArgs),
}

/// Nearest-rank percentiles 0, 5, 50, 95, 100 of the finite values.
#[derive(Debug, Serialize)]
struct Percentiles {
    p0: f64,
    p5: f64,
    p50: f64,
    p95: f64,
    p100: f64,
}

fn percentiles(values: impl Iterator<Item = f64>) -> Option<Percentiles> {
    let mut v: Vec<f64> = values.filter(|v| v.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    let at = |q: f64| crate::outputs::summary::nearest_rank(&v, q);
    (!v.is_empty()).then(|| Percentiles {
        p0: at(0.0),
        p5: at(0.05),
        p50: at(0.5),
        p95: at(0.95),
        p100: at(1.0),
    })
}

/// A shard's part in its summary.
#[derive(Debug, Serialize)]
struct ShardNote {
    index: u64,
    count: u64,
    /// The whole sweep's runs.
    of_runs: u64,
    source: Source,
    scenario_sha256: String,
}

#[derive(Debug, Serialize)]
struct SweepSummary {
    runs: u64,
    safe: usize,
    unsafe_runs: usize,
    refused: usize,
    /// The seeds of the unsafe runs (the first 100).
    unsafe_seeds: Vec<u64>,
    min_cell_margin: Option<Percentiles>,
    time_to_converge_s: Option<Percentiles>,
    max_model_deviation: Option<Percentiles>,
    max_altitude_error: Option<Percentiles>,
    fallback_steps: usize,
    clamped_steps: usize,
    wall_time_s: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    shard: Option<ShardNote>,
}

impl SweepArgs {
    /// Whether the answer, error included, is JSON.
    pub fn json(&self) -> bool {
        match &self.command {
            Some(SweepCommand::Merge(m)) => m.json(),
            None => self.json,
        }
    }
}

pub fn run(args: &SweepArgs) -> Result<()> {
    let path = match (&args.command, &args.scenario) {
        (Some(SweepCommand::Merge(m)), _) => return merge::run(m),
        (None, Some(path)) => path,
        (None, None) => anyhow::bail!("a scenario file is needed: gvdeploy sweep FILE --runs N"),
    };
    let file = gvdeploy_scenario::load(path)?;
    // the scenario itself must be valid; each run's draw is validated again
    file.plan()?;
    let env = |k: &str| std::env::var(k).ok();
    let shard = shard::resolve(args.shard, args.shards, args.runs, &env)?;
    crate::outputs::warnings::print(&crate::outputs::warnings::sweep_warnings(
        &file.scenario,
        &file.sweep,
    ));
    let started = Instant::now();
    let base_dir = (args.out.clone()).unwrap_or_else(|| file.output.directory.join("sweep"));
    let dir = shard.map_or(base_dir.clone(), |(s, _)| base_dir.join(s.folder()));
    let runs = shard.map_or(0..args.runs, |(s, _)| s.runs(args.runs));
    let label = match shard {
        Some((s, source)) => {
            let label = format!("shard {} of {}", s.index, s.count);
            eprintln!(
                "gvdeploy: sweep {label} (from {}): runs {} to {} of {}, seeds {} to {}, into {}",
                source.describe(s, &env),
                runs.start,
                runs.end - 1,
                args.runs,
                file.scenario.seed.wrapping_add(runs.start),
                file.scenario.seed.wrapping_add(runs.end - 1),
                dir.display()
            );
            label
        }
        None => "sweep".to_string(),
    };
    let mut staging = Staging::new(&dir)?;
    let jobs = args.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |j| j as usize,
    );
    let mut reporter = progress::Reporter::new(args.quiet, runs.end - runs.start, &label);
    let rows = fly(&file, runs, jobs, args.keep, &mut staging, &mut reporter)?;
    reporter.finish();
    let wall_time_s = started.elapsed().as_secs_f64();
    let note = match shard {
        Some((s, source)) => {
            let sha = gvdeploy_scenario::plan_file::scenario_sha256(&file)?;
            let record = ShardFile {
                format: shard::SHARD_FORMAT.into(),
                gvdeploy: env!("CARGO_PKG_VERSION").into(),
                scenario: path.clone(),
                scenario_sha256: sha.clone(),
                runs: args.runs,
                first_seed: file.scenario.seed,
                shard: s,
                source,
                out: base_dir,
                keep: args.keep,
                wall_time_s,
                rows: rows.clone(),
            };
            staging.write("shard.json", serde_json::to_string(&record)?.as_bytes())?;
            let (index, count, of_runs) = (s.index, s.count, args.runs);
            Some(ShardNote {
                index,
                count,
                of_runs,
                source,
                scenario_sha256: sha,
            })
        }
        None => None,
    };
    let ran = rows.len() as u64;
    conclude(staging, &rows, ran, wall_time_s, note, args.json, &dir)
}

/// Flies `runs` of `file` on `jobs` workers; the rows in seed order, each kept scenario
/// written in the staging's `runs/`.
fn fly(
    file: &ScenarioFile,
    runs: std::ops::Range<u64>,
    jobs: usize,
    keep: Keep,
    staging: &mut Staging,
    reporter: &mut progress::Reporter,
) -> Result<Vec<Row>> {
    let runs_dir = staging.tmp_path("runs");
    let base = file.scenario.seed;
    let next = AtomicU64::new(runs.start);
    let mut rows: Vec<Row> = Vec::with_capacity((runs.end - runs.start) as usize);
    let (tx, rx) = std::sync::mpsc::sync_channel::<Row>(4 * jobs);
    let mut unsafe_runs = 0;
    let written: Result<()> = std::thread::scope(|s| {
        for _ in 0..jobs {
            let tx = tx.clone();
            let (next, end) = (&next, runs.end);
            s.spawn(move || loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let row = || row::one_run(file, base.wrapping_add(i), keep);
                if i >= end || tx.send(row()).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        for mut row in rx {
            if let Some(text) = row.scenario.take() {
                write_run(&runs_dir, row.seed, &text)?;
            }
            unsafe_runs += usize::from(row.status == Status::Unsafe);
            reporter.inc(unsafe_runs);
            rows.push(row);
        }
        Ok(())
    });
    written?;
    if rows.iter().any(|r| r.kept) {
        staging.register("runs");
    }
    rows.sort_by_key(|r| r.seed.wrapping_sub(base));
    Ok(rows)
}

/// Writes `runs/seed-S.toml`.
fn write_run(runs_dir: &Path, seed: u64, text: &str) -> Result<()> {
    std::fs::create_dir_all(runs_dir)
        .and_then(|_| std::fs::write(runs_dir.join(format!("seed-{seed}.toml")), text))
        .with_context(|| format!("cannot write {}", runs_dir.display()))
}

/// Writes `sweep.csv`, `sweep.parquet`, the summary and the margins' histogram of `rows` (in
/// seed order, of a sweep or shard of `runs`) beside what `staging` holds, commits it, says
/// so and exits as the runs say: 3 when one was unsafe.
fn conclude(
    mut staging: Staging,
    rows: &[Row],
    runs: u64,
    wall_time_s: f64,
    shard: Option<ShardNote>,
    json_out: bool,
    dir: &Path,
) -> Result<()> {
    let mut csv = String::with_capacity(128 * (rows.len() + 1));
    csv += row::CSV_HEADER;
    for r in rows {
        csv += "\n";
        csv += &r.csv();
    }
    csv += "\n";
    staging.write("sweep.csv", csv.as_bytes())?;
    parquet::write(&staging.path("sweep.parquet"), rows)?;
    let summary = summarise(rows, runs, wall_time_s, shard);
    let flown: Vec<f64> = rows.iter().filter_map(|r| r.min_cell_margin).collect();
    let title = format!("Smallest cell margin over {} runs", flown.len());
    let hist = plot::histogram(
        &flown,
        30,
        &title,
        "smallest margin of a real position in its cell [m]",
    );
    staging.write("margins.svg", hist.finish()?.as_bytes())?;
    hist.finish_png(&staging.path("margins.png"))?;
    let json = serde_json::to_string_pretty(&summary)?;
    staging.write("sweep_summary.json", json.as_bytes())?;
    let written = staging.commit()?;
    if json_out {
        print_stdout(&format!("{json}\n"))?;
    } else {
        print_stdout(&table(&summary, &written))?;
    }
    verdict(rows, runs, dir)
}

fn summarise(rows: &[Row], runs: u64, wall_time_s: f64, shard: Option<ShardNote>) -> SweepSummary {
    let flown: Vec<&Row> = rows
        .iter()
        .filter(|r| r.status != Status::Refused)
        .collect();
    let unsafe_seeds: Vec<u64> = (rows.iter())
        .filter(|r| r.status == Status::Unsafe)
        .map(|r| r.seed)
        .collect();
    SweepSummary {
        runs,
        safe: rows.iter().filter(|r| r.status == Status::Safe).count(),
        unsafe_runs: unsafe_seeds.len(),
        refused: rows.len() - flown.len(),
        unsafe_seeds: unsafe_seeds.iter().copied().take(100).collect(),
        min_cell_margin: percentiles(flown.iter().filter_map(|r| r.min_cell_margin)),
        time_to_converge_s: percentiles(flown.iter().filter_map(|r| r.time_to_converge)),
        max_model_deviation: percentiles(flown.iter().filter_map(|r| r.max_model_deviation)),
        max_altitude_error: percentiles(flown.iter().filter_map(|r| r.max_altitude_error)),
        fallback_steps: flown.iter().map(|r| r.fallback_steps).sum(),
        clamped_steps: flown.iter().map(|r| r.clamped_steps).sum(),
        wall_time_s,
        shard,
    }
}

/// Exit 3 naming the first unsafe run's file to replay, if a run was unsafe.
fn verdict(rows: &[Row], runs: u64, dir: &Path) -> Result<()> {
    let unsafe_seeds: Vec<u64> = (rows.iter())
        .filter(|r| r.status == Status::Unsafe)
        .map(|r| r.seed)
        .collect();
    let broke: Vec<u64> = (rows.iter())
        .filter(|r| r.status == Status::Unsafe && !r.breach_beyond)
        .map(|r| r.seed)
        .collect();
    let replay = |seed: &u64| dir.join("runs").join(format!("seed-{seed}.toml"));
    let (n, beyond) = (unsafe_seeds.len(), unsafe_seeds.len() - broke.len());
    // a breach by an agent flying beyond its rectangle is the study declared, not a broken
    // guarantee: said apart, and the run to replay is one that broke a guarantee if any did
    let what = match (broke.first(), unsafe_seeds.first()) {
        (_, None) => return Ok(()),
        (Some(seed), _) if beyond == 0 => format!(
            "{n} of {runs} runs broke their guarantee; replay the first, exactly as flown, with `gvdeploy run {}`",
            replay(seed).display()
        ),
        (Some(seed), _) => format!(
            "{n} of {runs} runs had a breach: {} broke a guarantee, {beyond} by an agent flying a fault declared beyond its rectangle; replay the first that broke one, exactly as flown, with `gvdeploy run {}`",
            broke.len(),
            replay(seed).display()
        ),
        (None, Some(seed)) => format!(
            "{n} of {runs} runs had a breach, each by an agent flying a fault declared beyond its rectangle (outside the guarantees, as declared; none broke a guarantee); replay the first, exactly as flown, with `gvdeploy run {}`",
            replay(seed).display()
        ),
    };
    Err(UnsafeRun::new(what, dir).into())
}

fn table(s: &SweepSummary, written: &[PathBuf]) -> String {
    let mut t = format!(
        "{} runs in {:.1} s: {} safe, {} unsafe, {} refused by validate; fallbacks {}, clamped duty cycles {}\n",
        s.runs, s.wall_time_s, s.safe, s.unsafe_runs, s.refused, s.fallback_steps, s.clamped_steps
    );
    let mut line = |name: &str, p: &Option<Percentiles>| {
        if let Some(p) = p {
            t += &format!(
                "{name:<32} p0 {:.4}  p5 {:.4}  p50 {:.4}  p95 {:.4}  p100 {:.4}\n",
                p.p0, p.p5, p.p50, p.p95, p.p100
            );
        }
    };
    line("smallest cell margin [m]", &s.min_cell_margin);
    line("time to converge [s]", &s.time_to_converge_s);
    line("largest deviation from (1) [m]", &s.max_model_deviation);
    line("largest altitude error [m]", &s.max_altitude_error);
    t += "wrote:";
    for w in written {
        t += &format!(" {}", w.display());
    }
    t
}
