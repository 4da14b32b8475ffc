//! `gvdeploy replay DIR [-o FILE]`: one self-contained HTML file (script and styles inline,
//! nothing fetched, opens from disk) that replays a run directory — the cells of every control
//! step, the tightened cells `V^g ⊖ (S̃ ⊕ S)`, rectangles, real and nominal positions with
//! trails, Chebyshev centres, faults from their start; play, step, a time slider, speed, zoom
//! and pan, an agent's numbers on click and its distances over time (as Fig. 4).
//!
//! It reads the run's `steps.jsonl` and `scenario.toml` (the scenario the run ran, written
//! beside its outputs), and re-derives each agent's tube from the scenario. A fleet recorded in
//! part (more than 100 agents: `steps.jsonl` holds the detail agents only) is drawn from
//! `positions.csv` too: every agent's real position at every step ([`compact`]).

mod compact;
mod density;
mod mcap;

use crate::outputs::files::{print_stdout, write_atomic};
use anyhow::{bail, Context, Result};
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy_scenario::steps::StepsLine;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

const PAGE: &str = include_str!("page.html");

/// The page's line that draws the workspace, after which the obstacles are drawn.
const WORKSPACE_DRAWN: &str = "  poly(D.workspace, true); ctx.stroke();\n";

/// The obstacles, filled, over the cells.
const OBSTACLES_DRAWN: &str = "  ctx.fillStyle = \"rgba(60, 60, 60, 0.55)\";\n  for (const o of D.obstacles) { poly(o, true); ctx.fill(); ctx.stroke(); }\n";

#[derive(Debug, clap::Args)]
pub struct ReplayArgs {
    /// A run's output directory (with steps.jsonl and scenario.toml).
    dir: PathBuf,
    /// The HTML file to write (default DIR/replay.html; with --mcap, none unless given).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Write the run as an MCAP recording of ROS 2 messages instead (as `gvdeploy run --mcap`;
    /// odometry from trajectory.csv).
    #[arg(long, value_name = "FILE.mcap")]
    mcap: Option<PathBuf>,
    /// How --mcap compresses its chunks.
    #[arg(long, value_enum, default_value_t, value_name = "KIND")]
    mcap_compression: crate::outputs::recorder::McapCompression,
}

pub fn run(args: &ReplayArgs) -> Result<()> {
    if let Some(target) = &args.mcap {
        let steps = mcap::write(&args.dir, target, args.mcap_compression)?;
        print_stdout(&format!("wrote {} ({steps} steps)", target.display()))?;
        if args.output.is_none() {
            return Ok(());
        }
    }
    let html = build(&args.dir)?;
    let out = args
        .output
        .clone()
        .unwrap_or_else(|| args.dir.join("replay.html"));
    write_atomic(&out, html.as_bytes())?;
    print_stdout(&format!(
        "wrote {} ({} KB)",
        out.display(),
        html.len() / 1024
    ))
}

/// Millimetres are enough to draw; fewer digits keep the page small.
fn r4(x: f64) -> Value {
    if x.is_finite() {
        json!((x * 1e4).round() / 1e4)
    } else {
        Value::Null
    }
}

fn flat(points: &[Vec2]) -> Value {
    Value::Array(points.iter().flat_map(|p| [r4(p.x), r4(p.y)]).collect())
}

/// The `scenario.toml` of the run in `dir`, which replay needs.
fn scenario_path(dir: &Path) -> Result<PathBuf> {
    crate::outputs::files::check_input_dir(
        dir,
        "the output directory of a run (gvdeploy run --out DIR)",
    )?;
    let scenario = dir.join("scenario.toml");
    if !scenario.is_file() {
        bail!(
            "{} has no scenario.toml, so it is not the output of a run; allowed: a directory gvdeploy run wrote (it writes scenario.toml beside steps.jsonl)",
            dir.display()
        );
    }
    Ok(scenario)
}

/// The page for the run whose `steps.jsonl`, `scenario.toml` (and `positions.csv`, for a fleet
/// recorded in part) are in `dir`.
pub fn build(dir: &Path) -> Result<String> {
    let steps = &dir.join("steps.jsonl");
    let file = gvdeploy_scenario::load(&scenario_path(dir)?)?;
    let plan = file.plan()?;
    let sc = &file.scenario;
    let n = sc.agents.len();
    let tubes: Vec<&ConvexPolygon> = plan.designs().iter().map(|d| d.tube()).collect();
    let text = std::fs::read_to_string(steps).with_context(|| {
        format!(
            "cannot read {} (the run must write steps.jsonl)",
            steps.display()
        )
    })?;
    let (mut t, mut frames, mut step_times) = (Vec::new(), Vec::new(), Vec::new());
    let mut recorded = vec![false; n];
    for (k, line) in text.lines().enumerate() {
        let step = StepsLine::parse(line)
            .with_context(|| format!("{} line {}", steps.display(), k + 1))?;
        let mut row = vec![Value::Null; n];
        for a in step.agents {
            let Some(i) = a.id.checked_sub(1).filter(|&i| i < n) else {
                bail!(
                    "{} line {}: agent {} is not in the scenario's fleet of {n}",
                    steps.display(),
                    k + 1,
                    a.id
                );
            };
            recorded[i] = true;
            let pts: Vec<Vec2> = a.cell.iter().map(|p| p.0).collect();
            let cell = ConvexPolygon::from_points(&pts).unwrap_or_else(|_| ConvexPolygon::empty());
            let tight = if cell.is_empty() {
                ConvexPolygon::empty()
            } else {
                cell.pontryagin_difference(tubes[i])
            };
            let (real, measured, nominal) = (a.real.0, a.measured.0, a.nominal.0);
            let cheb = a.chebyshev.map(|c| c.0);
            let outcome = if a.optimal() { 0 } else { 4 };
            row[i] = json!([
                r4(real.x),
                r4(real.y),
                r4(measured.x),
                r4(measured.y),
                r4(nominal.x),
                r4(nominal.y),
                cheb.map_or(Value::Null, |c| r4(c.x)),
                cheb.map_or(Value::Null, |c| r4(c.y)),
                r4(cell.margin(real)),
                outcome,
                flat(cell.vertices()),
                flat(tight.vertices())
            ]);
        }
        t.push(r4(step.t));
        step_times.push(step.t);
        frames.push(Value::Array(row));
    }
    if frames.is_empty() {
        bail!("{} has no step", steps.display());
    }
    let faults: Vec<Value> = (sc.faults.iter())
        .map(|f| {
            let kind = match f.kind {
                gvdeploy::sim::FaultKind::ConstantBias(_) => "constant bias",
                gvdeploy::sim::FaultKind::Drift { .. } => "drift",
                gvdeploy::sim::FaultKind::UniformNoise { .. } => "noise",
                gvdeploy::sim::FaultKind::Trace(_) => "trace",
                gvdeploy::sim::FaultKind::WorstCase => "worst case",
            };
            json!({"agent": f.agent + 1, "start": f.start, "kind": kind})
        })
        .collect();
    // the agents that steps.jsonl leaves out are drawn from their positions
    let compact = if recorded.iter().all(|&r| r) {
        Value::Null
    } else {
        let ids = (0..n).filter(|&i| recorded[i]).map(|i| i + 1);
        json!({
            "detail": ids.collect::<Vec<_>>(),
            "real": compact::positions(&dir.join("positions.csv"), frames.len(), n)?,
        })
    };
    let data = json!({
        "title": format!(
            "{} agents, {} plant, {} s",
            n,
            crate::outputs::summary::plant_words(sc.plant.name()),
            sc.duration
        ),
        "ts": sc.controller.ts(),
        "workspace": sc.workspace.vertices().iter().map(|v| [v.x, v.y]).collect::<Vec<_>>(),
        "agents": sc.agents.iter().map(|a| json!({"half_extent": [a.half_extent.x, a.half_extent.y]})).collect::<Vec<_>>(),
        "faults": faults,
        "t": t,
        "steps": frames,
        "compact": compact,
    });
    // only with obstacles: a page without them is what it was
    let mut data = data;
    if !sc.obstacles.is_empty() {
        data["obstacles"] = (sc.obstacles.iter())
            .map(|o| o.vertices().iter().map(|v| [v.x, v.y]).collect::<Vec<_>>())
            .collect::<Vec<_>>()
            .into();
    }
    // only with a density: a page without one is what it was
    let heat = (sc.density.as_ref()).and_then(|d| {
        let (first, last) = (step_times.first()?, step_times.last()?);
        density::frames(&sc.workspace, d, *first, *last)
    });
    if let Some(h) = &heat {
        data["density"] = h.clone();
        let title = format!(
            "{} · shaded: importance density",
            data["title"].as_str().unwrap_or("")
        );
        data["title"] = title.into();
    }
    // `</` never appears in JSON numbers or the fixed strings, but a title could carry one
    let data = serde_json::to_string(&data)?.replace("</", "<\\/");
    let page = PAGE.replacen(
        "/*COLORS*/[\"#1f77b4\"]",
        &crate::figures::plot::palette::js_array(),
        1,
    );
    // the obstacles drawn only in the pages of runs that have them: a page without is as it was
    let page = if sc.obstacles.is_empty() {
        page
    } else {
        page.replacen(
            WORKSPACE_DRAWN,
            &format!("{WORKSPACE_DRAWN}{OBSTACLES_DRAWN}"),
            1,
        )
    };
    let page = if heat.is_some() {
        page.replacen(
            density::FRAME_STARTS,
            &format!("{}{}", density::DRAWN, density::FRAME_STARTS),
            1,
        )
    } else {
        page
    };
    Ok(page.replacen("/*DATA*/null", &data, 1))
}
