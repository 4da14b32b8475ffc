//! Errors of the geometry layer.

use thiserror::Error;

/// What can be wrong with the data given to a geometric constructor.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum GeometryError {
    /// A coordinate is NaN or infinite.
    #[error("coordinate {value} is not a finite number")]
    NotFinite {
        /// The offending value.
        value: f64,
    },
    /// A coordinate or length beyond [`MAX_COORDINATE`](super::MAX_COORDINATE): its square
    /// would overflow the distance computations.
    #[error("coordinate {value:e} is beyond the {max:e} m the geometry computes with")]
    OutOfScale {
        /// The offending value.
        value: f64,
        /// The bound.
        max: f64,
    },
    /// A rectangle half-extent is negative (or NaN).
    #[error("half-extent {value} is negative; half-extents must be finite numbers >= 0")]
    NegativeHalfExtent {
        /// The offending half-extent.
        value: f64,
    },
    /// A rectangle's lower corner is above its upper corner on some axis.
    #[error("the corner [{lo_x}, {lo_y}] is not below and left of [{hi_x}, {hi_y}]")]
    InvertedCorners {
        /// Lower corner, x.
        lo_x: f64,
        /// Lower corner, y.
        lo_y: f64,
        /// Upper corner, x.
        hi_x: f64,
        /// Upper corner, y.
        hi_y: f64,
    },
    /// A polygon is degenerate (fewer than three non-collinear vertices) where an area is needed.
    #[error("the polygon is degenerate: it needs at least 3 non-collinear vertices (got {vertices} distinct)")]
    DegeneratePolygon {
        /// Distinct vertices of its hull.
        vertices: usize,
    },
    /// A polygon given by its boundary is not convex.
    #[error("the polygon is not convex: vertex {index} (0-based) lies inside the hull of the others; give the vertices of a convex polygon")]
    NonConvex {
        /// Index of the vertex inside the hull of the others.
        index: usize,
    },
    /// A half-plane intersection is unbounded.
    #[error("the intersection of the half-planes is unbounded; add constraints that close it")]
    Unbounded,
    /// A half-plane has a zero normal.
    #[error("a half-plane has a zero normal vector")]
    ZeroNormal,
}
