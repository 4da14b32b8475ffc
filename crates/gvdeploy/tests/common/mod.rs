//! Random fleets and workspaces for the property tests, and an independent exact-cell oracle.
#![allow(dead_code)]

use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::voronoi::UncertainRect;
use proptest::prelude::*;

/// A random convex workspace: the hull of points on a jittered circle (radius 4 to 10).
pub fn workspace() -> impl Strategy<Value = ConvexPolygon> {
    (
        4.0..10.0f64,
        prop::collection::vec((0.0..1.0f64, 0.7..1.0f64), 5..12),
        -2.0..2.0f64,
        -2.0..2.0f64,
    )
        .prop_map(|(r, pts, cx, cy)| {
            let pts: Vec<Vec2> = pts
                .iter()
                .map(|&(a, s)| {
                    let t = a * std::f64::consts::TAU;
                    Vec2::new(cx + r * s * t.cos(), cy + r * s * t.sin())
                })
                .collect();
            ConvexPolygon::from_points(&pts).unwrap()
        })
        .prop_filter("full-dimensional", |w| w.area() > 1.0)
}

/// Up to `n` disjoint rectangles with centres inside `w` and unequal half-extents in [0, max_r].
pub fn fleet(
    w: &ConvexPolygon,
    centers: &[(f64, f64)],
    halves: &[(f64, f64)],
) -> Vec<UncertainRect> {
    let (lo, hi) = w.bounding_box().unwrap();
    let mut out: Vec<UncertainRect> = Vec::new();
    for (&(fx, fy), &(hx, hy)) in centers.iter().zip(halves) {
        let c = Vec2::new(lo.x + fx * (hi.x - lo.x), lo.y + fy * (hi.y - lo.y));
        if !w.contains(c) {
            continue;
        }
        let r = UncertainRect::new(c, Vec2::new(hx, hy)).unwrap();
        if out.iter().all(|o| !o.intersects(&r)) {
            out.push(r);
        }
    }
    out
}

/// Whether `p` is in the exact GV cell of agent `i`, (6) with (9)–(10), by its definition only.
pub fn exact_member(w: &ConvexPolygon, agents: &[UncertainRect], i: usize, p: Vec2) -> bool {
    w.margin(p) >= 0.0
        && agents
            .iter()
            .enumerate()
            .all(|(j, b)| j == i || b.min_dist_sq(p) >= agents[i].max_dist_sq(p))
}
