//! `gvdeploy run`: the paper's scenario, or a scenario file, simulated end to end.

use crate::figures;
use crate::files::print_stdout;
use crate::outputs::{step_line, Staging};
use crate::scenario_file::{self, OutputSpec, ScenarioFile};
use crate::summary::Summary;
use anyhow::{bail, Context, Result};
use gvdeploy::plant::{Plant, PointMass, Quadrotor};
use gvdeploy::sim::{PlantModel, Simulation, StepRecord};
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
        Some(path) => scenario_file::load(path)?,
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
    let plan = file.validate()?;
    let scenario = file.scenario.clone();
    let output = file.output.clone();
    match (&scenario.plant, plan.inner_loops().cloned()) {
        (PlantModel::Quadrotor(q), Some(gains)) => {
            let log = if output.trajectory {
                output.decimation
            } else {
                0
            };
            let q = q.clone();
            let sim = Simulation::from_plan(scenario, plan, |x| {
                Quadrotor::with_gains(q.clone(), gains.clone(), x).log_every(log)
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
    let logs: Vec<_> = sim.plants().iter().filter_map(Logged::log).collect();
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
    logs: &[&[gvdeploy::plant::QuadrotorSample]],
) -> Result<()> {
    let path = staging.path("trajectory.csv");
    let file =
        std::fs::File::create(&path).with_context(|| format!("cannot write {}", path.display()))?;
    let mut w = BufWriter::new(file);
    writeln!(
        w,
        "t,agent,x,y,z,phi,theta,psi,vx,vy,vz,wx,wy,wz,u1,u2,u3,u4"
    )?;
    let n = logs.iter().map(|l| l.len()).min().unwrap_or(0);
    for k in 0..n {
        for (i, log) in logs.iter().enumerate() {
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
