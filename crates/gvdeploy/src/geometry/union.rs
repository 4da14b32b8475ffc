//! The area of a union of convex polygons (overlapping ones counted once), exactly: in every
//! vertical slab between two consecutive event abscissae (the vertices, and the crossings of
//! edges of different polygons) each polygon's cross-section is an interval whose ends move
//! linearly and never cross another's, so the length of the union is linear in the slab and the
//! midpoint rule integrates it exactly.

use super::polygon::segment_crossing;
use super::ConvexPolygon;

/// The y-interval of `p`'s cross-section at abscissa `x`, if the line meets it.
fn cross_section(p: &ConvexPolygon, x: f64) -> Option<(f64, f64)> {
    let v = p.vertices();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..v.len() {
        let (a, b) = (v[i], v[(i + 1) % v.len()]);
        if (a.x - x) * (b.x - x) > 0.0 || a.x == b.x {
            continue;
        }
        let y = a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x);
        lo = lo.min(y);
        hi = hi.max(y);
    }
    (lo <= hi).then_some((lo, hi))
}

/// The area of the union of `polygons`.
pub fn union_area(polygons: &[ConvexPolygon]) -> f64 {
    let polygons: Vec<&ConvexPolygon> = polygons
        .iter()
        .filter(|p| p.is_full_dimensional())
        .collect();
    let mut xs: Vec<f64> = polygons
        .iter()
        .flat_map(|p| p.vertices().iter().map(|v| v.x))
        .collect();
    for (i, p) in polygons.iter().enumerate() {
        for q in &polygons[i + 1..] {
            let (pv, qv) = (p.vertices(), q.vertices());
            for k in 0..pv.len() {
                for l in 0..qv.len() {
                    let (a, b) = (pv[k], pv[(k + 1) % pv.len()]);
                    let (c, d) = (qv[l], qv[(l + 1) % qv.len()]);
                    xs.extend(segment_crossing(a, b, c, d).map(|x| x.x));
                }
            }
        }
    }
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    let mut area = 0.0;
    let mut spans = Vec::with_capacity(polygons.len());
    for w in xs.windows(2) {
        let (x0, x1) = (w[0], w[1]);
        let xm = 0.5 * (x0 + x1);
        spans.clear();
        spans.extend(polygons.iter().filter_map(|p| cross_section(p, xm)));
        spans.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (mut length, mut reach) = (0.0, f64::NEG_INFINITY);
        for &(lo, hi) in &spans {
            if hi > reach {
                length += hi - lo.max(reach);
                reach = hi;
            }
        }
        area += length * (x1 - x0);
    }
    area
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Vec2;
    use crate::rng::SplitMix64;

    #[test]
    fn the_union_of_random_polygons_against_a_grid_and_the_exact_cases() {
        let sq = |c: Vec2, r: f64| ConvexPolygon::centered_box(c, Vec2::repeat(r)).unwrap();
        let a = sq(Vec2::zeros(), 1.0);
        assert!((union_area(std::slice::from_ref(&a)) - 4.0).abs() < 1e-12);
        assert!((union_area(&[a.clone(), a.clone()]) - 4.0).abs() < 1e-12);
        assert!((union_area(&[a.clone(), sq(Vec2::new(5.0, 0.0), 1.0)]) - 8.0).abs() < 1e-12);
        // two unit-half squares overlapping by a 1 x 2 strip
        assert!((union_area(&[a.clone(), sq(Vec2::new(1.0, 0.0), 1.0)]) - 6.0).abs() < 1e-12);
        let mut rng = SplitMix64::new(0x0A1);
        for case in 0..15 {
            let ps: Vec<ConvexPolygon> = (0..1 + case % 5)
                .map(|_| crate::geometry::random_convex(&mut rng, 2.0, 1.5, 6))
                .collect();
            let exact = union_area(&ps);
            let h = 0.01;
            let n = (8.0 / h) as usize;
            let mut inside = 0usize;
            for i in 0..n {
                for j in 0..n {
                    let x = Vec2::new(-4.0 + (i as f64 + 0.5) * h, -4.0 + (j as f64 + 0.5) * h);
                    if ps.iter().any(|p| p.margin(x) >= 0.0) {
                        inside += 1;
                    }
                }
            }
            let grid = inside as f64 * h * h;
            assert!(
                (exact - grid).abs() < 0.03 * grid.max(1.0),
                "case {case}: {exact} vs {grid}"
            );
            let sum: f64 = ps.iter().map(ConvexPolygon::area).sum();
            assert!(exact <= sum + 1e-9);
        }
    }
}
