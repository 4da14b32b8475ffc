//! `gvdeploy.cells` and `gvdeploy.exact_boundary`: the guaranteed Voronoi cells (Section II)
//! of a fleet of uncertain rectangles, and one pair's exact boundary, sampled.

use crate::arrays::{points, polygon, to_array, Points};
use gvdeploy::chebyshev::chebyshev_center;
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::voronoi::{
    exact_boundary as boundary, guaranteed_cells, CellApproximation, CellBuilder, Neighbourhood,
    ObstacleError, Obstacles, PointGrid, UncertainRect,
};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyList;

fn rects(centers: &Points<'_>, half: &Points<'_>) -> PyResult<Vec<UncertainRect>> {
    let (c, h) = (points(centers, "centers")?, points(half, "half_extents")?);
    if c.len() != h.len() {
        return Err(PyValueError::new_err(format!(
            "centers has {} rows and half_extents {}; allowed: one rectangle per center",
            c.len(),
            h.len()
        )));
    }
    (c.iter().zip(&h).enumerate())
        .map(|(i, (&c, &h))| {
            UncertainRect::new(c, h)
                .map_err(|e| PyValueError::new_err(format!("half_extents[{i}]: {e}")))
        })
        .collect()
}

fn approximation(w: &ConvexPolygon, tolerance: Option<f64>) -> PyResult<CellApproximation> {
    match tolerance {
        None => Ok(CellApproximation::PaperChords),
        Some(t) => CellApproximation::tolerance(t, w)
            .map_err(|e| PyValueError::new_err(format!("tolerance {e}"))),
    }
}

/// The cells: every pair (as `gvdeploy cells`) or, with a range, each agent's neighbourhood.
fn compute(
    w: &ConvexPolygon,
    agents: &[UncertainRect],
    approx: CellApproximation,
    range: Option<f64>,
) -> Vec<ConvexPolygon> {
    let Some(range) = range else {
        return guaranteed_cells(w, agents, approx);
    };
    let centres: Vec<Vec2> = agents.iter().map(UncertainRect::center).collect();
    let mut grid = PointGrid::new();
    grid.rebuild(&centres, gvdeploy::sim::mean_spacing(w, agents.len()));
    let h_max = agents
        .iter()
        .map(|r| r.half_extent().norm())
        .fold(0.0, f64::max);
    let hood = Neighbourhood {
        rects: agents,
        grid: &grid,
        h_max,
        range: Some(range),
    };
    let mut builder = CellBuilder::new();
    (0..agents.len())
        .map(|i| {
            let mut cell = ConvexPolygon::empty();
            builder.local_cell_into(w, i, &hood, approx, &mut cell);
            cell
        })
        .collect()
}

/// The obstacles of `cells(..., obstacles=...)`: `(k, 2)` vertex arrays of convex polygons
/// inside the workspace and clear of every rectangle.
fn obstacles(
    given: Option<Vec<Points<'_>>>,
    w: &ConvexPolygon,
    agents: &[UncertainRect],
) -> PyResult<Option<Obstacles>> {
    let Some(given) = given.filter(|g| !g.is_empty()) else {
        return Ok(None);
    };
    let mut polygons = Vec::with_capacity(given.len());
    for (k, o) in given.iter().enumerate() {
        let name = format!("obstacles[{k}]");
        let pts = points(o, &name)?;
        let poly = ConvexPolygon::from_boundary(&pts)
            .map_err(|e| PyValueError::new_err(format!("{name}: {e}")))?;
        polygons.push(poly);
    }
    // the rules are the library's; the words Python's (counted from 0)
    Obstacles::in_workspace(polygons, w, agents)
        .map(Some)
        .map_err(|e| {
            PyValueError::new_err(match e {
                ObstacleError::OutsideWorkspace(k) => format!(
                    "obstacles[{k}] is not inside the workspace; allowed: a convex polygon within it"
                ),
                ObstacleError::MeetsRectangle { obstacle, agent } => format!(
                    "obstacles[{obstacle}] meets agent {agent}'s rectangle; allowed: obstacles clear of every rectangle"
                ),
                e => format!("obstacles: {e}"),
            })
        })
}

/// `cells(workspace, centers, half_extents, tolerance=None, comm_range=None, obstacles=None)`
/// → `(vertices, chebyshev_centers, chebyshev_radii)`; with `obstacles`, each cell is cut to
/// keep them out while it holds its agent's rectangle (as `gvdeploy cells`).
#[pyfunction]
#[pyo3(signature = (workspace, centers, half_extents, tolerance=None, comm_range=None, obstacles=None))]
#[allow(clippy::type_complexity)]
pub fn cells<'py>(
    py: Python<'py>,
    workspace: Points<'py>,
    centers: Points<'py>,
    half_extents: Points<'py>,
    tolerance: Option<f64>,
    comm_range: Option<f64>,
    obstacles: Option<Vec<Points<'py>>>,
) -> PyResult<(
    Bound<'py, PyList>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<f64>>,
)> {
    let w = crate::arrays::workspace(&workspace)?;
    let agents = rects(&centers, &half_extents)?;
    let approx = approximation(&w, tolerance)?;
    if let Some(r) = comm_range {
        if !(r.is_finite() && r > 0.0) {
            return Err(PyValueError::new_err(format!(
                "comm_range must be a finite number > 0, got {r}"
            )));
        }
    }
    let cut = self::obstacles(obstacles, &w, &agents)?;
    let (cells, balls) = py.detach(|| {
        let mut cells = compute(&w, &agents, approx, comm_range);
        if let Some(o) = &cut {
            let mut scratch = Vec::new();
            for (cell, a) in cells.iter_mut().zip(&agents) {
                o.cut(cell, &a.polygon(), &mut scratch);
            }
        }
        let balls: Vec<_> = cells.iter().map(chebyshev_center).collect();
        (cells, balls)
    });
    let vertices = PyList::empty(py);
    for c in &cells {
        vertices.append(polygon(py, c))?;
    }
    let nan = Vec2::new(f64::NAN, f64::NAN);
    let centres: Vec<Vec2> = balls.iter().map(|b| b.map_or(nan, |b| b.center)).collect();
    let radii: Vec<f64> = balls.iter().map(|b| b.map_or(0.0, |b| b.radius)).collect();
    Ok((
        vertices,
        to_array(py, &centres),
        PyArray1::from_vec(py, radii),
    ))
}

/// `exact_boundary(center_a, half_a, center_b, half_b, step=0.01, extent=10.0)` → `(m, 2)`
/// points along the exact boundary of `H_ab` (6): segments by their ends, parabolic arcs
/// sampled at most `step` apart, the unbounded rays cut `extent` metres from their origin.
#[pyfunction]
#[pyo3(signature = (center_a, half_a, center_b, half_b, step=0.01, extent=10.0))]
pub fn exact_boundary<'py>(
    py: Python<'py>,
    center_a: [f64; 2],
    half_a: [f64; 2],
    center_b: [f64; 2],
    half_b: [f64; 2],
    step: f64,
    extent: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rect = |c: [f64; 2], h: [f64; 2], name: &str| {
        let (c, h) = (crate::arrays::pair(c, name)?, crate::arrays::pair(h, name)?);
        UncertainRect::new(c, h).map_err(|e| PyValueError::new_err(format!("{name}: {e}")))
    };
    let (a, b) = (rect(center_a, half_a, "a")?, rect(center_b, half_b, "b")?);
    if !(step.is_finite() && step > 1e-9 && extent.is_finite() && extent > 0.0) {
        return Err(PyValueError::new_err(
            "step must be a finite number > 1e-9 and extent a finite number > 0",
        ));
    }
    let Some(pieces) = boundary(&a, &b) else {
        return Err(PyValueError::new_err(
            "the rectangles overlap: no point is guaranteed closer to either, there is no boundary",
        ));
    };
    let pts: Vec<Vec2> = pieces.iter().flat_map(|p| p.sample(step, extent)).collect();
    Ok(to_array(py, &pts))
}
