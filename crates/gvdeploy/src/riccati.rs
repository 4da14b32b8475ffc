//! The discrete algebraic Riccati equation and the discrete LQR, for general n×m systems.
//!
//! `P = AᵀPA − AᵀPB (R + BᵀPB)⁻¹ BᵀPA + Q` is solved by the structured doubling algorithm
//! (Chu, Fan, Lin, Wang 2004): quadratically convergent, no eigen-decomposition, a few matrix
//! products and one solve per iteration. The result is then *checked*: its residual must be below
//! a stated bound and `A − BK` must be Schur, otherwise no stabilising solution is reported.
//! (Written here because the Rust DARE solvers that were tried do not give the right gain: the
//! `lqr` crate returns a wrong one.)
//!
//! ```
//! use gvdeploy::riccati::solve_dare;
//! use nalgebra::DMatrix;
//!
//! // the paper's MPC terminal weight: A = I, B = Ts I, Q = 10 I, R = I
//! let (a, b) = (DMatrix::identity(2, 2), DMatrix::identity(2, 2) * 0.2);
//! let dare = solve_dare(&a, &b, &(DMatrix::identity(2, 2) * 10.0), &DMatrix::identity(2, 2)).unwrap();
//! assert!((dare.p[(0, 0)] - 21.5831).abs() < 1e-4);
//! ```

use nalgebra::DMatrix;
use thiserror::Error;

/// Why the DARE could not be solved.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum RiccatiError {
    /// Matrix dimensions do not fit together.
    #[error(transparent)]
    Dimension(#[from] ShapeMismatch),
    /// A matrix entry is NaN or infinite.
    #[error("{what} has an entry that is not a finite number")]
    NotFinite {
        /// The matrix.
        what: &'static str,
    },
    /// The equation has no stabilising solution.
    #[error("the Riccati equation has no stabilising solution ({reason}); check that (A, B) is stabilisable, Q >= 0 and R > 0")]
    NoStabilisingSolution {
        /// Which check failed.
        reason: RiccatiFailure,
    },
}

/// Which check of the Riccati solver failed.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum RiccatiFailure {
    /// `R` is singular.
    #[error("R is singular")]
    SingularR,
    /// `R + BᵀPB` is singular.
    #[error("R + BᵀPB is singular")]
    SingularGain,
    /// A doubling step met a singular matrix.
    #[error("singular doubling step")]
    SingularDoubling,
    /// The doubling iteration did not converge.
    #[error("the doubling iteration did not converge")]
    NoConvergence,
    /// The candidate failed the checks: residual above the bound, or `A − BK` not Schur.
    #[error("residual {residual:.2e}, closed-loop spectral radius {closed_loop_radius:.4}")]
    Unverified {
        /// Relative residual of the equation.
        residual: f64,
        /// Spectral radius of `A − BK`.
        closed_loop_radius: f64,
    },
}

/// A matrix whose dimensions do not fit the others'.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("dimension mismatch: {what} is {rows}×{cols}, expected {expected_rows}×{expected_cols}")]
pub struct ShapeMismatch {
    /// The matrix.
    pub what: &'static str,
    /// Its rows.
    pub rows: usize,
    /// Its columns.
    pub cols: usize,
    /// The rows expected.
    pub expected_rows: usize,
    /// The columns expected.
    pub expected_cols: usize,
}

/// An error unless every `(name, matrix, rows, columns)` has its expected shape.
pub(crate) fn check_shapes(
    shapes: &[(&'static str, &DMatrix<f64>, usize, usize)],
) -> Result<(), ShapeMismatch> {
    for &(what, mat, expected_rows, expected_cols) in shapes {
        if mat.shape() != (expected_rows, expected_cols) {
            return Err(ShapeMismatch {
                what,
                rows: mat.nrows(),
                cols: mat.ncols(),
                expected_rows,
                expected_cols,
            });
        }
    }
    Ok(())
}

/// A stabilising solution of the DARE and its LQR gain (`u = −K x`).
#[derive(Debug, Clone, PartialEq)]
pub struct Dare {
    /// The stabilising solution `P = Pᵀ ⪰ 0`.
    pub p: DMatrix<f64>,
    /// The LQR gain `K = (R + BᵀPB)⁻¹ BᵀPA`; the control law is `u = −K x`.
    pub gain: DMatrix<f64>,
    /// `‖residual‖_max / max(1, ‖P‖_max)` of the equation at the returned `P`.
    pub residual: f64,
    /// Spectral radius of `A − BK`.
    pub closed_loop_radius: f64,
}

/// Residual bound accepted by [`solve_dare`] (relative to `max(1, ‖P‖)`).
pub const DARE_RESIDUAL_TOL: f64 = 1e-9;

/// Solves the DARE of `(A, B, Q, R)` for its stabilising solution, with the discrete LQR gain
/// `K` of `u = −K x` minimising `Σ xᵀQx + uᵀRu`.
pub fn solve_dare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<Dare, RiccatiError> {
    let n = a.nrows();
    let m = b.ncols();
    let shapes = [
        ("A", a, n, n),
        ("B", b, n, m),
        ("Q", q, n, n),
        ("R", r, m, m),
    ];
    check_shapes(&shapes)?;
    if a.iter()
        .chain(b.iter())
        .chain(q.iter())
        .chain(r.iter())
        .any(|v| !v.is_finite())
    {
        return Err(RiccatiError::NotFinite {
            what: "the DARE data (A, B, Q, R)",
        });
    }
    let r_inv = r
        .clone()
        .try_inverse()
        .ok_or_else(|| no_solution(RiccatiFailure::SingularR))?;
    let eye = DMatrix::<f64>::identity(n, n);
    let (mut ak, mut gk, mut hk) = (a.clone(), b * &r_inv * b.transpose(), q.clone());
    let mut converged = false;
    for _ in 0..200 {
        let w = (&eye + &gk * &hk).lu();
        let (Some(w_a), Some(w_g)) = (w.solve(&ak), w.solve(&gk)) else {
            return Err(no_solution(RiccatiFailure::SingularDoubling));
        };
        let h_next = &hk + ak.transpose() * &hk * &w_a;
        let g_next = &gk + &ak * w_g * ak.transpose();
        let a_next = &ak * &w_a;
        let change = (&h_next - &hk).amax() / h_next.amax().max(1.0);
        hk = 0.5 * (&h_next + h_next.transpose());
        gk = 0.5 * (&g_next + g_next.transpose());
        ak = a_next;
        if !change.is_finite() {
            break;
        }
        if change < 1e-15 {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(no_solution(RiccatiFailure::NoConvergence));
    }
    let p = hk;
    let btp = b.transpose() * &p;
    let gain = (r + &btp * b)
        .lu()
        .solve(&(&btp * a))
        .ok_or_else(|| no_solution(RiccatiFailure::SingularGain))?;
    let res = a.transpose() * &p * a - &p - a.transpose() * &p * b * &gain + q;
    let residual = res.amax() / p.amax().max(1.0);
    let closed_loop_radius = spectral_radius(&(a - b * &gain));
    if !(residual <= DARE_RESIDUAL_TOL && closed_loop_radius < 1.0) {
        return Err(no_solution(RiccatiFailure::Unverified {
            residual,
            closed_loop_radius,
        }));
    }
    Ok(Dare {
        p,
        gain,
        residual,
        closed_loop_radius,
    })
}

fn no_solution(reason: RiccatiFailure) -> RiccatiError {
    RiccatiError::NoStabilisingSolution { reason }
}

/// Largest modulus of the eigenvalues of a square matrix.
pub fn spectral_radius(m: &DMatrix<f64>) -> f64 {
    m.clone()
        .complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max)
}
