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
}
