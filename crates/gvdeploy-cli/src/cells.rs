//! `gvdeploy cells`: GV cells of a fleet read as JSON.

use crate::files::{read_input, write_atomic};
use crate::plot::{self, Figure};
use anyhow::{bail, Context, Result};
use gvdeploy::chebyshev::chebyshev_center;
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::sim::MAX_WORKSPACE_VERTICES;
use gvdeploy::voronoi::{exact_boundary, guaranteed_cells, CellApproximation, UncertainRect};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct CellsArgs {
    /// JSON input file: {"workspace": [[x, y], ...], "agents": [{"center": [x, y],
    /// "half_extent": [rx, ry]}, ...]}. Standard input when absent.
    #[arg(long)]
    input: Option<PathBuf>,
    /// Split every parabolic arc into chords closer than this to the arc (metres, > 0). Without
    /// it the cells are the paper's one-chord-per-run approximation.
    #[arg(long)]
    tolerance: Option<f64>,
    /// Draw the workspace, rectangles, exact boundaries, cells and Chebyshev discs to this SVG.
    #[arg(long)]
    svg: Option<PathBuf>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Input {
    workspace: Vec<[f64; 2]>,
    agents: Vec<AgentInput>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AgentInput {
    center: [f64; 2],
    half_extent: [f64; 2],
}

#[derive(Debug, Serialize)]
struct Output {
    cells: Vec<CellOutput>,
}

#[derive(Debug, Serialize)]
struct CellOutput {
    vertices: Vec<[f64; 2]>,
    area: f64,
    chebyshev_center: Option<[f64; 2]>,
    chebyshev_radius: f64,
}

pub fn run(args: &CellsArgs) -> Result<()> {
    let source = args
        .input
        .as_ref()
        .map_or("standard input".to_string(), |p| p.display().to_string());
    let text = read_input(args.input.as_deref())?;
    let computed = compute(&text, &source, args.tolerance)?;
    if let Some(path) = &args.svg {
        let svg = draw(&computed.workspace, &computed.agents, &computed.cells)?;
        write_atomic(path, svg.as_bytes())?;
    }
    crate::files::print_stdout(&serde_json::to_string(&computed.output())?)
}

/// The cells of a JSON input, and what they were computed from.
pub struct Computed {
    workspace: ConvexPolygon,
    agents: Vec<UncertainRect>,
    cells: Vec<ConvexPolygon>,
}

impl Computed {
    fn output(&self) -> Output {
        let cells = self.cells.iter().map(|c| {
            let ball = chebyshev_center(c);
            CellOutput {
                vertices: c.vertices().iter().map(|v| [v.x, v.y]).collect(),
                area: c.area(),
                chebyshev_center: ball.map(|b| [b.center.x, b.center.y]),
                chebyshev_radius: ball.map_or(0.0, |b| b.radius),
            }
        });
        Output {
            cells: cells.collect(),
        }
    }
}

/// Parses the JSON `text` (from `source`, for the messages) and computes its cells with the
/// chord `tolerance`, if any; every refusal is an error naming what is wrong.
pub fn compute(text: &str, source: &str, tolerance: Option<f64>) -> Result<Computed> {
    if let Some(t) = tolerance.filter(|t| !(t.is_finite() && *t > 0.0)) {
        bail!("--tolerance must be a finite number > 0, got {t}");
    }
    let input: Input =
        serde_json::from_str(text).with_context(|| format!("{source}: malformed input"))?;
    let (workspace, agents) = geometry(&input).with_context(|| source.to_string())?;
    let approximation = match tolerance {
        None => CellApproximation::PaperChords,
        Some(t) => CellApproximation::tolerance(t, &workspace)
            .map_err(|e| anyhow::anyhow!("--tolerance {e}"))?,
    };
    let cells = guaranteed_cells(&workspace, &agents, approximation);
    Ok(Computed {
        workspace,
        agents,
        cells,
    })
}

/// The input as the library's geometry; its constructors refuse what is not allowed.
fn geometry(input: &Input) -> Result<(ConvexPolygon, Vec<UncertainRect>)> {
    if input.workspace.len() > MAX_WORKSPACE_VERTICES {
        bail!(
            "workspace: {} vertices; allowed: at most {MAX_WORKSPACE_VERTICES}",
            input.workspace.len()
        );
    }
    let pts: Vec<Vec2> = input
        .workspace
        .iter()
        .map(|p| Vec2::new(p[0], p[1]))
        .collect();
    let workspace = ConvexPolygon::from_boundary(&pts).context("workspace")?;
    let agents = input
        .agents
        .iter()
        .enumerate()
        .map(|(i, a)| {
            UncertainRect::new(
                Vec2::new(a.center[0], a.center[1]),
                Vec2::new(a.half_extent[0], a.half_extent[1]),
            )
            .with_context(|| format!("agents[{}]", i + 1))
        })
        .collect::<Result<Vec<_>>>()?;
    for (i, a) in agents.iter().enumerate() {
        if workspace.margin(a.center()) < 0.0 {
            let c = a.center();
            bail!(
                "agents[{}].center [{}, {}] is outside the workspace; allowed: a centre inside it",
                i + 1,
                c.x,
                c.y
            );
        }
    }
    if let Some((i, j)) = first_overlap(&agents) {
        bail!("agents[{}] and agents[{}]: their rectangles intersect, so neither has a guaranteed cell; allowed: disjoint rectangles", i + 1, j + 1);
    }
    Ok((workspace, agents))
}

/// The first pair (by the first index) of intersecting rectangles: a sweep along x over the
/// rectangles sorted by their left edges.
fn first_overlap(agents: &[UncertainRect]) -> Option<(usize, usize)> {
    let left = |r: &UncertainRect| r.center().x - r.half_extent().x;
    let mut order: Vec<usize> = (0..agents.len()).collect();
    order.sort_by(|&a, &b| left(&agents[a]).total_cmp(&left(&agents[b])));
    let mut found: Option<(usize, usize)> = None;
    for (k, &i) in order.iter().enumerate() {
        let right = agents[i].center().x + agents[i].half_extent().x;
        for &j in order[k + 1..]
            .iter()
            .take_while(|&&j| left(&agents[j]) <= right)
        {
            if agents[i].intersects(&agents[j]) {
                let pair = (i.min(j), i.max(j));
                found = Some(found.map_or(pair, |f| f.min(pair)));
            }
        }
    }
    found
}

/// The paper's Fig. 1 style: workspace, rectangles, exact boundaries dashed, cells, discs.
fn draw(
    workspace: &ConvexPolygon,
    agents: &[UncertainRect],
    cells: &[ConvexPolygon],
) -> Result<String> {
    let mut fig = Figure::new(workspace, "Guaranteed Voronoi cells");
    fig.polygon_outline(workspace, &plot::BLACK, 2);
    for (i, cell) in cells.iter().enumerate() {
        fig.polygon_filled(cell, plot::palette(i), 0.25);
        if let Some(ball) = chebyshev_center(cell) {
            fig.circle(ball.center, ball.radius, plot::palette(i));
            fig.marker(ball.center, plot::palette(i));
        }
    }
    let (lo, hi) = workspace.bounding_box().context("empty workspace")?;
    let reach = (hi - lo).norm();
    for (i, a) in agents.iter().enumerate() {
        for (j, b) in agents.iter().enumerate() {
            if i == j {
                continue;
            }
            if let Some(pieces) = exact_boundary(a, b) {
                let pts: Vec<Vec2> = pieces
                    .iter()
                    .flat_map(|p| p.sample(reach / 400.0, 2.0 * reach))
                    .collect();
                // only where the boundary bounds agent i's cell: beyond, other agents are nearer
                let bounds_i = |p: Vec2| {
                    let far = a.max_dist_sq(p);
                    workspace.contains(p)
                        && agents.iter().enumerate().all(|(k, c)| {
                            k == i || k == j || far <= c.min_dist_sq(p) * (1.0 + 1e-9) + 1e-12
                        })
                };
                fig.dashed_where(&pts, bounds_i, plot::palette(i));
            }
        }
        fig.polygon_filled(&a.polygon(), plot::palette(i), 0.8);
        fig.label(a.center(), &(i + 1).to_string(), &plot::BLACK);
    }
    fig.finish()
}
