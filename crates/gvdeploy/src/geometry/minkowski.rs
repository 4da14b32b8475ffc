//! Minkowski sum of convex polygons by merging their edge sequences (linear time).

use super::hull::{clean_ring, scale_of};
use super::{ConvexPolygon, Vec2, LINEAR_TOL};

impl ConvexPolygon {
    /// `self ⊕ other = { a + b }`. Degenerate operands (points, segments) are handled; the sum
    /// with the empty set is empty.
    pub fn minkowski_sum(&self, other: &ConvexPolygon) -> ConvexPolygon {
        if self.is_empty() || other.is_empty() {
            return ConvexPolygon::empty();
        }
        let (i0, ea) = edges_from_lowest(&self.vertices);
        let (j0, eb) = edges_from_lowest(&other.vertices);
        // Edges from the lowest vertex come in increasing polar angle in [0, 2π): merge them.
        let mut vertices = Vec::with_capacity(ea.len() + eb.len());
        let mut p = self.vertices[i0] + other.vertices[j0];
        let (mut i, mut j) = (0, 0);
        while i < ea.len() || j < eb.len() {
            vertices.push(p);
            let take_a = j >= eb.len() || (i < ea.len() && ea[i].0 <= eb[j].0);
            if take_a {
                p += ea[i].1;
                i += 1;
            } else {
                p += eb[j].1;
                j += 1;
            }
        }
        if vertices.is_empty() {
            vertices.push(p);
        }
        let tol = LINEAR_TOL * scale_of(&vertices);
        clean_ring(&mut vertices, tol);
        ConvexPolygon { vertices }
    }
}

/// Index of the lowest (then leftmost) vertex, and the edges from it as (angle in [0, 2π), vector).
fn edges_from_lowest(v: &[Vec2]) -> (usize, Vec<(f64, Vec2)>) {
    let n = v.len();
    let i0 = (0..n)
        .min_by(|&a, &b| v[a].y.total_cmp(&v[b].y).then(v[a].x.total_cmp(&v[b].x)))
        .unwrap_or(0);
    let edges = if n < 2 {
        Vec::new()
    } else {
        (0..n)
            .map(|k| {
                let e = v[(i0 + k + 1) % n] - v[(i0 + k) % n];
                let mut a = e.y.atan2(e.x);
                if a < 0.0 {
                    a += std::f64::consts::TAU;
                }
                (a, e)
            })
            .collect()
    };
    (i0, edges)
}
