//! Dense strictly convex quadratic programs `min ½ zᵀHz + fᵀz  s.t.  G z <= b`, the form of the
//! MPC (19): a pure-Rust Goldfarb–Idnani dual active-set solver for the hot path, and (with the
//! `clarabel` feature) Clarabel as the reference.
//!
//! The types follow Clarabel's: [`QpSettings`] with documented defaults, a [`QpStatus`] that
//! tells the ways a solve can end apart, and a [`QpSolution`] with the iteration count.
//!
//! ```
//! use gvdeploy::qp::{DenseQp, GoldfarbIdnani, QpSettings, QpStatus};
//!
//! // min ½|z|² − z₁ − z₂  s.t.  z₁ + z₂ <= 1
//! let h = [1.0, 0.0, 0.0, 1.0];
//! let mut solver = GoldfarbIdnani::new(2, &h, QpSettings::default()).unwrap();
//! let qp = DenseQp::new(2, 1, &h, &[-1.0, -1.0], &[1.0, 1.0], &[1.0]).unwrap();
//! let mut z = [0.0; 2];
//! let solution = solver.solve(&qp, &mut z).unwrap();
//! assert_eq!(solution.status, QpStatus::Optimal);
//! assert!((z[0] - 0.5).abs() < 1e-12 && (z[1] - 0.5).abs() < 1e-12);
//! ```

#[cfg(feature = "clarabel")]
mod clarabel_qp;
mod error;
mod givens;
mod goldfarb_idnani;
mod problem;

#[cfg(feature = "clarabel")]
pub use clarabel_qp::solve_with_clarabel;
pub use error::QpError;
pub use goldfarb_idnani::GoldfarbIdnani;
pub use problem::DenseQp;

/// Which solver an MPC uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum QpSolverKind {
    /// The project's dense Goldfarb–Idnani active-set solver (default).
    #[default]
    ActiveSet,
    /// Clarabel's interior-point solver (reference).
    #[cfg(feature = "clarabel")]
    Clarabel,
}

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum QpStatus {
    /// An optimal solution was found.
    Optimal,
    /// The constraints have no common point.
    Infeasible,
    /// The iteration cap of [`QpSettings::max_iter_per_row`] was reached.
    MaxIterations,
    /// The solver met a numerical breakdown (a dependent constraint, a non-finite iterate).
    NumericalError,
}

impl QpStatus {
    /// Its name in the records: `"optimal"`, `"infeasible"`, `"max_iterations"`,
    /// `"numerical_error"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Optimal => "optimal",
            Self::Infeasible => "infeasible",
            Self::MaxIterations => "max_iterations",
            Self::NumericalError => "numerical_error",
        }
    }

    /// The status of a name ([`name`](Self::name)'s inverse).
    pub fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "optimal" => Self::Optimal,
            "infeasible" => Self::Infeasible,
            "max_iterations" => Self::MaxIterations,
            "numerical_error" => Self::NumericalError,
            _ => return None,
        })
    }
}

#[cfg(feature = "serde")]
crate::serde_by_name!(
    QpStatus,
    "optimal, infeasible, max_iterations, numerical_error"
);

/// The outcome of a solve: its status and its cost. The solution itself is written into the
/// caller's buffer, so the hot path allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct QpSolution {
    /// How the solve ended.
    pub status: QpStatus,
    /// Iterations taken (for the active-set solver: constraints added or dropped).
    pub iterations: usize,
}

/// Settings of the active-set solver, with their defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpSettings {
    /// Iteration cap: `max_iter_per_row · (n + m) + 100` for `n` variables and `m` rows.
    /// Default 50.
    pub max_iter_per_row: usize,
    /// A constraint counts as violated when its slack is below
    /// `−violation_tol · (1 + ‖z‖∞) · (1 + |b_i|)`. Default `1e-12`.
    pub violation_tol: f64,
    /// Pivots and step directions smaller than this are treated as zero. Default `1e-14`.
    pub pivot_tol: f64,
    /// Re-impose the previous solve's active set first. Default `true`.
    pub warm_start: bool,
}

impl Default for QpSettings {
    fn default() -> Self {
        Self {
            max_iter_per_row: 50,
            violation_tol: 1e-12,
            pivot_tol: 1e-14,
            warm_start: true,
        }
    }
}
