//! Typed errors of the library.

use thiserror::Error;

/// Everything that can go wrong in the library; each message names the culprit and what is allowed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// A coordinate or parameter is NaN or infinite.
    #[error("{what} must be a finite number, got {value}")]
    NotFinite { what: String, value: f64 },
    /// A rectangle half-extent is negative.
    #[error("half-extent {value} of {what} is negative; half-extents must be >= 0")]
    NegativeHalfExtent { what: String, value: f64 },
    /// A polygon is degenerate (fewer than three non-collinear vertices) where an area is needed.
    #[error("{what} is degenerate: it needs at least 3 non-collinear vertices (got {vertices} distinct)")]
    DegeneratePolygon { what: String, vertices: usize },
    /// A polygon given by its boundary is not convex.
    #[error("{what} is not convex: vertex {index} lies inside the hull of the others; give the vertices of a convex polygon")]
    NonConvex { what: String, index: usize },
    /// A half-plane intersection is unbounded.
    #[error("the intersection of the half-planes is unbounded; add constraints that close it")]
    Unbounded,
    /// A half-plane has a zero normal.
    #[error("a half-plane has a zero normal vector")]
    ZeroNormal,
    /// Matrix dimensions do not fit together.
    #[error("dimension mismatch: {0}")]
    Dimension(String),
    /// The Riccati equation has no stabilising solution.
    #[error("the Riccati equation has no stabilising solution ({0}); check that (A, B) is stabilisable, Q >= 0 and R > 0")]
    NoStabilisingSolution(String),
    /// A matrix that must be Schur stable is not.
    #[error("the matrix is not Schur stable (spectral radius {spectral_radius:.6} >= 1); an invariant set needs all eigenvalues inside the unit disc")]
    NotSchur { spectral_radius: f64 },
    /// The disturbance set of an RPI computation does not contain the origin.
    #[error("the disturbance set must contain the origin")]
    DisturbanceWithoutOrigin,
    /// An iterative algorithm hit its cap.
    #[error("{what} did not finish within {cap} iterations")]
    IterationCap { what: String, cap: usize },
    /// A parameter is outside its allowed range.
    #[error("{what} = {value} is out of range; allowed: {allowed}")]
    OutOfRange {
        what: String,
        value: f64,
        allowed: String,
    },
    /// The tube-gain LMIs are infeasible.
    #[error("the tube-gain LMIs are infeasible for rho = {rho} and lambda = {lambda}: {hint}")]
    LmiInfeasible { rho: f64, lambda: f64, hint: String },
    /// A numerical solver failed.
    #[error("solver failure: {0}")]
    Solver(String),
    /// A tightened set is empty.
    #[error("the tightened {what} is empty: {hint}")]
    EmptyTightenedSet { what: String, hint: String },
    /// No feasible start.
    #[error("infeasible start for agent {}: {hint}", agent + 1)]
    InfeasibleStart { agent: usize, hint: String },
    /// An error in one agent's design.
    #[error("agent {}: {source}", agent + 1)]
    ForAgent { agent: usize, source: Box<Error> },
}
