//! Convex hull (Andrew's monotone chain) and the clean-up of vertex lists.

use super::{cross, Vec2, LINEAR_TOL};

/// Scale of a point set for the relative tolerance: the largest absolute coordinate, at least 1.
pub(crate) fn scale_of(points: &[Vec2]) -> f64 {
    points
        .iter()
        .fold(1.0_f64, |s, p| s.max(p.x.abs()).max(p.y.abs()))
}

/// Convex hull in counter-clockwise order, starting from the lowest (then leftmost) point, with
/// duplicates and collinear points removed.
pub(crate) fn convex_hull(points: &[Vec2]) -> Vec<Vec2> {
    let mut pts: Vec<Vec2> = points.to_vec();
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let tol = LINEAR_TOL * scale_of(&pts);
    pts.dedup_by(|a, b| (*a - *b).norm() <= tol);
    if pts.len() < 3 {
        return pts;
    }
    let mut hull: Vec<Vec2> = Vec::with_capacity(2 * pts.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Vec2>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2 {
                let a = hull[hull.len() - 2];
                let b = hull[hull.len() - 1];
                // keep only strict left turns; a turn within tolerance counts as collinear
                let len = (p - a).norm().max(f64::MIN_POSITIVE);
                if cross(b - a, p - a) / len <= tol {
                    hull.pop();
                } else {
                    break;
                }
            }
            hull.push(p);
        }
        hull.pop();
    }
    clean_ring(&mut hull, tol);
    hull
}

/// Removes from a closed ring consecutive duplicates and vertices that lie on the line through
/// their neighbours, both within `tol`.
pub(crate) fn clean_ring(ring: &mut Vec<Vec2>, tol: f64) {
    loop {
        let n = ring.len();
        if n < 2 {
            return;
        }
        let mut removed = false;
        let mut i = 0;
        while i < ring.len() && ring.len() >= 2 {
            let n = ring.len();
            let prev = ring[(i + n - 1) % n];
            let cur = ring[i];
            let next = ring[(i + 1) % n];
            // squared forms of |cur − prev| <= tol and |cross| / |base| <= tol: no square
            // roots on the hot path (this runs after every clip of every cell)
            let tol2 = tol * tol;
            let dup = (cur - prev).norm_squared() <= tol2;
            let collinear = n >= 3 && {
                let base = next - prev;
                let len2 = base.norm_squared();
                let c = cross(base, cur - prev);
                len2 > tol2 && c * c <= tol2 * len2 && (cur - prev).dot(&(next - cur)) >= 0.0
            };
            if dup || collinear {
                ring.remove(i);
                removed = true;
            } else {
                i += 1;
            }
        }
        if ring.len() == 2 && (ring[0] - ring[1]).norm() <= tol {
            ring.truncate(1);
        }
        if !removed {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    #[test]
    fn clean_ring_drops_duplicates_and_collinear_leftovers_only() {
        let tol = 1e-12;
        // a square with a duplicate corner and a point in the middle of an edge
        let mut ring = vec![
            v(0.0, 0.0),
            v(0.0, 0.0),
            v(1.0, 0.0),
            v(2.0, 0.0),
            v(2.0, 2.0),
            v(0.0, 2.0),
        ];
        clean_ring(&mut ring, tol);
        assert_eq!(
            ring,
            vec![v(0.0, 0.0), v(2.0, 0.0), v(2.0, 2.0), v(0.0, 2.0)]
        );
        // within the tolerance counts as collinear, beyond it does not
        let mut nearly = vec![v(0.0, 0.0), v(1.0, 5e-13), v(2.0, 0.0), v(1.0, 1.0)];
        clean_ring(&mut nearly, tol);
        assert_eq!(nearly.len(), 3);
        let mut kink = vec![v(0.0, 0.0), v(1.0, 1e-6), v(2.0, 0.0), v(1.0, 1.0)];
        clean_ring(&mut kink, tol);
        assert_eq!(kink.len(), 4);
        // a spike back along an edge is not "collinear between its neighbours": it stays
        let mut spike = vec![v(0.0, 0.0), v(2.0, 0.0), v(1.0, 0.0)];
        clean_ring(&mut spike, tol);
        assert!(spike.len() >= 2);
        // degenerate rings: a repeated point collapses to one
        let mut point = vec![v(3.0, 3.0), v(3.0, 3.0), v(3.0, 3.0)];
        clean_ring(&mut point, tol);
        assert_eq!(point, vec![v(3.0, 3.0)]);
        let mut empty: Vec<Vec2> = Vec::new();
        clean_ring(&mut empty, tol);
        assert!(empty.is_empty());
    }

    #[test]
    fn hull_of_random_points_contains_them_all() {
        let mut seed = 11u64;
        let mut r = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for _ in 0..200 {
            let pts: Vec<Vec2> = (0..12).map(|_| v(r(), r())).collect();
            let hull = convex_hull(&pts);
            let n = hull.len();
            for i in 0..n {
                let (a, b) = (hull[i], hull[(i + 1) % n]);
                // counter-clockwise: every point on the left of every edge
                for p in &pts {
                    assert!(cross(b - a, p - a) >= -1e-12);
                }
            }
        }
    }
}
