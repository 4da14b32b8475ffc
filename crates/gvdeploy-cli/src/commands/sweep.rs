//! `gvdeploy sweep`: a Monte-Carlo campaign on the user's own scenario. Run `i` takes the seed
//! `seed + i` (the random start and the noise draws) and, per the `[sweep]` section, fault start
//! times and magnitudes within `R0`; runs go in parallel on all cores, one CSV row each as it
//! finishes (with what was drawn), then a summary with percentiles and a histogram of the
//! margins. Each unsafe run (each run with `--keep all`) is written as `runs/seed-S.toml`, the
//! scenario exactly as flown; an unsafe run makes the sweep exit with code 3, naming that file.

use crate::figures::plot;
use crate::outputs::files::print_stdout;
use crate::outputs::summary::{Progress, UnsafeRun};
use crate::outputs::Staging;
use anyhow::{Context, Result};
use gvdeploy::geometry::Vec2;
use gvdeploy::plant::Vehicle;
use gvdeploy::sim::{Scenario, Simulation};
use gvdeploy_scenario::ScenarioFile;
use serde::Serialize;
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

mod draws;

use draws::{describe_draws, draw};

#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// The scenario file (its `[sweep]` section says what else to randomise).
    scenario: PathBuf,
    /// Number of runs.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    runs: u64,
    /// Parallel workers (default: the machine's cores).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=256))]
    jobs: Option<u64>,
    /// Output directory (default: the scenario's output directory, then `sweep/`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Print the sweep's summary as JSON (and an error as `{"error": {...}}`).
    #[arg(long)]
    json: bool,
    /// Which runs get their scenario, exactly as flown, in `runs/seed-S.toml` (so that
    /// `gvdeploy run runs/seed-S.toml` replays that row to the bit).
    #[arg(long, value_enum, default_value_t = Keep::Unsafe)]
    keep: Keep,
}

/// `--keep`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Keep {
    /// The unsafe runs.
    Unsafe,
    /// Every run.
    All,
}

/// One run's figures.
#[derive(Debug, Clone)]
struct Row {
    seed: u64,
    /// `None`: refused by `validate` (the reason); else whether it was safe.
    outcome: Result<bool, String>,
    /// Whether its first breach was by an agent flying a fault declared beyond its rectangle
    /// (outside the guarantees, as declared).
    breach_beyond: bool,
    min_cell_margin: f64,
    fallback_steps: usize,
    clamped_steps: usize,
    time_to_converge: Option<f64>,
    max_altitude_error: Option<f64>,
    max_model_deviation: f64,
    /// The covering radius at the end (m).
    covering_radius: Option<f64>,
    /// What was drawn beyond the seed, `key=value` separated by `;`.
    draws: String,
    /// The scenario as flown, for `runs/seed-S.toml` (kept per `--keep`).
    scenario: Option<String>,
}

impl Row {
    fn csv(&self) -> String {
        let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6}"));
        let (status, reason) = match &self.outcome {
            Ok(true) => ("safe", String::new()),
            Ok(false) => ("unsafe", String::new()),
            Err(r) => ("refused", format!("\"{}\"", r.replace('"', "'"))),
        };
        format!(
            "{},{status},{:.6},{},{},{},{},{:.6},{},\"{}\",{reason}",
            self.seed,
            self.min_cell_margin,
            self.fallback_steps,
            self.clamped_steps,
            opt(self.time_to_converge),
            opt(self.max_altitude_error),
            self.max_model_deviation,
            opt(self.covering_radius),
            self.draws
        )
    }
}

/// Runs a validated simulation to its end; the row of its figures.
fn simulate(mut sim: Simulation<Vehicle>, seed: u64) -> Row {
    // convergence as summary.json has it (every nominal within 5 cm of its centre from then on)
    let mut progress = Progress::new(sim.scenario().controller.ts());
    let mut real: Vec<Vec2> = Vec::new();
    while !sim.finished() {
        let step = sim.step();
        progress.observe(step);
        real.clear();
        real.extend(step.agents.iter().map(|a| a.real));
    }
    let sc = sim.scenario();
    let covering = gvdeploy::voronoi::covering_radius_free(&sc.workspace, &sc.obstacles, &real);
    let m = sim.monitor();
    let time_to_converge = progress.converged_at();
    let beyond = |agent: usize| (sc.faults.iter()).any(|f| f.beyond_rectangle && f.agent == agent);
    Row {
        seed,
        outcome: Ok(m.safe()),
        breach_beyond: m.first_violation.as_ref().is_some_and(|v| beyond(v.agent)),
        min_cell_margin: m.min_cell_margin,
        fallback_steps: m.fallback_steps,
        clamped_steps: sim.plants().iter().map(Vehicle::clamped_steps).sum(),
        time_to_converge,
        max_altitude_error: m.max_altitude_error,
        max_model_deviation: m.max_model_deviation.iter().copied().fold(0.0, f64::max),
        covering_radius: covering,
        draws: String::new(),
        scenario: None,
    }
}

fn one_run(file: &ScenarioFile, seed: u64, keep: Keep) -> Row {
    let sc = draw(file, seed);
    let draws = describe_draws(file, &sc);
    // the scenario exactly as flown: the draws in place, no [sweep] left to redraw them
    let mut flown = file.clone();
    flown.scenario = sc.clone();
    flown.sweep = Default::default();
    let mut row = flight(sc, seed);
    if keep == Keep::All || row.outcome == Ok(false) {
        row.scenario = gvdeploy_scenario::to_toml(&flown).ok();
    }
    row.draws = draws;
    row
}

fn flight(sc: Scenario, seed: u64) -> Row {
    let refused = |reason: String| Row {
        seed,
        outcome: Err(reason),
        breach_beyond: false,
        min_cell_margin: f64::NAN,
        fallback_steps: 0,
        clamped_steps: 0,
        time_to_converge: None,
        max_altitude_error: None,
        max_model_deviation: f64::NAN,
        covering_radius: None,
        draws: String::new(),
        scenario: None,
    };
    let plan = match sc.clone().plan() {
        Ok(plan) => plan,
        Err(e) => return refused(e.to_string()),
    };
    let result = Simulation::flown(plan, |_| 0).map(|sim| simulate(sim, seed));
    result.unwrap_or_else(|e| refused(e.to_string()))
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
}

impl SweepArgs {
    /// Whether the answer, error included, is JSON.
    pub fn json(&self) -> bool {
        self.json
    }
}

pub fn run(args: &SweepArgs) -> Result<()> {
    let file = gvdeploy_scenario::load(&args.scenario)?;
    // the scenario itself must be valid; each run's draw is validated again
    file.plan()?;
    crate::outputs::warnings::print(&crate::outputs::warnings::sweep_warnings(
        &file.scenario,
        &file.sweep,
    ));
    let started = Instant::now();
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| file.output.directory.join("sweep"));
    let mut staging = Staging::new(&dir)?;
    let jobs = args.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |j| j as usize,
    );
    let template = "{spinner} sweeping [{bar:40}] {pos}/{len} runs, {msg}";
    let bar = crate::outputs::fleet_run::bar(args.quiet, args.runs, template);
    let path = staging.path("sweep.csv");
    let csv =
        std::fs::File::create(&path).with_context(|| format!("cannot write {}", path.display()))?;
    let mut csv = BufWriter::new(csv);
    writeln!(csv, "seed,status,min_cell_margin,fallback_steps,clamped_steps,time_to_converge_s,max_altitude_error,max_model_deviation,covering_radius,draws,reason")?;
    let runs_dir = staging.tmp_path("runs");
    let mut kept = 0usize;
    let base = file.scenario.seed;
    let next = AtomicU64::new(0);
    let mut rows: Vec<Row> = Vec::with_capacity(args.runs as usize);
    let (tx, rx) = std::sync::mpsc::sync_channel::<Row>(4 * jobs);
    let written: Result<()> = std::thread::scope(|s| {
        for _ in 0..jobs {
            let tx = tx.clone();
            let (file, next) = (&file, &next);
            s.spawn(move || loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let row = || one_run(file, base.wrapping_add(i), args.keep);
                if i >= args.runs || tx.send(row()).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        for mut row in rx {
            writeln!(csv, "{}", row.csv()).context("cannot write sweep.csv")?;
            if let Some(text) = row.scenario.take() {
                std::fs::create_dir_all(&runs_dir)
                    .and_then(|_| {
                        std::fs::write(runs_dir.join(format!("seed-{}.toml", row.seed)), text)
                    })
                    .with_context(|| format!("cannot write {}", runs_dir.display()))?;
                kept += 1;
            }
            bar.inc(1);
            let unsafe_so_far = rows.iter().filter(|r| r.outcome == Ok(false)).count();
            bar.set_message(format!("{unsafe_so_far} unsafe"));
            rows.push(row);
        }
        Ok(())
    });
    written?;
    csv.flush().context("cannot write sweep.csv")?;
    if kept > 0 {
        staging.register("runs");
    }
    bar.finish_and_clear();
    rows.sort_by_key(|r| r.seed);
    let flown: Vec<&Row> = rows.iter().filter(|r| r.outcome.is_ok()).collect();
    let unsafe_seeds: Vec<u64> = rows
        .iter()
        .filter(|r| r.outcome == Ok(false))
        .map(|r| r.seed)
        .collect();
    let summary = SweepSummary {
        runs: args.runs,
        safe: rows.iter().filter(|r| r.outcome == Ok(true)).count(),
        unsafe_runs: unsafe_seeds.len(),
        refused: rows.len() - flown.len(),
        unsafe_seeds: unsafe_seeds.iter().copied().take(100).collect(),
        min_cell_margin: percentiles(flown.iter().map(|r| r.min_cell_margin)),
        time_to_converge_s: percentiles(flown.iter().filter_map(|r| r.time_to_converge)),
        max_model_deviation: percentiles(flown.iter().map(|r| r.max_model_deviation)),
        max_altitude_error: percentiles(flown.iter().filter_map(|r| r.max_altitude_error)),
        fallback_steps: flown.iter().map(|r| r.fallback_steps).sum(),
        clamped_steps: flown.iter().map(|r| r.clamped_steps).sum(),
        wall_time_s: started.elapsed().as_secs_f64(),
    };
    let margins: Vec<f64> = flown.iter().map(|r| r.min_cell_margin).collect();
    let title = format!("Smallest cell margin over {} runs", flown.len());
    let hist = plot::histogram(
        &margins,
        30,
        &title,
        "smallest margin of a real position in its cell [m]",
    );
    staging.write("margins.svg", hist.finish()?.as_bytes())?;
    hist.finish_png(&staging.path("margins.png"))?;
    let json = serde_json::to_string_pretty(&summary)?;
    staging.write("sweep_summary.json", json.as_bytes())?;
    let written = staging.commit()?;
    if args.json {
        print_stdout(&format!("{json}\n"))?;
    } else {
        print_stdout(&table(&summary, &written))?;
    }
    let broke: Vec<u64> = (rows.iter())
        .filter(|r| r.outcome == Ok(false) && !r.breach_beyond)
        .map(|r| r.seed)
        .collect();
    let replay = |seed: &u64| dir.join("runs").join(format!("seed-{seed}.toml"));
    let (n, beyond) = (unsafe_seeds.len(), unsafe_seeds.len() - broke.len());
    // a breach by an agent flying beyond its rectangle is the study declared, not a broken
    // guarantee: said apart, and the run to replay is one that broke a guarantee if any did
    let what = match (broke.first(), unsafe_seeds.first()) {
        (_, None) => return Ok(()),
        (Some(seed), _) if beyond == 0 => format!(
            "{n} of {} runs broke their guarantee; replay the first, exactly as flown, with `gvdeploy run {}`",
            args.runs,
            replay(seed).display()
        ),
        (Some(seed), _) => format!(
            "{n} of {} runs had a breach: {} broke a guarantee, {beyond} by an agent flying a fault declared beyond its rectangle; replay the first that broke one, exactly as flown, with `gvdeploy run {}`",
            args.runs,
            broke.len(),
            replay(seed).display()
        ),
        (None, Some(seed)) => format!(
            "{n} of {} runs had a breach, each by an agent flying a fault declared beyond its rectangle (outside the guarantees, as declared; none broke a guarantee); replay the first, exactly as flown, with `gvdeploy run {}`",
            args.runs,
            replay(seed).display()
        ),
    };
    Err(UnsafeRun::new(what, &dir).into())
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
