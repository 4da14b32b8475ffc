//! Clipping of a convex polygon by a half-plane (one Sutherland–Hodgman pass), and intersection.

use super::hull::clean_ring;
use super::{ConvexPolygon, HalfPlane, Vec2, LINEAR_TOL};

impl ConvexPolygon {
    /// `self ∩ h`.
    pub fn clip(&self, h: &HalfPlane) -> ConvexPolygon {
        let mut out = Vec::with_capacity(self.vertices.len() + 1);
        clip_ring(&self.vertices, h, &mut out);
        ConvexPolygon { vertices: out }
    }

    /// `self ← self ∩ h` without allocating once `scratch` has grown: the hot-path form.
    pub fn clip_in_place(&mut self, h: &HalfPlane, scratch: &mut Vec<Vec2>) {
        // Fast exits: nothing to cut, or nothing left.
        let mut all_in = true;
        let mut all_out = true;
        for v in &self.vertices {
            let d = h.value(*v);
            all_in &= d <= 0.0;
            all_out &= d > 0.0;
        }
        if all_in {
            return;
        }
        if all_out {
            self.vertices.clear();
            return;
        }
        clip_ring(&self.vertices, h, scratch);
        std::mem::swap(&mut self.vertices, scratch);
    }

    /// `self ← self ∩ other`, without allocating once `scratch` has grown when `other` is full
    /// dimensional (the hot-path form of [`intersection`](Self::intersection), same result).
    pub fn intersect_in_place(&mut self, other: &ConvexPolygon, scratch: &mut Vec<Vec2>) {
        if other.is_full_dimensional() {
            for h in other.halfplanes() {
                self.clip_in_place(&h, scratch);
            }
        } else {
            *self = self.intersection(other);
        }
    }

    /// `self ∩ other`.
    pub fn intersection(&self, other: &ConvexPolygon) -> ConvexPolygon {
        if other.is_full_dimensional() {
            let mut out = self.clone();
            let mut scratch = Vec::new();
            for h in other.halfplanes() {
                out.clip_in_place(&h, &mut scratch);
            }
            out
        } else if self.is_full_dimensional() {
            // a point or segment inside a full polygon: clip the degenerate one
            other.intersection(self)
        } else {
            // two degenerate polygons: keep the vertices of each inside the other (inner result)
            let tol = LINEAR_TOL * self.scale().max(other.scale());
            let pts: Vec<Vec2> = self
                .vertices
                .iter()
                .filter(|&&v| other.margin(v) >= -tol)
                .chain(other.vertices.iter().filter(|&&v| self.margin(v) >= -tol))
                .copied()
                .collect();
            ConvexPolygon::from_points(&pts).unwrap_or_default()
        }
    }
}

/// One clipping pass of the closed ring `ring` by `h` into `out` (cleared first).
fn clip_ring(ring: &[Vec2], h: &HalfPlane, out: &mut Vec<Vec2>) {
    out.clear();
    let n = ring.len();
    if n == 0 {
        return;
    }
    if n == 1 {
        if h.contains(ring[0]) {
            out.push(ring[0]);
        }
        return;
    }
    let mut prev = ring[n - 1];
    let mut dprev = h.value(prev);
    for &cur in ring {
        let dcur = h.value(cur);
        if (dprev <= 0.0) != (dcur <= 0.0) {
            let t = dprev / (dprev - dcur);
            // the crossing, pulled exactly onto the line's inner side
            out.push(prev + (cur - prev) * t);
        }
        if dcur <= 0.0 {
            out.push(cur);
        }
        prev = cur;
        dprev = dcur;
    }
    let scale = out
        .iter()
        .fold(1.0_f64, |s, p| s.max(p.x.abs()).max(p.y.abs()));
    clean_ring(out, LINEAR_TOL * scale);
}
