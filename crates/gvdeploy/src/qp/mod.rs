//! Dense strictly convex quadratic programs `min ½ zᵀHz + fᵀz  s.t.  G z <= b`, the form of the
//! MPC (19): a pure-Rust Goldfarb–Idnani dual active-set solver for the hot path, and Clarabel as
//! the reference.
//!
//! ```
//! use gvdeploy::qp::{DenseQp, GoldfarbIdnani, QpStatus};
//!
//! // min ½|z|² − z₁ − z₂  s.t.  z₁ + z₂ <= 1
//! let h = [1.0, 0.0, 0.0, 1.0];
//! let mut solver = GoldfarbIdnani::new(2, &h).unwrap();
//! let qp = DenseQp { n: 2, m: 1, h: &h, f: &[-1.0, -1.0], g: &[1.0, 1.0], b: &[1.0] };
//! let mut z = [0.0; 2];
//! assert_eq!(solver.solve(&qp, &mut z), QpStatus::Optimal);
//! assert!((z[0] - 0.5).abs() < 1e-12 && (z[1] - 0.5).abs() < 1e-12);
//! ```

#[cfg(feature = "lmi")]
mod clarabel_qp;
mod goldfarb_idnani;

#[cfg(feature = "lmi")]
pub use clarabel_qp::solve_with_clarabel;
pub use goldfarb_idnani::GoldfarbIdnani;

/// Which solver an MPC uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum QpSolverKind {
    /// The project's dense Goldfarb–Idnani active-set solver (default).
    #[default]
    ActiveSet,
    /// Clarabel's interior-point solver (reference).
    Clarabel,
}

/// Outcome of a QP solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QpStatus {
    /// Optimal solution found.
    Optimal,
    /// The constraints have no common point.
    Infeasible,
    /// The solver gave up (iteration cap or numerical failure).
    Failed,
}

/// A QP in dense row-major storage: `h` is n×n, `g` is m×n.
#[derive(Debug, Clone, Copy)]
pub struct DenseQp<'a> {
    pub n: usize,
    pub m: usize,
    pub h: &'a [f64],
    pub f: &'a [f64],
    pub g: &'a [f64],
    pub b: &'a [f64],
}
