//! Dense strictly convex quadratic programs `min ½ zᵀHz + fᵀz  s.t.  G z <= b`, the form of the
//! MPC (19): a pure-Rust Goldfarb–Idnani dual active-set solver for the hot path, and Clarabel as
//! the reference.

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
