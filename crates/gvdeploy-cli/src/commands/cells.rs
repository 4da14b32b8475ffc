//! `gvdeploy cells`: GV cells of a fleet read as JSON.

use crate::figures::plot::{self, Figure};
use crate::outputs::files::{read_input, write_atomic};
use anyhow::{Context, Result};
use gvdeploy::chebyshev::chebyshev_center;
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::voronoi::{exact_boundary, UncertainRect};
use gvdeploy_scenario::cells_file;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct CellsArgs {
    /// JSON input file: {"workspace": [[x, y], ...], "agents": [{"center": [x, y],
    /// "half_extent": [rx, ry]}, ...], "obstacles": [[[x, y], ...], ...]} ("obstacles"
    /// optional: each cell is cut to keep them out). Standard input when absent.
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

pub fn run(args: &CellsArgs) -> Result<()> {
    let source = args
        .input
        .as_ref()
        .map_or("standard input".to_string(), |p| p.display().to_string());
    let text = read_input(args.input.as_deref())?;
    let computed = cells_file::compute(&text, &source, args.tolerance)?;
    if let Some(path) = &args.svg {
        let svg = draw(
            (computed.workspace(), computed.obstacles()),
            computed.agents(),
            computed.cells(),
        )?;
        write_atomic(path, svg.as_bytes())?;
    }
    crate::outputs::files::print_stdout(&serde_json::to_string(&computed.output())?)
}

/// The paper's Fig. 1 style: workspace, rectangles, exact boundaries dashed, cells, discs.
fn draw(
    (workspace, obstacles): (&ConvexPolygon, &[ConvexPolygon]),
    agents: &[UncertainRect],
    cells: &[ConvexPolygon],
) -> Result<String> {
    let mut fig = Figure::new(workspace, "Guaranteed Voronoi cells");
    fig.polygon_outline(workspace, &plot::BLACK, 2);
    for o in obstacles {
        fig.polygon_filled(o, &plot::BLACK, 0.45);
    }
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
