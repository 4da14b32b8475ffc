use crate::geometry::{ConvexPolygon, Vec2};
use crate::Error;

/// The uncertain rectangle `R_α = {c} ⊕ { r : |r_x| <= a_x, |r_y| <= a_y }` of an agent, (3):
/// centre `c` (the broadcast nominal position) and half-extents `a >= 0` (the sensor's bias bound).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UncertainRect {
    pub center: Vec2,
    pub half_extent: Vec2,
}

impl UncertainRect {
    /// A rectangle; non-finite values and negative half-extents are errors.
    pub fn new(center: Vec2, half_extent: Vec2) -> Result<Self, Error> {
        for &value in center.iter().chain(half_extent.iter()) {
            if !value.is_finite() {
                return Err(Error::NotFinite {
                    what: "rectangle".into(),
                    value,
                });
            }
        }
        for &value in half_extent.iter() {
            if value < 0.0 {
                return Err(Error::NegativeHalfExtent {
                    what: "rectangle".into(),
                    value,
                });
            }
        }
        Ok(Self {
            center,
            half_extent,
        })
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
        ConvexPolygon::centered_box(self.center, self.half_extent)
    }
}
