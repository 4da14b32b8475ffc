//! The cells' JSON format of `gvdeploy cells`: the input (a workspace, rectangles, obstacles) read and
//! checked, the cells computed, the output written — one home for the format, which the command
//! line and the fuzz campaign use.

use crate::error::{refuse as bail, Context, Refusal, Refused as Result};
use gvdeploy::chebyshev::chebyshev_center;
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::sim::MAX_WORKSPACE_VERTICES;
use gvdeploy::voronoi::{
    guaranteed_cells, CellApproximation, ObstacleError, Obstacles, UncertainRect,
    MAX_OBSTACLE_VERTICES,
};
use serde::{Deserialize, Serialize};

/// The input: a workspace and the agents' rectangles.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Input {
    /// The workspace's vertices `[x, y]`.
    pub workspace: Vec<[f64; 2]>,
    /// The agents, counted from 1 in messages.
    pub agents: Vec<AgentInput>,
    /// Convex obstacles inside the workspace, each its vertices `[x, y]`: every cell is cut to
    /// keep them out while it holds its agent's rectangle (`docs/obstacles.md`).
    #[serde(default)]
    pub obstacles: Vec<Vec<[f64; 2]>>,
}

/// One agent's rectangle.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AgentInput {
    /// The rectangle's centre.
    pub center: [f64; 2],
    /// Its half-extents.
    pub half_extent: [f64; 2],
}

/// The output: every agent's cell.
#[derive(Debug, Serialize)]
pub struct Output {
    /// Every agent's cell, in input order.
    pub cells: Vec<CellOutput>,
}

/// One cell, its area and its Chebyshev ball.
#[derive(Debug, Serialize)]
pub struct CellOutput {
    /// The cell's vertices (none: an empty cell).
    pub vertices: Vec<[f64; 2]>,
    /// Its area (m²).
    pub area: f64,
    /// Its Chebyshev centre (`null` for an empty cell).
    pub chebyshev_center: Option<[f64; 2]>,
    /// Its Chebyshev radius.
    pub chebyshev_radius: f64,
}

/// The cells of a JSON input, and what they were computed from.
pub struct Computed {
    workspace: ConvexPolygon,
    agents: Vec<UncertainRect>,
    cells: Vec<ConvexPolygon>,
    obstacles: Vec<ConvexPolygon>,
}

impl Computed {
    /// The workspace.
    pub fn workspace(&self) -> &ConvexPolygon {
        &self.workspace
    }

    /// The agents' rectangles.
    pub fn agents(&self) -> &[UncertainRect] {
        &self.agents
    }

    /// The cells, in the agents' order.
    pub fn cells(&self) -> &[ConvexPolygon] {
        &self.cells
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[ConvexPolygon] {
        &self.obstacles
    }

    /// The output document.
    pub fn output(&self) -> Output {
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
pub fn compute(text: &str, source: &str, tolerance: Option<f64>) -> crate::Result<Computed> {
    compute_inner(text, source, tolerance)
        .map_err(crate::ScenarioFileError::of(crate::FileErrorKind::Format))
}

fn compute_inner(text: &str, source: &str, tolerance: Option<f64>) -> Result<Computed> {
    if let Some(t) = tolerance.filter(|t| !(t.is_finite() && *t > 0.0)) {
        bail!("--tolerance must be a finite number > 0, got {t}");
    }
    let input: Input =
        serde_json::from_str(text).with_context(|| format!("{source}: malformed input"))?;
    let (workspace, agents) = geometry(&input).with_context(|| source.to_string())?;
    let approximation = match tolerance {
        None => CellApproximation::PaperChords,
        Some(t) => CellApproximation::tolerance(t, &workspace)
            .map_err(|e| Refusal::msg(format!("--tolerance {e}")))?,
    };
    let mut cells = guaranteed_cells(&workspace, &agents, approximation);
    let obstacles = obstacles(&input).with_context(|| source.to_string())?;
    if !obstacles.is_empty() {
        let set = Obstacles::in_workspace(obstacles.clone(), &workspace, &agents)
            .map_err(|e| obstacle_refusal(e, source))?;
        let mut scratch = Vec::new();
        for (cell, a) in cells.iter_mut().zip(&agents) {
            set.cut(cell, &a.polygon(), &mut scratch);
        }
    }
    Ok(Computed {
        workspace,
        agents,
        cells,
        obstacles,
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

/// The obstacles of the input as convex polygons (the rules on them are the library's,
/// [`Obstacles::in_workspace`]).
fn obstacles(input: &Input) -> Result<Vec<ConvexPolygon>> {
    let total: usize = input.obstacles.iter().map(Vec::len).sum();
    if total > MAX_OBSTACLE_VERTICES {
        bail!("obstacles: {total} vertices in all; allowed: at most {MAX_OBSTACLE_VERTICES}");
    }
    let polygon = |(k, o): (usize, &Vec<[f64; 2]>)| {
        let pts: Vec<Vec2> = o.iter().map(|p| Vec2::new(p[0], p[1])).collect();
        ConvexPolygon::from_boundary(&pts).with_context(|| format!("obstacles[{}]", k + 1))
    };
    input.obstacles.iter().enumerate().map(polygon).collect()
}

/// The library's refusal of the obstacles, in this format's words (counted from 1).
fn obstacle_refusal(e: ObstacleError, source: &str) -> Refusal {
    let what = match e {
        ObstacleError::OutsideWorkspace(k) => format!(
            "obstacles[{}]: not inside the workspace; allowed: a convex polygon within it",
            k + 1
        ),
        ObstacleError::MeetsRectangle { obstacle, agent } => format!(
            "obstacles[{}] meets agents[{}]'s rectangle; allowed: obstacles clear of every rectangle",
            obstacle + 1,
            agent + 1
        ),
        e => return Refusal::msg(format!("obstacles: {e}")),
    };
    Refusal::msg(what).context(source)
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
