//! Properties of guaranteed Voronoi cells on random fleets and workspaces, and degenerate cases.

mod common;

use common::{exact_area, fleet, workspace};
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
    fn fine_cells_match_the_exact_area(
        w in workspace(),
        centers in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64), 2..8),
        halves in prop::collection::vec((0.0..0.5f64, 0.0..0.5f64), 8),
    ) {
        let agents = fleet(&w, &centers, &halves);
        let cells = guaranteed_cells(&w, &agents, CellApproximation::Tolerance(1e-4));
        // inner: no point of a cell lies outside the exact cell (a grid of samples, checked by the
        // exact rule of the test's own, not the library's cell code); tight: every chord is within
        // the tolerance of its arc, so the exact cell exceeds the inner one by at most a band of
        // that width along its perimeter (the scanline area falls short of the exact one by its
        // quadrature's error, up to 5e-4 of it on shrunk cases: a lower bound, so only this side)
        let tol = 1e-4_f64.max(CellApproximation::finest(&w));
        for (i, cell) in cells.iter().enumerate().take(3) {
            if cell.area() < 1e-2 { continue; }
            let (lo, hi) = cell.bounding_box().unwrap();
            for a in 0..60 {
                for b in 0..60 {
                    let p = lo + (hi - lo).component_mul(&Vec2::new(a as f64 + 0.5, b as f64 + 0.5)) / 60.0;
                    // a sample on the workspace's edge is outside it by rounding only
                    let edge = w.margin(p).abs() <= 1e-9;
                    let q = if edge { p + (w.centroid().unwrap() - p) * 1e-9 } else { p };
                    prop_assert!(!cell.contains(p) || common::exact_member(&w, &agents, i, q), "cell {} holds {:?}, outside the exact cell", i, p);
                }
            }
            let exact = exact_area(&w, &agents, i, cell, 2000);
            let v = cell.vertices();
            let perimeter: f64 = (0..v.len()).map(|k| (v[(k + 1) % v.len()] - v[k]).norm()).sum();
            let gap = exact - cell.area();
            prop_assert!(gap <= tol * perimeter + 1e-5 * exact, "cell {} area {} vs exact {}: {} more than a {} m band along its {} m perimeter", i, cell.area(), exact, gap, tol, perimeter);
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
