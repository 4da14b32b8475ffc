//! Properties of guaranteed Voronoi cells on random fleets and workspaces, and degenerate cases.

mod common;

use common::{fleet, workspace};
use gvdeploy::chebyshev::chebyshev_center;
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::voronoi::{
    exact_boundary, guaranteed_cell, guaranteed_cells, BoundaryPiece, CellApproximation,
    UncertainRect,
};
use proptest::prelude::*;

fn rect(x: f64, y: f64, rx: f64, ry: f64) -> UncertainRect {
    UncertainRect::new(Vec2::new(x, y), Vec2::new(rx, ry)).unwrap()
}

fn square(h: f64) -> ConvexPolygon {
    ConvexPolygon::rectangle(Vec2::new(-h, -h), Vec2::new(h, h)).unwrap()
}

/// Every vertex of every cell inside W and satisfying the exact inequality of (6) within 1e-9;
/// cells pairwise disjoint.
fn check_guaranteed(w: &ConvexPolygon, agents: &[UncertainRect], cells: &[ConvexPolygon]) {
    for (i, cell) in cells.iter().enumerate() {
        for &p in cell.vertices() {
            assert!(w.margin(p) >= -1e-9, "vertex {p:?} of cell {i} outside W");
            for (j, b) in agents.iter().enumerate() {
                if j != i {
                    let slack = agents[i].gv_slack(b, p);
                    assert!(
                        slack >= -1e-9,
                        "vertex {p:?} of cell {i} violates (6) against {j} by {slack}"
                    );
                }
            }
        }
        for other in &cells[i + 1..] {
            assert!(cell.intersection(other).area() <= 1e-9, "cells overlap");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn random_fleets_give_guaranteed_disjoint_cells(
        w in workspace(),
        centers in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64), 2..50),
        halves in prop::collection::vec((0.0..0.4f64, 0.0..0.4f64), 50),
        tol in prop::sample::select(vec![None, Some(1e-2), Some(1e-4)]),
    ) {
        let agents = fleet(&w, &centers, &halves);
        let approx = tol.map_or(CellApproximation::PaperChords, CellApproximation::Tolerance);
        let cells = guaranteed_cells(&w, &agents, approx);
        prop_assert_eq!(cells.len(), agents.len());
        check_guaranteed(&w, &agents, &cells);
        // the finer approximation contains the paper's
        if tol.is_some() {
            let paper = guaranteed_cells(&w, &agents, CellApproximation::PaperChords);
            for (c, p) in cells.iter().zip(&paper) {
                prop_assert!(c.area() >= p.area() - 1e-9);
            }
        }
    }

    #[test]
    fn fine_cells_lie_in_the_exact_cell_within_their_tolerance_of_its_boundary(
        w in workspace(),
        centers in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64), 2..8),
        halves in prop::collection::vec((0.0..0.5f64, 0.0..0.5f64), 8),
    ) {
        let agents = fleet(&w, &centers, &halves);
        let cells = guaranteed_cells(&w, &agents, CellApproximation::Tolerance(1e-4));
        let tol = 1e-4_f64.max(CellApproximation::finest(&w));
        // by the test's own exact rule, not the library's cell code (a scanline area of the exact
        // cell was the reference once: at 2,000 lines it is off by up to 1e-4 of the area either
        // way, as much as the tolerance allows the cell to miss)
        let member = |i: usize, p: Vec2| {
            // a point on the workspace's edge is outside it by rounding only
            let q = if w.margin(p).abs() <= 1e-9 { p + (w.centroid().unwrap() - p) * 1e-9 } else { p };
            common::exact_member(&w, &agents, i, q)
        };
        for (i, cell) in cells.iter().enumerate().take(3) {
            if cell.area() < 1e-2 { continue; }
            // inner: every sample of a grid over the cell is in the exact cell
            let (lo, hi) = cell.bounding_box().unwrap();
            for a in 0..60 {
                for b in 0..60 {
                    let p = lo + (hi - lo).component_mul(&Vec2::new(a as f64 + 0.5, b as f64 + 0.5)) / 60.0;
                    prop_assert!(!cell.contains(p) || member(i, p), "cell {} holds {:?}, outside the exact cell", i, p);
                }
            }
            // tight: from points along each edge, the exact cell's boundary is at most the
            // tolerance away outwards (the gap of a chord to its arc)
            let v = cell.vertices();
            for k in 0..v.len() {
                let (a, d) = (v[k], v[(k + 1) % v.len()] - v[k]);
                let normal = Vec2::new(d.y, -d.x).normalize();
                let out = if cell.contains((v[k] + d * 0.5) + normal * 1e-7) { -normal } else { normal };
                for t in 1..20 {
                    let m = a + d * (f64::from(t) / 20.0);
                    if !member(i, m + out * 1e-9) { continue; }
                    let (mut inside, mut outside) = (0.0, 10.0 * tol);
                    for _ in 0..50 {
                        let mid = 0.5 * (inside + outside);
                        if member(i, m + out * mid) { inside = mid } else { outside = mid }
                    }
                    prop_assert!(inside <= tol * (1.0 + 1e-6), "cell {} edge {} is {} m inside the exact boundary; tolerance {}", i, k, inside, tol);
                }
            }
        }
    }

    #[test]
    fn exact_boundary_points_are_on_the_boundary(
        a in (-3.0..3.0f64, -3.0..3.0f64, 0.0..0.6f64, 0.0..0.6f64),
        b in (-3.0..3.0f64, -3.0..3.0f64, 0.0..0.6f64, 0.0..0.6f64),
    ) {
        let (ra, rb) = (rect(a.0, a.1, a.2, a.3), rect(b.0, b.1, b.2, b.3));
        prop_assume!(!ra.intersects(&rb));
        let pieces = exact_boundary(&ra, &rb).unwrap();
        for piece in &pieces {
            for p in piece.sample(0.05, 5.0) {
                let f = ra.max_dist_sq(p).sqrt() - rb.min_dist_sq(p).sqrt();
                prop_assert!(f.abs() <= 1e-9 * (1.0 + p.norm()), "{piece:?}: f({p:?}) = {f}");
            }
        }
        let first_is_ray = matches!(pieces.first(), Some(BoundaryPiece::Ray { .. }));
        prop_assert!(first_is_ray);
        let last_is_ray = matches!(pieces.last(), Some(BoundaryPiece::Ray { .. }));
        prop_assert!(last_is_ray);
    }
}

#[test]
fn papers_two_agents_have_parabolic_boundaries_and_a_corridor() {
    let w = square(5.0);
    let agents = [rect(-2.0, -1.0, 0.2, 0.2), rect(2.0, 1.0, 0.2, 0.2)];
    let pieces = exact_boundary(&agents[0], &agents[1]).unwrap();
    assert!(pieces
        .iter()
        .any(|p| matches!(p, BoundaryPiece::Parabola { .. })));
    let cells = guaranteed_cells(&w, &agents, CellApproximation::PaperChords);
    check_guaranteed(&w, &agents, &cells);
    // the corridor: the mid point belongs to neither cell
    assert!(!cells[0].contains(Vec2::zeros()) && !cells[1].contains(Vec2::zeros()));
    assert!(cells[0].area() + cells[1].area() < w.area());
}

#[test]
fn overlapping_rectangles_give_empty_cells() {
    let w = square(5.0);
    let agents = [
        rect(0.0, 0.0, 0.3, 0.3),
        rect(0.5, 0.1, 0.3, 0.3),
        rect(3.0, 3.0, 0.1, 0.1),
    ];
    let cells = guaranteed_cells(&w, &agents, CellApproximation::PaperChords);
    assert!(cells[0].is_empty() && cells[1].is_empty());
    assert!(!cells[2].is_empty());
    assert!(chebyshev_center(&cells[0]).is_none());
}

#[test]
fn coincident_agents_give_empty_cells() {
    let w = square(5.0);
    let agents = [rect(1.0, 1.0, 0.0, 0.0), rect(1.0, 1.0, 0.0, 0.0)];
    let cells = guaranteed_cells(&w, &agents, CellApproximation::PaperChords);
    assert!(cells.iter().all(ConvexPolygon::is_empty));
}

#[test]
fn a_single_agent_gets_the_workspace() {
    let w = square(5.0);
    let cell = guaranteed_cell(
        &w,
        &rect(1.0, 2.0, 0.3, 0.1),
        &[],
        CellApproximation::PaperChords,
    );
    assert_eq!(cell, w);
}

#[test]
fn zero_size_rectangles_give_the_ordinary_voronoi_diagram() {
    let w = square(5.0);
    let sites = [(-2.0, -1.0), (2.5, 0.5), (0.3, 3.0), (-1.0, 2.2)];
    let agents: Vec<_> = sites.iter().map(|&(x, y)| rect(x, y, 0.0, 0.0)).collect();
    let cells = guaranteed_cells(&w, &agents, CellApproximation::PaperChords);
    let total: f64 = cells.iter().map(ConvexPolygon::area).sum();
    assert!(
        (total - w.area()).abs() < 1e-9,
        "Voronoi cells tile W: {total}"
    );
    for (i, cell) in cells.iter().enumerate() {
        // the ordinary cell: W clipped by the bisectors
        let mut v = w.clone();
        for (j, &(x, y)) in sites.iter().enumerate() {
            if j != i {
                let (p, q) = (Vec2::new(sites[i].0, sites[i].1), Vec2::new(x, y));
                let h = gvdeploy::geometry::HalfPlane::new(
                    q - p,
                    (q.norm_squared() - p.norm_squared()) / 2.0,
                )
                .unwrap();
                v = v.clip(&h);
            }
        }
        assert!((v.area() - cell.area()).abs() < 1e-9);
    }
}

#[test]
fn collinear_agents_split_the_workspace_into_strips() {
    let w = square(5.0);
    let agents: Vec<_> = [-3.0, 0.0, 3.0]
        .iter()
        .map(|&x| rect(x, 0.0, 0.2, 0.4))
        .collect();
    let cells = guaranteed_cells(&w, &agents, CellApproximation::PaperChords);
    check_guaranteed(&w, &agents, &cells);
    // the middle cell lies between the outer ones and is symmetric about x = 0
    let (lo, hi) = cells[1].bounding_box().unwrap();
    assert!((lo.x + hi.x).abs() < 1e-9 && hi.x < 1.5 && hi.x > 0.2);
    let ball = chebyshev_center(&cells[1]).unwrap();
    assert!(
        ball.center.norm() < 1e-9,
        "symmetric cell, centred: {:?}",
        ball.center
    );
}

#[test]
fn agents_touching_the_workspace_boundary() {
    let w = square(5.0);
    let agents = [
        rect(-4.8, 0.0, 0.2, 0.2),
        rect(4.8, 4.8, 0.2, 0.2),
        rect(0.0, -4.9, 0.3, 0.1),
    ];
    let cells = guaranteed_cells(&w, &agents, CellApproximation::Tolerance(1e-3));
    check_guaranteed(&w, &agents, &cells);
    assert!(cells.iter().all(|c| c.area() > 1.0));
    assert!(cells[0].contains(Vec2::new(-5.0, 0.0)));
}

#[test]
fn unequal_rectangles_bound_the_corridor_where_the_distances_say() {
    // On the axis y = 0: α's boundary solves sqrt((x+2.6)² + 0.6²) = 2 − x, i.e. x = −3.12/9.2;
    // β's solves 2 − x = x + 1.4, i.e. x = 0.3.
    let w = square(5.0);
    let agents = [rect(-2.0, 0.0, 0.6, 0.6), rect(2.0, 0.0, 0.0, 0.0)];
    let cells = guaranteed_cells(&w, &agents, CellApproximation::Tolerance(1e-5));
    check_guaranteed(&w, &agents, &cells);
    let xa = -3.12 / 9.2;
    assert!(cells[0].contains(Vec2::new(xa - 1e-4, 0.0)));
    assert!(!cells[0].contains(Vec2::new(xa + 1e-6, 0.0)));
    assert!(cells[1].contains(Vec2::new(0.3 + 1e-4, 0.0)));
    assert!(!cells[1].contains(Vec2::new(0.3 - 1e-6, 0.0)));
}
