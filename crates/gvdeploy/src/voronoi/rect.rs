//! The uncertain rectangle of an agent and its distance functions.

use crate::geometry::{ConvexPolygon, GeometryError, Vec2};

/// The uncertain rectangle `R_α = {c} ⊕ { r : |r_x| <= a_x, |r_y| <= a_y }` of an agent, (3):
/// centre `c` (the broadcast nominal position) and half-extents `a >= 0` (the sensor's bias
/// bound). The fields are private: every rectangle is finite with non-negative half-extents.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UncertainRect {
    center: Vec2,
    half_extent: Vec2,
}

impl UncertainRect {
    /// A rectangle; non-finite values, values beyond
    /// [`MAX_COORDINATE`](crate::geometry::MAX_COORDINATE) and negative half-extents are errors.
    pub fn new(center: Vec2, half_extent: Vec2) -> Result<Self, GeometryError> {
        crate::geometry::check_coordinates(&[center, half_extent])?;
        if let Some(&value) = half_extent.iter().find(|v| **v < 0.0) {
            return Err(GeometryError::NegativeHalfExtent { value });
        }
        Ok(Self {
            center,
            half_extent,
        })
    }

    /// A rectangle from data the caller has checked (a designed half-extent, a finite nominal).
    #[inline]
    #[cfg_attr(not(feature = "clarabel"), allow(dead_code))] // the agents and the start use it
    pub(crate) fn new_unchecked(center: Vec2, half_extent: Vec2) -> Self {
        debug_assert!(Self::new(center, half_extent).is_ok());
        Self {
            center,
            half_extent,
        }
    }

    /// The rectangle centred on `center` that holds every one of `rects` (a neighbour's reach
    /// about its current centre, so that a grid over the centres stays valid).
    pub fn around(center: Vec2, rects: &[UncertainRect]) -> Self {
        let half = rects.iter().fold(Vec2::zeros(), |h, r| {
            h.sup(&((r.center - center).abs() + r.half_extent))
        });
        Self {
            center,
            half_extent: half,
        }
    }

    /// The centre `c`: the broadcast nominal position.
    #[inline]
    pub fn center(&self) -> Vec2 {
        self.center
    }

    /// The half-extents `a >= 0`.
    #[inline]
    pub fn half_extent(&self) -> Vec2 {
        self.half_extent
    }

    /// `max_{y ∈ R} |p - y|²`, (9).
    #[inline]
    pub fn max_dist_sq(&self, p: Vec2) -> f64 {
        let dx = (p.x - self.center.x).abs() + self.half_extent.x;
        let dy = (p.y - self.center.y).abs() + self.half_extent.y;
        dx * dx + dy * dy
    }

    /// `min_{z ∈ R} |p - z|²`, (10).
    #[inline]
    pub fn min_dist_sq(&self, p: Vec2) -> f64 {
        let dx = ((p.x - self.center.x).abs() - self.half_extent.x).max(0.0);
        let dy = ((p.y - self.center.y).abs() - self.half_extent.y).max(0.0);
        dx * dx + dy * dy
    }

    /// How far `p` is inside `H_αβ` (self = α): `min dist to β − max dist to α`; the exact
    /// membership test of (6) is `gv_slack(p, β) >= 0`.
    #[inline]
    pub fn gv_slack(&self, beta: &UncertainRect, p: Vec2) -> f64 {
        beta.min_dist_sq(p).sqrt() - self.max_dist_sq(p).sqrt()
    }

    /// Whether the two closed rectangles intersect (touching counts): then `H_αβ` is empty.
    pub fn intersects(&self, other: &UncertainRect) -> bool {
        let d = (self.center - other.center).abs();
        let s = self.half_extent + other.half_extent;
        d.x <= s.x && d.y <= s.y
    }

    /// The rectangle as a polygon.
    pub fn polygon(&self) -> ConvexPolygon {
        ConvexPolygon::box_unchecked(
            self.center - self.half_extent,
            self.center + self.half_extent,
        )
    }
}
