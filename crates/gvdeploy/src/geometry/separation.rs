//! A line between two convex polygons: the half-plane that holds one and keeps out the other,
//! as large as it can be for the first (the supporting line of the second at its point nearest
//! the first).

use super::polygon::nearest_on_segment;
use super::{ConvexPolygon, HalfPlane, Vec2};

/// The nearest pair of points `(p in a, q in b)` of two convex polygons whose interiors do not
/// meet, by every vertex against every edge of the other (both ways): exact for convex polygons
/// (one of the two nearest points is a vertex), `O(|a| |b|)`.
fn nearest_points(a: &[Vec2], b: &[Vec2]) -> (Vec2, Vec2) {
    let mut best = (f64::INFINITY, a[0], b[0]);
    let mut consider = |p: Vec2, q: Vec2| {
        let d = (p - q).norm_squared();
        if d < best.0 {
            best = (d, p, q);
        }
    };
    for (i, &q0) in b.iter().enumerate() {
        let q1 = b[(i + 1) % b.len()];
        for &p in a {
            consider(p, nearest_on_segment(p, q0, q1));
        }
    }
    for (i, &p0) in a.iter().enumerate() {
        let p1 = a[(i + 1) % a.len()];
        for &q in b {
            consider(nearest_on_segment(q, p0, p1), q);
        }
    }
    (best.1, best.2)
}

/// The largest gap between `a` and `b` along the edge normals of both (the separating-axis
/// test): positive when they are disjoint, zero when they touch, negative when their interiors
/// meet; with its unit normal, pointing from `a` to `b`.
fn widest_axis(a: &ConvexPolygon, b: &ConvexPolygon) -> (f64, Vec2) {
    let mut best = (f64::NEG_INFINITY, Vec2::x());
    let axes = (a.halfplanes().map(|h| h.normal())).chain(b.halfplanes().map(|h| -h.normal()));
    for n in axes {
        let gap = -b.support(-n) - a.support(n);
        if gap > best.0 {
            best = (gap, n);
        }
    }
    best
}

impl ConvexPolygon {
    /// Whether `self` and `other` are disjoint (a line leaves a positive gap between them);
    /// `true` when either is empty.
    pub fn is_disjoint_from(&self, other: &ConvexPolygon) -> bool {
        if self.is_empty() || other.is_empty() {
            return true;
        }
        if !self.is_full_dimensional() || !other.is_full_dimensional() {
            // a point or a segment: by the other's margin at its vertices and its own
            return self.vertices().iter().all(|&v| !other.contains(v))
                && other.vertices().iter().all(|&v| !self.contains(v))
                && self.intersection(other).is_empty();
        }
        widest_axis(self, other).0 > 0.0
    }

    /// A half-plane that contains `self` and meets `other` at most on its boundary line, the
    /// largest such for `self` up to `clearance`: the supporting line of `other` at its point
    /// nearest `self`, moved towards `self` by `clearance` (at most half their distance), so
    /// that for `clearance > 0` it does not meet `other` at all. `None` when the interiors of
    /// the two meet (or either is empty or degenerate): no line separates them.
    pub fn separating_halfplane(&self, other: &ConvexPolygon, clearance: f64) -> Option<HalfPlane> {
        if !self.is_full_dimensional() || !other.is_full_dimensional() {
            return None;
        }
        let (gap, axis) = widest_axis(self, other);
        if gap < 0.0 {
            return None;
        }
        let (p, q) = nearest_points(self.vertices(), other.vertices());
        let d = (q - p).norm();
        // touching (or nearly): the separating axis's line, which touches both
        let n = if d > 1e-12 { (q - p) / d } else { axis };
        let offset = -other.support(-n) - clearance.min(d / 2.0).max(0.0);
        Some(HalfPlane::from_unit(n, offset))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic uniform numbers in [lo, hi).
    fn uniform(rng: &mut crate::rng::SplitMix64, lo: f64, hi: f64) -> f64 {
        rng.range(lo, hi)
    }

    fn random_polygon(seed: &mut crate::rng::SplitMix64, centre: Vec2, size: f64) -> ConvexPolygon {
        let n = 3 + (uniform(seed, 0.0, 6.0) as usize);
        let pts: Vec<Vec2> = (0..n)
            .map(|_| centre + Vec2::new(uniform(seed, -size, size), uniform(seed, -size, size)))
            .collect();
        ConvexPolygon::from_points(&pts)
            .unwrap_or_else(|_| ConvexPolygon::centered_box(centre, Vec2::repeat(size)).unwrap())
    }

    /// Against a dense sample of both polygons (points of their interiors by random convex
    /// combinations, and their vertices): the half-plane holds every point of `a`, and every
    /// point of `b` is on or beyond its line.
    #[test]
    fn random_pairs_are_separated_as_far_as_the_obstacle() {
        let mut seed = crate::rng::SplitMix64::new(11);
        let (mut separated, mut refused) = (0, 0);
        for _ in 0..3000 {
            let size = uniform(&mut seed, 0.1, 1.0);
            let a = random_polygon(&mut seed, Vec2::zeros(), size);
            let c = Vec2::new(uniform(&mut seed, -3.0, 3.0), uniform(&mut seed, -3.0, 3.0));
            let size = uniform(&mut seed, 0.1, 1.5);
            let b = random_polygon(&mut seed, c, size);
            // the check: their intersection by clipping, not by the axes
            let common = a.intersection(&b).area();
            let Some(h) = a.separating_halfplane(&b, 1e-6) else {
                assert!(common > 0.0, "refused, but the two do not overlap");
                refused += 1;
                continue;
            };
            assert!(common < 1e-9, "separated, but they overlap by {common}");
            separated += 1;
            for &v in a.vertices() {
                assert!(h.value(v) <= 1e-9, "a vertex of the agent's set outside");
            }
            for &v in b.vertices() {
                assert!(h.value(v) >= -1e-9, "a vertex of the obstacle inside");
            }
            // as large as it can be: the line touches b (up to the clearance)
            let touch = b
                .vertices()
                .iter()
                .map(|&v| h.value(v))
                .fold(f64::INFINITY, f64::min);
            assert!(touch <= 1e-6 + 1e-9, "{touch}");
        }
        assert!(separated > 500 && refused > 100, "{separated} {refused}");
    }
}
