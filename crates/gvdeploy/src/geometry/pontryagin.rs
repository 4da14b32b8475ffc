//! Pontryagin difference `P ⊖ Q = { x : x + Q ⊆ P }` by per-edge support offsets.

use super::{ConvexPolygon, Vec2};

impl ConvexPolygon {
    /// `self ⊖ other = { x : x ⊕ other ⊆ self }`.
    ///
    /// For a full-dimensional `self` this is exact: `∩_i { n_i · x <= θ_i - h_Q(n_i) }` over the
    /// edges of `self`. For a degenerate `self` (point or segment) the result is exact when `other`
    /// is a point and empty otherwise (an inner answer). `P ⊖ ∅` is `P`.
    pub fn pontryagin_difference(&self, other: &ConvexPolygon) -> ConvexPolygon {
        let mut out = ConvexPolygon::empty();
        self.pontryagin_difference_into(other, &mut out, &mut Vec::new());
        out
    }

    /// [`pontryagin_difference`](Self::pontryagin_difference) into `out`, allocating nothing once
    /// `out` and `scratch` have grown: the hot-path form.
    pub fn pontryagin_difference_into(
        &self,
        other: &ConvexPolygon,
        out: &mut ConvexPolygon,
        scratch: &mut Vec<Vec2>,
    ) {
        out.vertices.clear();
        out.vertices.extend_from_slice(&self.vertices);
        if other.is_empty() {
            return;
        }
        // Shift Q so that it contains the origin: then every offset is inwards and the result
        // lies inside P, so clipping P itself by the offset half-planes is exact.
        let q0: Vec2 = other.vertices[0];
        if other.len() > 1 {
            if !self.is_full_dimensional() {
                out.vertices.clear();
                return;
            }
            for h in self.halfplanes() {
                let shift = other.support(h.normal()) - h.normal().dot(&q0);
                out.clip_in_place(&h.shrunk(shift), scratch);
            }
        }
        out.vertices.iter_mut().for_each(|v| *v -= q0);
    }
}
