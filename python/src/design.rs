//! `gvdeploy.design`: the tube of one agent (Section III): gains `K`, `P`, the invariant sets
//! and the tightened constraints, from the paper's data with any value changed.

use crate::arrays::{points, polygon, Points};
use gvdeploy::design::{DesignParams, TubeDesign, TubeSettings};
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use nalgebra::Matrix2;
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn matrix_in(m: Option<[[f64; 2]; 2]>, default: Matrix2<f64>) -> Matrix2<f64> {
    m.map_or(default, |m| {
        Matrix2::new(m[0][0], m[0][1], m[1][0], m[1][1])
    })
}

fn matrix_out<'py>(py: Python<'py>, m: &Matrix2<f64>) -> Bound<'py, PyArray2<f64>> {
    let rows = vec![vec![m[(0, 0)], m[(0, 1)]], vec![m[(1, 0)], m[(1, 1)]]];
    // two rows of two: from_vec2 cannot fail
    PyArray2::from_vec2(py, &rows).unwrap_or_else(|_| PyArray2::zeros(py, [2, 2], false))
}

/// A designed tube; every set is an `(k, 2)` array of vertices (m or m/s).
#[pyclass(frozen, module = "gvdeploy")]
pub struct Design {
    pub(crate) inner: TubeDesign,
}

#[pymethods]
impl Design {
    /// Tube gain `K` of (11), `(2, 2)`.
    #[getter(K)]
    fn k<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix_out(py, &self.inner.k())
    }
    /// Terminal weight `P` of (19), `(2, 2)`.
    #[getter(P)]
    fn p<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix_out(py, &self.inner.p())
    }
    /// Observer gain `L` of (12), `(2, 2)`.
    #[getter(L)]
    fn l<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix_out(py, &self.inner.params().settings.l)
    }
    /// Sampling period (s).
    #[getter(Ts)]
    fn ts(&self) -> f64 {
        self.inner.params().settings.ts
    }
    /// The LMIs' optimal `γ`.
    #[getter]
    fn gamma(&self) -> f64 {
        self.inner.gamma()
    }
    /// `S̃`, the observer error's RPI set (13).
    #[getter(S_tilde)]
    fn s_tilde<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        polygon(py, self.inner.s_tilde())
    }
    /// `S`, the tracking error's RPI set.
    #[getter(S)]
    fn s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        polygon(py, self.inner.s())
    }
    /// `S̃ ⊕ S`, the tube around the nominal.
    #[getter(S_sum)]
    fn s_sum<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        polygon(py, self.inner.s_sum())
    }
    /// `K S`.
    #[getter(KS)]
    fn ks<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        polygon(py, self.inner.ks())
    }
    /// `U ⊖ K S`, the nominal inputs allowed (m/s).
    #[getter(U_tightened)]
    fn u_tightened<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        polygon(py, self.inner.u_tightened())
    }
    /// `W ⊖ (S̃ ⊕ S)`, the tightened workspace.
    #[getter(W_tightened)]
    fn w_tightened<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        polygon(py, self.inner.w_tightened())
    }
    /// The RPI approximation's figures: `{"s": int, "alpha": float, "epsilon": float}`.
    #[getter]
    fn rpi<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("s", self.inner.rpi().s)?;
        d.set_item("alpha", self.inner.rpi().alpha)?;
        d.set_item("epsilon", self.inner.rpi().epsilon)?;
        Ok(d)
    }
    fn __repr__(&self) -> String {
        let d = &self.inner;
        format!(
            "Design(Ts={}, K=[[{:.4}, {:.4}], [{:.4}, {:.4}]], rpi s={})",
            d.params().settings.ts,
            d.k()[(0, 0)],
            d.k()[(0, 1)],
            d.k()[(1, 0)],
            d.k()[(1, 1)],
            d.rpi().s
        )
    }
}

/// `design(half_extent, Ts=0.2, v_max=(5, 5), rho=0.57, lam=0.1, L=None, workspace=None,
/// Q=None, R=None, rpi_epsilon=1e-6)`: the paper's data (Section IV-B) with the given values.
#[pyfunction]
#[pyo3(signature = (half_extent=[0.2, 0.2], Ts=0.2, v_max=[5.0, 5.0], rho=0.57, lam=0.1, L=None, workspace=None, Q=None, R=None, rpi_epsilon=1e-6))]
#[allow(non_snake_case, clippy::too_many_arguments)]
pub fn design(
    py: Python<'_>,
    half_extent: [f64; 2],
    Ts: f64,
    v_max: [f64; 2],
    rho: f64,
    lam: f64,
    L: Option<[[f64; 2]; 2]>,
    workspace: Option<Points<'_>>,
    Q: Option<[[f64; 2]; 2]>,
    R: Option<[[f64; 2]; 2]>,
    rpi_epsilon: f64,
) -> PyResult<Design> {
    let paper = DesignParams::paper();
    let w = match workspace {
        Some(w) => {
            let pts = points(&w, "workspace")?;
            ConvexPolygon::from_points(&pts)
                .map_err(|e| pyo3::exceptions::PyValueError::new_err(format!("workspace: {e}")))?
        }
        None => paper.workspace.clone(),
    };
    let settings = TubeSettings {
        ts: Ts,
        l: matrix_in(L, paper.settings.l),
        v_max: Vec2::new(v_max[0], v_max[1]),
        gain_lambda: lam,
        gain_rho: rho,
        rpi_epsilon,
    };
    let params = DesignParams::new(
        &settings,
        Vec2::new(half_extent[0], half_extent[1]),
        w,
        matrix_in(Q, paper.q),
        matrix_in(R, paper.r),
    );
    let inner = py
        .detach(|| TubeDesign::new(params))
        .map_err(|e| crate::DesignError::new_err(e.to_string()))?;
    Ok(Design { inner })
}
