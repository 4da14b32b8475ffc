//! A run's outputs from any source of steps: the in-process simulation, or the records of agent
//! processes merged ([`gvdeploy_fleet::merge`]). Both go through [`execute`], so `steps.jsonl`,
//! `positions.csv`, `summary.json`, `trajectory.csv` and the figures are the same for the same
//! steps.

use crate::figures;
use crate::figures::raster::Painters;
use crate::outputs::files::{print_stdout, Partial};
use crate::outputs::live::Live;
use crate::outputs::recorder::Recorder;
use crate::outputs::summary::{Progress, Summary};
use crate::outputs::writer::{Job, Paths, Writer};
use crate::outputs::Staging;
use anyhow::Result;
use gvdeploy::geometry::ConvexPolygon;
use gvdeploy::sim::{Scenario, StepRecord};
pub use gvdeploy_scenario::run::FleetRun;
use gvdeploy_scenario::steps::StepsLine;
use gvdeploy_scenario::OutputSpec;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::time::Instant;

/// The title of Fig. 3 for a scenario's plant.
fn title(sc: &Scenario) -> &'static str {
    match sc.plant {
        gvdeploy::sim::PlantModel::Quadrotor(_) => "Deployment of the quadrotor fleet (Fig. 3)",
        _ => "Deployment on the point-mass model",
    }
}

pub fn progress(quiet: bool, total: usize) -> ProgressBar {
    bar(
        quiet,
        total as u64,
        "{spinner} simulating [{bar:40}] {pos}/{len} steps ({per_sec}), t = {msg}",
    )
}

/// A progress bar of `total` in `template` (indicatif's), hidden when `quiet` or when standard
/// output is not a terminal: the run's and the sweep's.
pub fn bar(quiet: bool, total: u64, template: &str) -> ProgressBar {
    if quiet || !std::io::stdout().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total);
    if let Ok(style) = ProgressStyle::with_template(template) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// How the outputs are shown.
pub struct Shown {
    /// No progress bar.
    pub quiet: bool,
    /// The summary as JSON on standard output.
    pub json: bool,
    /// The scenario run, written as `scenario.toml` beside the outputs.
    pub scenario_toml: Option<String>,
    /// Whether to write `replay.html`.
    pub replay: bool,
    /// Where to write the animation, if anywhere.
    pub animate: Option<std::path::PathBuf>,
    /// Where to write the MCAP recording, if anywhere.
    pub mcap: Option<std::path::PathBuf>,
    /// How the MCAP recording's chunks are compressed.
    pub mcap_compression: super::recorder::McapCompression,
    /// Where to serve the run live to Foxglove, if anywhere, and whether to pace it at
    /// simulated time.
    pub foxglove: Option<(std::net::SocketAddr, bool)>,
    /// The threads that render the figures (none: no figures).
    pub painters: Option<Painters>,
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
    let paths = Paths {
        steps: output.steps.then(|| staging.path("steps.jsonl")),
        positions: output.positions.then(|| staging.path("positions.csv")),
        trajectory: output
            .trajectory
            .then(|| staging.tmp_path("trajectory.csv")),
    };
    let writer = Writer::start(paths)?;
    let mcap = shown.mcap.as_deref().map(Partial::new).transpose()?;
    let (live, live_sink) = match shown.foxglove {
        Some((addr, pace)) => Live::start(addr, pace).map(|(l, s)| (Some(l), Some(s)))?,
        None => (None, None),
    };
    // the recording and the live view: one stream of messages, each encoded once
    let recorder = (mcap.is_some() || live_sink.is_some())
        .then(|| {
            let file = mcap.as_ref().map(|m| (m.path(), shown.mcap_compression));
            Recorder::start(file, live_sink, mcap_fleet(run, output))
        })
        .transpose()?;
    // the full record of the detail agents (and Fig. 4's) stays in memory, the fleet's last step
    let n = run.scenario().agents.len();
    let detail = output.detail(n);
    let faulted: Vec<usize> = run.scenario().faults.iter().map(|f| f.agent).collect();
    let shown_agents = figures::fig4_agents(n, &detail, output.fig4_agents.as_deref(), &faulted);
    let mut tracked: Vec<usize> = detail.iter().chain(&shown_agents).copied().collect();
    tracked.sort_unstable();
    tracked.dedup();
    let total = run.total_steps();
    let mut tracks: Vec<StepRecord> = Vec::with_capacity(total);
    let mut last = StepRecord::default();
    let mut live_detail = Vec::with_capacity(detail.len());
    let mut progress = Progress::new(run.scenario().controller.ts());
    for k in 0..total {
        run.advance()?;
        if output.trajectory {
            let new = run.take_samples();
            if new.iter().any(|(_, s)| !s.is_empty()) {
                let new = std::sync::Arc::new(new);
                if let Some(r) = &recorder {
                    r.samples(new.clone());
                }
                writer.send(Job::Samples(new));
            }
        }
        let rec = run.record();
        progress.observe(rec);
        live_detail.clear();
        live_detail.extend(detail.iter().copied().filter(|&i| run.live(i)));
        // one line for steps.jsonl, the recording and the live view
        let line = (output.steps || recorder.is_some()).then(|| StepsLine::of(rec, &live_detail));
        if let Some(line) = line {
            if output.steps {
                let mut bytes = line.to_json()?.into_bytes();
                bytes.push(b'\n');
                writer.send(Job::Steps(bytes));
            }
            if let Some(r) = &recorder {
                if let Some(l) = &live {
                    l.pace(line.t);
                }
                r.step(line);
            }
        }
        if output.positions {
            let mut rows = Vec::with_capacity(64 * rec.agents.len());
            gvdeploy_scenario::positions::write_step(&mut rows, rec, |i| run.live(i))?;
            writer.send(Job::Positions(rows));
        }
        bar.set_message(format!("{:.1} s", rec.t));
        tracks.push(StepRecord {
            t: rec.t,
            agents: tracked.iter().map(|&i| rec.agents[i].clone()).collect(),
            coverage_cost: rec.coverage_cost,
        });
        if k + 1 == total {
            last = rec.clone();
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    // the figures render while the writer finishes the streamed files
    let breach = run
        .monitor()
        .first_violation
        .as_ref()
        .map(|v| figures::Breach {
            t: v.t,
            agent: v.agent,
        });
    if let Some(painters) = shown.painters.as_ref().filter(|_| output.figures) {
        let sc = run.scenario();
        write_figures(
            &mut staging,
            painters,
            (sc, breach),
            run.s_sums(),
            (&last, &tracks, &shown_agents),
        )?;
    }
    if let Some(path) = &shown.animate {
        animate(path, (run.scenario(), breach), &run.s_sums(), &tracks)?;
    }
    if writer.finish()? {
        staging.register("trajectory.csv");
    }
    let mut extra: Vec<std::path::PathBuf> = shown.animate.iter().cloned().collect();
    if let Some(r) = recorder {
        r.finish()?;
    }
    if let Some(l) = live {
        l.stop();
    }
    if let Some(m) = mcap {
        extra.push(m.commit()?);
    }
    if let Some(text) = &shown.scenario_toml {
        staging.write("scenario.toml", text.as_bytes())?;
    }
    if shown.replay {
        let page = crate::commands::replay::build(staging.tmp_dir())?;
        staging.write("replay.html", page.as_bytes())?;
    }
    let sim_time = started.elapsed().as_secs_f64();
    finish(
        run,
        staging,
        output,
        shown,
        (&progress, &last, &extra),
        sim_time,
    )
}

/// The fleet of the MCAP recording: its tubes, colours and faults; odometry when the quadrotors'
/// samples are kept.
fn mcap_fleet(run: &impl FleetRun, output: &OutputSpec) -> gvdeploy_mcap::Fleet {
    let sc = run.scenario();
    let flying = matches!(sc.plant, gvdeploy::sim::PlantModel::Quadrotor(_));
    gvdeploy_mcap::Fleet {
        odometry: flying && output.trajectory,
        ..gvdeploy_mcap::Fleet::of(sc, run.s_sums())
    }
}

/// The summary, once every step is done and every file written.
fn finish(
    run: &impl FleetRun,
    mut staging: Staging,
    output: &OutputSpec,
    shown: &Shown,
    (progress, last, extra): (&Progress, &StepRecord, &[std::path::PathBuf]),
    sim_time: f64,
) -> Result<()> {
    let sc = run.scenario();
    let total = run.total_steps();
    let mut summary = Summary::new(
        sc,
        run.monitor(),
        progress,
        last,
        total,
        run.clamped_steps(),
        sim_time,
    );
    summary.transport = run.transport();
    let json = serde_json::to_string_pretty(&summary)?;
    staging.write("summary.json", json.as_bytes())?;
    let mut written = staging.commit()?;
    written.extend(extra.iter().cloned());
    if shown.json {
        print_stdout(&json)?;
    } else {
        print_stdout(&crate::outputs::summary::table(&summary, &written))?;
    }
    // the outputs are written either way: they are what shows how the run broke
    match crate::outputs::summary::unsafe_run(&summary, &output.directory) {
        Some(e) => Err(e.into()),
        None => Ok(()),
    }
}

/// Fig. 3 and Fig. 4, as SVG and PNG, rendered on the painters' threads (each PNG on its own,
/// then the other figure's SVG).
fn write_figures(
    staging: &mut Staging,
    painters: &Painters,
    (sc, breach): (&Scenario, Option<figures::Breach>),
    s_sums: Vec<ConvexPolygon>,
    (last, tracks, fig4_agents): (&StepRecord, &[StepRecord], &[usize]),
) -> Result<()> {
    let fig3 = figures::fig3(
        (&sc.workspace, &sc.obstacles, sc.density.as_ref()),
        last,
        tracks,
        &s_sums,
        (title(sc), breach),
    );
    let fig4 = figures::fig4(tracks, fig4_agents);
    if let Some(cost) = figures::coverage::cost_figure(tracks) {
        cost.clone().finish_png(&staging.path("coverage.png"))?;
        staging.write("coverage.svg", cost.finish()?.as_bytes())?;
    }
    let (png3, png4) = (staging.path("fig3.png"), staging.path("fig4.png"));
    let (f3, f4) = (fig3.clone(), fig4.clone());
    let p3 = painters.paint(0, move || f3.finish_png(&png3));
    let p4 = painters.paint(1, move || f4.finish_png(&png4));
    let s4 = painters.paint(0, move || fig4.finish());
    let s3 = painters.paint(1, move || fig3.finish());
    Painters::wait(p3)?;
    Painters::wait(p4)?;
    staging.write("fig3.svg", Painters::wait(s3)?.as_bytes())?;
    staging.write("fig4.svg", Painters::wait(s4)?.as_bytes())
}

/// Fig. 3 over time as an animated GIF: at most 120 frames, 4× real time.
fn animate(
    path: &std::path::Path,
    (sc, breach): (&Scenario, Option<figures::Breach>),
    s_sums: &[ConvexPolygon],
    tracks: &[StepRecord],
) -> Result<()> {
    let stride = tracks.len().div_ceil(120).max(1);
    let delay_ms = (sc.controller.ts() * stride as f64 * 1000.0 / 4.0)
        .round()
        .max(20.0) as u32;
    let frames = tracks.len().div_ceil(stride);
    crate::figures::raster::write_gif(path, ((600, 600), delay_ms, frames), |root, f| {
        let k = f * stride;
        let title = format!("{} — t = {:.1} s", title(sc), tracks[k].t);
        let seen = breach.filter(|b| b.t <= tracks[k].t);
        figures::fig3(
            (&sc.workspace, &sc.obstacles, sc.density.as_ref()),
            &tracks[k],
            &tracks[..=k],
            s_sums,
            (&title, seen),
        )
        .for_raster()
        .draw_on(root.clone())
    })
}
