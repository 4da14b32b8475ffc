//! numpy ⇄ the library's types: `(n, 2)` float arrays for points, checked shapes and finite
//! numbers, one-line `ValueError`s naming the argument.

use gvdeploy::geometry::{ConvexPolygon, Vec2};
use numpy::ndarray::Array2;
use numpy::{AllowTypeChange, PyArray2, PyArrayLike2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// An `(n, 2)` array-like of floats (lists or arrays of any real dtype; a C-contiguous float64
/// array is read in place, without a copy).
pub type Points<'py> = PyArrayLike2<'py, f64, AllowTypeChange>;

/// The rows of an `(n, 2)` array as points; `name` for the message.
pub fn points(a: &Points<'_>, name: &str) -> PyResult<Vec<Vec2>> {
    let v = a.as_array();
    if v.ncols() != 2 {
        return Err(PyValueError::new_err(format!(
            "{name} must have shape (n, 2), got {:?}",
            v.shape()
        )));
    }
    let pts: Vec<Vec2> = v
        .rows()
        .into_iter()
        .map(|r| Vec2::new(r[0], r[1]))
        .collect();
    if let Some(i) = pts
        .iter()
        .position(|p| !(p.x.is_finite() && p.y.is_finite()))
    {
        return Err(PyValueError::new_err(format!(
            "{name}[{i}] is not finite; allowed: finite numbers"
        )));
    }
    Ok(pts)
}

/// A pair of floats.
pub fn pair(v: [f64; 2], name: &str) -> PyResult<Vec2> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(Vec2::new(v[0], v[1]))
    } else {
        Err(PyValueError::new_err(format!(
            "{name} must be two finite numbers, got {v:?}"
        )))
    }
}

/// Points as a new `(n, 2)` float64 array.
pub fn to_array<'py>(py: Python<'py>, pts: &[Vec2]) -> Bound<'py, PyArray2<f64>> {
    let mut a = Array2::<f64>::zeros((pts.len(), 2));
    for (mut row, p) in a.rows_mut().into_iter().zip(pts) {
        row[0] = p.x;
        row[1] = p.y;
    }
    PyArray2::from_owned_array(py, a)
}

/// A polygon's vertices as an `(k, 2)` array (`(0, 2)` for an empty one).
pub fn polygon<'py>(py: Python<'py>, p: &ConvexPolygon) -> Bound<'py, PyArray2<f64>> {
    to_array(py, p.vertices())
}

/// A workspace from its vertices.
pub fn workspace(a: &Points<'_>) -> PyResult<ConvexPolygon> {
    let pts = points(a, "workspace")?;
    ConvexPolygon::from_points(&pts).map_err(|e| PyValueError::new_err(format!("workspace: {e}")))
}

/// `_input_rows(points)`: the rows of an `(n, 2)` array-like as the other functions read them
/// (a test hook: whether numpy copies the input shows in `tracemalloc`).
#[pyfunction]
pub fn _input_rows(a: Points<'_>) -> PyResult<usize> {
    Ok(points(&a, "points")?.len())
}
