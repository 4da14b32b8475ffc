//! A run's outputs from any source of steps: the in-process simulation, or the records of agent
//! processes merged ([`crate::merge`]). Both go through [`execute`], so `steps.jsonl`,
//! `positions.csv`, `summary.json`, `trajectory.csv` and the figures are the same for the same
//! steps.

use crate::figures;
use crate::files::print_stdout;
use crate::outputs::{step_line, Staging};
use crate::summary::{Summary, TransportOut};
use anyhow::{Context, Result};
use gvdeploy::geometry::ConvexPolygon;
use gvdeploy::plant::QuadrotorSample;
use gvdeploy::sim::{SafetyMonitor, Scenario, StepRecord};
use gvdeploy_scenario::OutputSpec;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::{BufWriter, IsTerminal, Write};
use std::time::Instant;

/// A run, step by step, and what its outputs need at the end.
pub trait FleetRun {
    /// Control steps of the run.
    fn total_steps(&self) -> usize;
    /// Runs (or reads) the next step.
    fn advance(&mut self) -> Result<()>;
    /// The record of the last step run.
    fn record(&self) -> &StepRecord;
    /// Whether agent `i` was alive at the last step returned (an agent process can die).
    fn live(&self, _i: usize) -> bool {
        true
    }
    /// The scenario run.
    fn scenario(&self) -> &Scenario;
    /// The safety figures.
    fn monitor(&self) -> &SafetyMonitor;
    /// Each agent's `S̃ ⊕ S`, for Fig. 3.
    fn s_sums(&self) -> Vec<ConvexPolygon>;
    /// The 1 ms logs of the agents that kept one.
    fn logs(&self) -> Vec<(usize, &[QuadrotorSample])>;
    /// Inner steps with clamped inputs, over the fleet.
    fn clamped_steps(&self) -> usize;
    /// The transport's figures, for a run over a network.
    fn transport(&self) -> Option<TransportOut> {
        None
    }
}

/// The title of Fig. 3 for a scenario's plant.
fn title(sc: &Scenario) -> &'static str {
    match sc.plant {
        gvdeploy::sim::PlantModel::Quadrotor(_) => "Deployment of the quadrotor fleet (Fig. 3)",
        _ => "Deployment on the point-mass model",
    }
}

pub fn progress(quiet: bool, total: usize) -> ProgressBar {
    if quiet || !std::io::stdout().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total as u64);
    if let Ok(style) = ProgressStyle::with_template(
        "{spinner} simulating [{bar:40}] {pos}/{len} steps ({per_sec}), t = {msg}",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

fn create(staging: &mut Staging, name: &str) -> Result<BufWriter<std::fs::File>> {
    let path = staging.path(name);
    let f =
        std::fs::File::create(&path).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(BufWriter::new(f))
}

/// How the outputs are shown.
pub struct Shown {
    /// No progress bar.
    pub quiet: bool,
    /// The summary as JSON on standard output.
    pub json: bool,
}

/// Runs `run` to its end, writes the outputs into `staging`, prints the summary.
pub fn execute(
    run: &mut impl FleetRun,
    mut staging: Staging,
    output: &OutputSpec,
    shown: &Shown,
    started: Instant,
) -> Result<()> {
    let bar = progress(shown.quiet, run.total_steps());
    let mut steps_out = output
        .steps
        .then(|| create(&mut staging, "steps.jsonl"))
        .transpose()?;
    let mut positions_out = if output.positions {
        let mut w = create(&mut staging, "positions.csv")?;
        writeln!(w, "t,agent,real_x,real_y,nominal_x,nominal_y")
            .context("cannot write positions.csv")?;
        Some(w)
    } else {
        None
    };
    // the full record of the detail agents (and Fig. 4's) stays in memory, the fleet's last step
    let n = run.scenario().agents.len();
    let detail = output.detail(n);
    let shown_agents = figures::fig4_agents(n, &detail);
    let mut tracked: Vec<usize> = detail.iter().chain(&shown_agents).copied().collect();
    tracked.sort_unstable();
    tracked.dedup();
    let total = run.total_steps();
    let mut tracks: Vec<StepRecord> = Vec::with_capacity(total);
    let mut last = StepRecord::default();
    let mut live_detail = Vec::with_capacity(detail.len());
    for k in 0..total {
        run.advance()?;
        let rec = run.record();
        live_detail.clear();
        live_detail.extend(detail.iter().copied().filter(|&i| run.live(i)));
        if let Some(w) = steps_out.as_mut() {
            writeln!(w, "{}", step_line(rec, &live_detail)?).context("cannot write steps.jsonl")?;
        }
        if let Some(w) = positions_out.as_mut() {
            write_positions(w, rec, |i| run.live(i)).context("cannot write positions.csv")?;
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
    finish(
        run,
        staging,
        output,
        shown,
        (&last, &tracks, &shown_agents),
        sim_time,
    )
}

/// The figures, the trajectory and the summary, once every step is done.
fn finish(
    run: &impl FleetRun,
    mut staging: Staging,
    output: &OutputSpec,
    shown: &Shown,
    (last, tracks, fig4_agents): (&StepRecord, &[StepRecord], &[usize]),
    sim_time: f64,
) -> Result<()> {
    let sc = run.scenario();
    if output.figures {
        let s_sums = run.s_sums();
        let fig3 = || figures::fig3(&sc.workspace, last, tracks, &s_sums, title(sc));
        figures::write_both(&mut staging, "fig3", fig3().finish(), |p| {
            fig3().finish_png(p)
        })?;
        let fig4 = || figures::fig4(tracks, fig4_agents);
        figures::write_both(&mut staging, "fig4", fig4().finish(), |p| {
            fig4().finish_png(p)
        })?;
    }
    let logs = run.logs();
    if output.trajectory && !logs.is_empty() {
        write_trajectory(&mut staging, &logs)?;
    }
    let total = run.total_steps();
    let mut summary = Summary::new(
        sc,
        run.monitor(),
        last,
        total,
        run.clamped_steps(),
        sim_time,
    );
    summary.transport = run.transport();
    let json = serde_json::to_string_pretty(&summary)?;
    staging.write("summary.json", json.as_bytes())?;
    let written = staging.commit()?;
    if shown.json {
        print_stdout(&json)?;
    } else {
        print_stdout(&crate::summary::table(&summary, &written))?;
    }
    // the outputs are written either way: they are what shows how the run broke
    match crate::summary::unsafe_run(&summary, &output.directory) {
        Some(e) => Err(e.into()),
        None => Ok(()),
    }
}

/// One row per live agent: `t, agent (1-based), real, nominal`.
fn write_positions(
    w: &mut impl Write,
    rec: &StepRecord,
    live: impl Fn(usize) -> bool,
) -> std::io::Result<()> {
    for a in rec.agents.iter().filter(|a| live(a.id)) {
        let (r, m) = (a.real, a.nominal);
        writeln!(w, "{},{},{},{},{},{}", rec.t, a.id + 1, r.x, r.y, m.x, m.y)?;
    }
    Ok(())
}

fn write_trajectory(staging: &mut Staging, logs: &[(usize, &[QuadrotorSample])]) -> Result<()> {
    let mut w = create(staging, "trajectory.csv")?;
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
