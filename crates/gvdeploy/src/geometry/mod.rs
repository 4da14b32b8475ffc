//! Convex polygon algebra in the plane (f64).
//!
//! ## Tolerances
//! All geometric predicates use one explicit, documented tolerance, [`LINEAR_TOL`], *relative* to
//! the scale of the data (the largest absolute coordinate, and at least 1): two vertices closer
//! than `LINEAR_TOL * scale` are merged, and a vertex whose distance to the line through its two
//! neighbours is below `LINEAR_TOL * scale` is dropped as a collinear leftover. Merging can move
//! the boundary by at most that amount (1e-12 m on a 1 m workspace), far below any guarantee the
//! library states. Empty results are values (a polygon with no vertices), never panics.
//!
//! ```
//! use gvdeploy::geometry::{ConvexPolygon, HalfPlane, Vec2};
//!
//! let square = ConvexPolygon::centered_box(Vec2::zeros(), Vec2::new(1.0, 1.0)).unwrap();
//! let disc_ish = ConvexPolygon::centered_box(Vec2::zeros(), Vec2::new(0.25, 0.25)).unwrap();
//! let sum = square.minkowski_sum(&disc_ish);
//! assert!((sum.area() - 2.5 * 2.5).abs() < 1e-12);
//! assert_eq!(sum.pontryagin_difference(&disc_ish).area(), square.area());
//! let half = square.clip(&HalfPlane::new(Vec2::new(1.0, 0.0), 0.0).unwrap());
//! assert_eq!(half.area(), 2.0);
//! assert_eq!(square.margin(Vec2::new(0.5, 0.0)), 0.5);
//! ```

mod clip;
mod error;
mod halfplane;
mod hull;
mod minkowski;
mod polygon;
#[cfg(feature = "serde")]
mod polygon_serde;
mod pontryagin;
mod separation;
mod union;

pub use error::GeometryError;
pub use halfplane::HalfPlane;
pub use polygon::ConvexPolygon;
pub(crate) use polygon::{check_coordinates, segment_crossing};
pub use union::union_area;

/// A random convex polygon for the tests: the hull of `points` points spread by up to `spread`
/// per axis around a centre drawn in `[-around, around]²` (that order of draws).
#[cfg(test)]
pub(crate) fn random_convex(
    rng: &mut crate::rng::SplitMix64,
    around: f64,
    spread: f64,
    points: usize,
) -> ConvexPolygon {
    let c = Vec2::new(rng.range(-around, around), rng.range(-around, around));
    let pts: Vec<Vec2> = (0..points)
        .map(|_| c + Vec2::new(rng.range(-spread, spread), rng.range(-spread, spread)))
        .collect();
    ConvexPolygon::from_points(&pts).expect("random points in general position")
}

/// A point or vector of the plane.
pub type Vec2 = nalgebra::Vector2<f64>;

/// The largest coordinate or length (m) the constructors accept: a million kilometres, far
/// beyond any fleet, and small enough that squared distances (the GV cells' (9)–(10)) stay far
/// from overflow. Larger values are a [`GeometryError::OutOfScale`].
pub const MAX_COORDINATE: f64 = 1e9;

/// Relative tolerance of the geometric predicates (see the module documentation).
pub const LINEAR_TOL: f64 = 1e-12;

/// z-component of the cross product of two plane vectors.
#[inline]
pub fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}
