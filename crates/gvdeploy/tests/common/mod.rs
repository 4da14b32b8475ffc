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

/// Area of the exact GV cell of agent `i`, by scanlines through a point `inside` it: on each
/// horizontal line the (convex) cell is an interval whose ends are found by bisection of the
/// membership test; the lengths are integrated by the trapezoid rule.
pub fn exact_area(
    w: &ConvexPolygon,
    agents: &[UncertainRect],
    i: usize,
    inner: &ConvexPolygon,
    lines: usize,
) -> f64 {
    let inside = inner.centroid().unwrap();
    let member = |p: Vec2| exact_member(w, agents, i, p);
    let (lo, hi) = w.bounding_box().unwrap();
    let reach = 2.0 * ((hi - lo).norm());
    // extent in y along the vertical through `inside`, then in x on each scanline
    let end = |from: Vec2, dir: Vec2| {
        let (mut a, mut b) = (0.0, reach);
        if !member(from) {
            return 0.0;
        }
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if member(from + dir * m) {
                a = m
            } else {
                b = m
            }
        }
        a
    };
    // The y-extent of a convex cell is not always on the vertical through `inside`: scan widely
    // and let empty lines contribute 0.
    let (ilo, ihi) = inner.bounding_box().unwrap();
    let pad = 0.05 * (ihi.y - ilo.y) + 1e-3;
    let y0 = (ilo.y - pad).max(lo.y);
    let y1 = (ihi.y + pad).min(hi.y);
    let h = (y1 - y0) / lines as f64;
    let mut total = 0.0;
    let mut prev_len = 0.0;
    for k in 0..=lines {
        let y = y0 + h * k as f64;
        // find a member on this scanline: the point of the line nearest `inside`, or search
        let mut len = 0.0;
        // a seed: the middle of the inner cell's chord on this line, when it has one
        let chord = inner
            .clip(&gvdeploy::geometry::HalfPlane::new(Vec2::new(0.0, 1.0), y).unwrap())
            .clip(&gvdeploy::geometry::HalfPlane::new(Vec2::new(0.0, -1.0), -y).unwrap());
        let start = chord.centroid().unwrap_or(Vec2::new(inside.x, y));
        let seed = if member(start) {
            Some(start)
        } else {
            (1..400)
                .flat_map(|j| {
                    [1.0, -1.0].map(|s| {
                        Vec2::new(inside.x + s * j as f64 * (ihi.x - ilo.x + 1.0) / 800.0, y)
                    })
                })
                .find(|&p| member(p))
        };
        if let Some(p) = seed {
            len = end(p, Vec2::new(1.0, 0.0)) + end(p, Vec2::new(-1.0, 0.0));
        }
        if k > 0 {
            total += 0.5 * h * (len + prev_len);
        }
        prev_len = len;
    }
    total
}
