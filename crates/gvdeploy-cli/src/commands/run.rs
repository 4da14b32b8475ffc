//! `gvdeploy run`: the paper's scenario, or a scenario file, simulated end to end.

use crate::outputs::fleet_run::{execute, FleetRun, Shown};
use crate::outputs::Staging;
use anyhow::{bail, Context, Result};
use gvdeploy::geometry::ConvexPolygon;
use gvdeploy::plant::{QuadrotorSample, Vehicle};
use gvdeploy::sim::{FleetPlan, PlantModel, SafetyMonitor, Scenario, Simulation, StepRecord};
use gvdeploy_fleet::launcher::{self, TransportArgs};
use gvdeploy_scenario::{self as scenario_file, Overrides, PlantChoice, ScenarioFile};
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
// `--duration -5` is a value the scenario's rules refuse, not an unknown flag
#[command(allow_negative_numbers = true)]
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
    /// Also write replay.html, the run replayed in a browser (needs steps.jsonl).
    #[arg(long)]
    replay: bool,
    /// Also write the deployment as an animated GIF (Fig. 3 over time, 4× real time).
    #[arg(long, value_name = "FILE.gif")]
    animate: Option<PathBuf>,
    /// Also write the run as an MCAP recording of ROS 2 messages (Foxglove, rosbag2 readers):
    /// the agents' poses, commands, cells and markers at every step, a quadrotor's odometry at
    /// every sample of trajectory.csv.
    #[arg(long, value_name = "FILE.mcap")]
    mcap: Option<PathBuf>,
    /// How --mcap compresses its chunks (sizes: docs/benchmarks.md, "MCAP compression").
    #[arg(long, value_enum, default_value_t, value_name = "KIND")]
    mcap_compression: crate::outputs::recorder::McapCompression,
    /// Serve the run live to Foxglove (a WebSocket server; default 127.0.0.1:8765, loopback
    /// only unless an address is given) with the channels of --mcap.
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = "127.0.0.1:8765")]
    foxglove: Option<std::net::SocketAddr>,
    /// Pace the run at simulated time (one second a second), for a live view to follow.
    #[arg(long)]
    realtime: bool,
    #[command(flatten)]
    transport: TransportArgs,
}

impl RunArgs {
    /// Whether the answer, error included, is JSON.
    pub fn json(&self) -> bool {
        self.json
    }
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

/// The run's overrides of the scenario file.
fn overrides(args: &RunArgs) -> Overrides {
    Overrides {
        seed: args.seed,
        duration: args.duration,
        plant: args.plant.map(|p| match p {
            PlantArg::Integrator => PlantChoice::Integrator,
            PlantArg::Quadrotor => PlantChoice::Quadrotor,
        }),
        decimation: args.decimation.map(|d| d as usize),
    }
}

fn run_here(args: &RunArgs) -> Result<()> {
    args.transport.check()?;
    let mut file = match &args.scenario {
        Some(path) => gvdeploy_scenario::load(path)?,
        None => ScenarioFile::paper(),
    };
    let overrides = overrides(args);
    overrides.apply(&mut file)?;
    if let Some(o) = &args.out {
        file.output.directory = o.clone();
    }
    let started = Instant::now();
    // two threads for the four figures, each loading the font once while the scenario is
    // validated (four fresh threads loaded it four times)
    let painters = if file.output.figures {
        Some(crate::figures::raster::Painters::start(2)?)
    } else {
        None
    };
    check_memory(&file.scenario, &file.output)?;
    let plan = file.plan()?;
    crate::outputs::warnings::print(&crate::outputs::warnings::run_warnings(
        &file.scenario,
        &file.output,
    ));
    if let Some(a) = &args.animate {
        if !a.extension().is_some_and(|e| e.eq_ignore_ascii_case("gif")) {
            bail!(
                "--animate {}: allowed: a .gif file (no video encoder is built in)",
                a.display()
            );
        }
    }
    if let Some(m) = &args.mcap {
        crate::outputs::files::check_target("--mcap", m)?;
    }
    if args.realtime && args.foxglove.is_none() {
        bail!("--realtime paces a live view; allowed: with --foxglove");
    }
    if args.replay && !file.output.steps {
        bail!("--replay needs steps.jsonl; the scenario's [output] steps is false");
    }
    let shown = Shown {
        quiet: args.quiet,
        json: args.json,
        // a seed beyond TOML's integers has no file form: the run goes on without one
        scenario_toml: gvdeploy_scenario::to_toml(&file).ok(),
        replay: args.replay,
        animate: args.animate.clone(),
        mcap: args.mcap.clone(),
        mcap_compression: args.mcap_compression,
        foxglove: args.foxglove.map(|a| (a, args.realtime)),
        painters,
    };
    let output = file.output.clone();
    if args.transport.distributed() {
        let mut staging = Staging::new(&output.directory)?;
        let bar = crate::outputs::fleet_run::progress(args.quiet, file.scenario.steps() + 1);
        let dir = staging.path("agents");
        crate::outputs::warnings::print(&args.transport.warnings(&plan));
        let mut told = |steps: u64| bar.set_position(steps);
        let launched = launcher::launch(&args.transport, &file, plan, &dir, &mut told);
        bar.finish_and_clear();
        let mut merged = launched?;
        return execute(&mut merged, staging, &output, &shown, started);
    }
    let scenario = file.scenario.clone();
    let detail = output.detail(scenario.agents.len());
    // the 1 ms log of the detail agents only (a thousand samples a second each)
    let log = if output.trajectory {
        output.decimation
    } else {
        0
    };
    let log_every = |i: usize| {
        if detail.binary_search(&i).is_ok() {
            log
        } else {
            0
        }
    };
    let lossy = args.transport.in_process_faults(&plan);
    let window = args.transport.window(&plan);
    let leash = args.transport.leash(&plan);
    if lossy.is_some() {
        crate::outputs::warnings::print(&args.transport.warnings(&plan));
    }
    let figures = lossy.map(|_| args.transport.clone());
    let plan_kept = lossy.is_some().then(|| plan.clone());
    let mut sim = Simulation::flown(plan, log_every).map_err(|e| file.explain(&e))?;
    if let Some((faults, realtime)) = lossy {
        let n = sim.agents().len();
        sim = sim
            .with_faults(faults, realtime, window, leash)
            .with_context(|| {
                format!(
                    "{n} agents: allowed over lossy links in process: at most {}",
                    gvdeploy::sim::MAX_LOSSY_AGENTS
                )
            })?;
    }
    // created only once the scenario is known to be valid: a refused run leaves nothing
    let staging = Staging::new(&output.directory)?;
    let lossy = figures.zip(plan_kept);
    execute(&mut Local(sim, lossy), staging, &output, &shown, started)
}

/// The in-process run (over lossy links: the options and plan its transport figures need).
struct Local(Simulation<Vehicle>, Option<(TransportArgs, FleetPlan)>);

impl FleetRun for Local {
    fn total_steps(&self) -> usize {
        self.0.total_steps()
    }
    fn advance(&mut self) -> gvdeploy_scenario::Result<()> {
        self.0.step();
        Ok(())
    }
    fn record(&self) -> &StepRecord {
        self.0.last_record()
    }
    fn scenario(&self) -> &Scenario {
        self.0.scenario()
    }
    fn monitor(&self) -> &SafetyMonitor {
        self.0.monitor()
    }
    fn s_sums(&self) -> Vec<ConvexPolygon> {
        (self.0.agents().iter())
            .map(|a| a.design().tube().clone())
            .collect()
    }
    fn take_samples(&mut self) -> Vec<(usize, Vec<QuadrotorSample>)> {
        (self.0.plants_mut().iter_mut())
            .enumerate()
            .map(|(i, p)| (i, p.take_samples()))
            .filter(|(_, l)| !l.is_empty())
            .collect()
    }
    fn clamped_steps(&self) -> usize {
        self.0.plants().iter().map(Vehicle::clamped_steps).sum()
    }
    fn transport(&self) -> Option<gvdeploy_scenario::summary::TransportOut> {
        let (args, plan) = self.1.as_ref()?;
        Some(args.in_process_figures(plan, self.0.loss_counts()?))
    }
}

/// Bytes a simulated agent takes, with margin over the scaling benchmark's peak memory per
/// point-mass agent at 100,000 agents (docs/benchmarks.md).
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
