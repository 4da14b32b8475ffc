//! Pontryagin difference `P ⊖ Q = { x : x + Q ⊆ P }` by per-edge support offsets.

use super::{ConvexPolygon, Vec2};

impl ConvexPolygon {
    /// `self ⊖ other = { x : x ⊕ other ⊆ self }`.
    ///
    /// For a full-dimensional `self` this is exact: `∩_i { n_i · x <= θ_i - h_Q(n_i) }` over the
    /// edges of `self`. For a degenerate `self` (point or segment) the result is exact when `other`
    /// is a point and empty otherwise (an inner answer). `P ⊖ ∅` is `P`.
    pub fn pontryagin_difference(&self, other: &ConvexPolygon) -> ConvexPolygon {
        if other.is_empty() {
            return self.clone();
        }
        // Shift Q so that it contains the origin: then every offset is inwards and the result
        // lies inside P, so clipping P itself by the offset half-planes is exact.
        let q0: Vec2 = other.vertices[0];
        if other.len() == 1 {
            return self.translated(-q0);
        }
        if !self.is_full_dimensional() {
            return ConvexPolygon::empty();
        }
        let mut out = self.clone();
        let mut scratch = Vec::with_capacity(self.len() + 2);
        for h in self.halfplanes() {
            let shift = other.support(h.normal) - h.normal.dot(&q0);
            out.clip_in_place(&h.shrunk(shift), &mut scratch);
        }
        out.translated(-q0)
    }
}
