//! `gvdeploy run`: the paper's scenario, or a scenario file, simulated end to end.

use crate::figures;
use crate::files::print_stdout;
use crate::outputs::{step_line, Staging};
use crate::summary::Summary;
use anyhow::{bail, Context, Result};
use gvdeploy::plant::{Plant, PointMass, Quadrotor};
use gvdeploy::sim::{PlantModel, Simulation, StepRecord};
use gvdeploy_scenario::{self as scenario_file, OutputSpec, ScenarioFile};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::{BufWriter, IsTerminal, Write};
use std::path::PathBuf;
use std::time::Instant;

/// The plant of `--plant`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PlantArg {
    /// The paper's position model (1): x(k+1) = x(k) + Ts v(k).
    Integrator,
    /// Nonlinear quadrotors with 1 ms LQR inner loops (Section IV).
    Quadrotor,
}

#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// A scenario file (TOML; `gvdeploy init` writes one to start from). Without it: the paper's
    /// scenario.
    scenario: Option<PathBuf>,
    /// The plant the agents drive (overrides the scenario's).
    #[arg(long, value_enum)]
    plant: Option<PlantArg>,
    /// Output directory (overrides the scenario's; default out/).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Seed of the random feasible start and of sensor noise.
    #[arg(long)]
    seed: Option<u64>,
    /// Simulated time (s).
    #[arg(long)]
    duration: Option<f64>,
    /// Write every N-th 1 ms sample of the quadrotors to trajectory.csv (overrides the scenario's).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    decimation: Option<u64>,
    /// Threads the agents step on (default: one per core); the run is the same for any number.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
    threads: Option<u64>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Print the summary as JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &RunArgs) -> Result<()> {
    match args.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n as usize)
            .build()
            .context("cannot start the threads")?
            .install(|| run_here(args)),
        None => run_here(args),
    }
}

fn run_here(args: &RunArgs) -> Result<()> {
    let mut file = match &args.scenario {
        Some(path) => gvdeploy_scenario::load(path)?,
        None => ScenarioFile::paper(),
    };
    let scenario = &mut file.scenario;
    if let Some(seed) = args.seed {
        scenario.seed = seed;
    }
    if let Some(d) = args.duration {
        if !(d.is_finite() && d >= scenario.controller.ts()) {
            bail!(
                "--duration must be a number of seconds >= Ts = {} s, got {d}",
                scenario.controller.ts()
            );
        }
        scenario.duration = d;
    }
    match args.plant {
        Some(PlantArg::Integrator) => scenario.plant = PlantModel::PointMass,
        Some(PlantArg::Quadrotor) => scenario.plant = PlantModel::Quadrotor(file.quadrotor.clone()),
        None => {}
    }
    if let Some(o) = &args.out {
        file.output.directory = o.clone();
    }
    if let Some(d) = args.decimation {
        file.output.decimation = d as usize;
    }
    let started = Instant::now();
    check_memory(&file.scenario, &file.output)?;
    let plan = file.validate()?;
    let scenario = file.scenario.clone();
    let output = file.output.clone();
    let detail = output.detail(scenario.agents.len());
    match (&scenario.plant, plan.inner_loops().cloned()) {
        (PlantModel::Quadrotor(q), Some(gains)) => {
            let log = if output.trajectory {
                output.decimation
            } else {
                0
            };
            let q = q.clone();
            // the 1 ms log of the detail agents only (a thousand samples a second each)
            let mut next = 0;
            let sim = Simulation::from_plan(scenario, plan, |x| {
                let logged = detail.binary_search(&next).is_ok();
                next += 1;
                let every = if logged { log } else { 0 };
                Quadrotor::with_gains(q.clone(), gains.clone(), x).log_every(every)
            })
            .map_err(|e| file.explain(&e))?;
            execute(sim, &output, args, started)
        }
        _ => {
            let sim = Simulation::from_plan(scenario, plan, PointMass::new)
                .map_err(|e| file.explain(&e))?;
            execute(sim, &output, args, started)
        }
    }
}

/// What the run's outputs need of a plant beyond [`Plant`]: its saturation count and, for the
/// quadrotor, its 1 ms log.
trait Logged: Plant {
    /// Inner steps with clamped inputs.
    fn clamped_steps(&self) -> usize {
        0
    }
    /// The full-state log, if the plant keeps one.
    fn log(&self) -> Option<&[gvdeploy::plant::QuadrotorSample]> {
        None
    }
    /// The title of Fig. 3 for this plant.
    const TITLE: &'static str;
}

impl Logged for PointMass {
    const TITLE: &'static str = "Deployment on the point-mass model";
}

impl Logged for Quadrotor {
    fn clamped_steps(&self) -> usize {
        Quadrotor::clamped_steps(self)
    }
    fn log(&self) -> Option<&[gvdeploy::plant::QuadrotorSample]> {
        Some(self.samples())
    }
    const TITLE: &'static str = "Deployment of the quadrotor fleet (Fig. 3)";
}

/// Runs a simulation, writes the outputs, prints the summary.
fn execute<P: Logged>(
    mut sim: Simulation<P>,
    output: &OutputSpec,
    args: &RunArgs,
    started: Instant,
) -> Result<()> {
    // created only once the scenario is known to be valid: a refused run leaves nothing behind
    let mut staging = Staging::new(&output.directory)?;
    let bar = if args.quiet || !std::io::stdout().is_terminal() {
        ProgressBar::hidden()
    } else {
        let bar = ProgressBar::new(sim.total_steps() as u64);
        if let Ok(style) = ProgressStyle::with_template(
            "{spinner} simulating [{bar:40}] {pos}/{len} steps ({per_sec}), t = {msg}",
        ) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar
    };
    let mut steps_out = if output.steps {
        let path = staging.path("steps.jsonl");
        let f = std::fs::File::create(&path)
            .with_context(|| format!("cannot write {}", path.display()))?;
        Some(BufWriter::new(f))
    } else {
        None
    };
    let mut positions_out = if output.positions {
        let path = staging.path("positions.csv");
        let f = std::fs::File::create(&path)
            .with_context(|| format!("cannot write {}", path.display()))?;
        let mut w = BufWriter::new(f);
        writeln!(w, "t,agent,real_x,real_y,nominal_x,nominal_y")
            .context("cannot write positions.csv")?;
        Some(w)
    } else {
        None
    };
    // the full record of the detail agents (and Fig. 4's) stays in memory, the fleet's last step
    let n = sim.agents().len();
    let detail = output.detail(n);
    let shown = figures::fig4_agents(n, &detail);
    let mut tracked: Vec<usize> = detail.iter().chain(&shown).copied().collect();
    tracked.sort_unstable();
    tracked.dedup();
    let total = sim.total_steps();
    let mut tracks: Vec<StepRecord> = Vec::with_capacity(total);
    let mut last = StepRecord::default();
    for k in 0..total {
        let rec = sim.step();
        if let Some(w) = steps_out.as_mut() {
            writeln!(w, "{}", step_line(rec, &detail)?).context("cannot write steps.jsonl")?;
        }
        if let Some(w) = positions_out.as_mut() {
            write_positions(w, rec).context("cannot write positions.csv")?;
        }
        bar.set_message(format!("{:.1} s", rec.t));
        tracks.push(StepRecord {
            t: rec.t,
            agents: tracked.iter().map(|&i| rec.agents[i].clone()).collect(),
        });
        if k + 1 == total {
            last = rec.clone();
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    for (w, name) in [
        (steps_out.take(), "steps.jsonl"),
        (positions_out.take(), "positions.csv"),
    ] {
        if let Some(mut w) = w {
            w.flush().with_context(|| format!("cannot write {name}"))?;
        }
    }
    let sim_time = started.elapsed().as_secs_f64();

    let sc = sim.scenario();
    let s_sums: Vec<_> = sim
        .agents()
        .iter()
        .map(|a| a.design().s_sum.clone())
        .collect();
    let title = P::TITLE;
    if output.figures {
        let fig3 = || figures::fig3(&sc.workspace, &last, &tracks, &s_sums, title);
        figures::write_both(&mut staging, "fig3", fig3().finish(), |p| {
            fig3().finish_png(p)
        })?;
        let fig4 = || figures::fig4(&tracks, &shown);
        figures::write_both(&mut staging, "fig4", fig4().finish(), |p| {
            fig4().finish_png(p)
        })?;
    }
    let logs: Vec<(usize, &[gvdeploy::plant::QuadrotorSample])> = (sim.plants().iter())
        .enumerate()
        .filter_map(|(i, p)| p.log().filter(|l| !l.is_empty()).map(|l| (i, l)))
        .collect();
    if output.trajectory && !logs.is_empty() {
        write_trajectory(&mut staging, &logs)?;
    }

    let clamped = sim.plants().iter().map(Logged::clamped_steps).sum();
    let summary = Summary::new(sc, sim.monitor(), &last, total, clamped, sim_time);
    let json = serde_json::to_string_pretty(&summary)?;
    staging.write("summary.json", json.as_bytes())?;
    let written = staging.commit()?;
    if args.json {
        print_stdout(&json)?;
    } else {
        print_stdout(&summary.table(&written))?;
    }
    // the outputs are written either way: they are what shows how the run broke
    match summary.unsafe_run(&output.directory) {
        Some(e) => Err(e.into()),
        None => Ok(()),
    }
}

/// Bytes a simulated agent takes, with margin: the scaling benchmark measured a peak of
/// 991 MiB for 100,000 point-mass agents (10.4 KB each; docs/benchmarks.md).
const BYTES_PER_AGENT: f64 = 12.0 * 1024.0;
/// Bytes of one agent's full record of one step kept for the figures (cell, plan and the rest).
const BYTES_PER_RECORD: f64 = 512.0;

/// Refuses a run whose memory estimate exceeds what the machine has available (Linux's
/// `MemAvailable`; no check where it cannot be read): before any work, with the figures.
fn check_memory(sc: &gvdeploy::sim::Scenario, output: &scenario_file::OutputSpec) -> Result<()> {
    let n = sc.agents.len();
    // before validation: a value it will refuse makes no estimate
    let steps = (sc.duration / sc.controller.ts()).round() + 1.0;
    let detail = output.detail(n).len() as f64;
    let mut need = n as f64 * BYTES_PER_AGENT + (detail + 2.0) * steps * BYTES_PER_RECORD;
    if let PlantModel::Quadrotor(q) = &sc.plant {
        if output.trajectory {
            let samples = sc.duration / q.inner_dt / output.decimation as f64;
            let sample = std::mem::size_of::<gvdeploy::plant::QuadrotorSample>() as f64;
            need += detail * samples * sample;
        }
    }
    let Some(available) = available_bytes().filter(|_| need.is_finite()) else {
        return Ok(());
    };
    if need > available {
        let gib = |b: f64| b / (1u64 << 30) as f64;
        bail!(
            "{n} agents over {steps} steps need about {:.1} GiB, and {:.1} GiB are available; use fewer agents, fewer detail_agents, a shorter duration or a larger decimation",
            gib(need),
            gib(available)
        );
    }
    Ok(())
}

/// `MemAvailable` of `/proc/meminfo`, in bytes.
fn available_bytes() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// One row per agent: `t, agent (1-based), real, nominal`.
fn write_positions(w: &mut impl Write, rec: &StepRecord) -> std::io::Result<()> {
    for a in &rec.agents {
        let (r, m) = (a.real, a.nominal);
        writeln!(w, "{},{},{},{},{},{}", rec.t, a.id + 1, r.x, r.y, m.x, m.y)?;
    }
    Ok(())
}

fn write_trajectory(
    staging: &mut Staging,
    logs: &[(usize, &[gvdeploy::plant::QuadrotorSample])],
) -> Result<()> {
    let path = staging.path("trajectory.csv");
    let file =
        std::fs::File::create(&path).with_context(|| format!("cannot write {}", path.display()))?;
    let mut w = BufWriter::new(file);
    writeln!(
        w,
        "t,agent,x,y,z,phi,theta,psi,vx,vy,vz,wx,wy,wz,u1,u2,u3,u4"
    )?;
    let n = logs.iter().map(|(_, l)| l.len()).min().unwrap_or(0);
    for k in 0..n {
        for (i, log) in logs {
            let s = &log[k];
            write!(w, "{:.3},{}", s.t, i + 1)?;
            for v in s.state.iter().chain(s.duty.iter()) {
                write!(w, ",{v:.6}")?;
            }
            writeln!(w)?;
        }
    }
    w.flush().context("cannot write trajectory.csv")
}
