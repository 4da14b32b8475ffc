//! The local cells (exact pruning through the grid, and a limited range) against checks that do
//! not use them: every vertex satisfies the exact inequality (6) against every other agent
//! (brute force over the whole fleet), the all-pairs cell of `cell_into` lies inside, and with a
//! range the cells are pairwise disjoint. Random fleets of up to 2,000 agents with unequal,
//! zero-extent and degenerate rectangles, jittered grids and uniform draws.

use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::rng::SplitMix64;
use gvdeploy::voronoi::{CellApproximation, CellBuilder, Neighbourhood, PointGrid, UncertainRect};

/// A random fleet of `n` disjoint rectangles in a `side` square.
fn fleet(rng: &mut SplitMix64, n: usize, side: f64) -> Vec<UncertainRect> {
    let grid_like = rng.uniform() < 0.5;
    let cols = (n as f64).sqrt().ceil() as usize;
    let pitch = side / cols as f64;
    let mut rects: Vec<UncertainRect> = Vec::with_capacity(n);
    let mut tries = 0;
    while rects.len() < n && tries < 50 * n {
        tries += 1;
        let k = rects.len();
        let c = if grid_like {
            let (i, j) = (k % cols, k / cols);
            let jitter = Vec2::new(rng.range(-0.3, 0.3), rng.range(-0.3, 0.3)) * pitch;
            Vec2::new((i as f64 + 0.5) * pitch, (j as f64 + 0.5) * pitch) + jitter
        } else {
            Vec2::new(rng.range(0.0, side), rng.range(0.0, side))
        };
        let extent = |rng: &mut SplitMix64| match rng.next_u64() % 4 {
            0 => 0.0,
            _ => rng.range(0.0, 0.2) * pitch,
        };
        let h = Vec2::new(extent(rng), extent(rng));
        let r = UncertainRect::new(c, h).unwrap();
        if rects.iter().all(|o| !o.intersects(&r)) {
            rects.push(r);
        }
    }
    rects
}

/// The all-pairs cell of agent `i`.
fn all_pairs(
    w: &ConvexPolygon,
    rects: &[UncertainRect],
    i: usize,
    a: CellApproximation,
) -> ConvexPolygon {
    let others: Vec<UncertainRect> = (rects.iter().enumerate())
        .filter(|&(j, _)| j != i)
        .map(|(_, r)| *r)
        .collect();
    let mut out = ConvexPolygon::empty();
    CellBuilder::new().cell_into(w, &rects[i], &others, a, &mut out);
    out
}

/// Largest violation of (6) by the cell's vertices, against every other agent.
fn outside_exact(cell: &ConvexPolygon, rects: &[UncertainRect], i: usize) -> f64 {
    let mut worst = 0.0f64;
    for &v in cell.vertices() {
        for (j, r) in rects.iter().enumerate() {
            if j != i {
                worst = worst.max(-rects[i].gv_slack(r, v));
            }
        }
    }
    worst
}

#[test]
fn pruned_cells_lie_inside_the_exact_cells_and_contain_the_all_pairs_cells() {
    let mut rng = SplitMix64::new(2026);
    let mut builder = CellBuilder::new();
    let mut grid = PointGrid::new();
    let mut cell = ConvexPolygon::empty();
    let (mut checked, mut pruned_equal) = (0, 0);
    for case in 0..60 {
        let n = [2, 5, 20, 100, 400, 2000][case % 6];
        let side = (n as f64).sqrt() * rng.range(2.0, 4.0);
        let rects = fleet(&mut rng, n, side);
        let w = ConvexPolygon::rectangle(Vec2::new(-0.5, -0.5), Vec2::repeat(side + 0.5)).unwrap();
        let centres: Vec<Vec2> = rects.iter().map(|r| r.center()).collect();
        grid.rebuild(&centres, rng.range(0.5, 3.0) * side / (n as f64).sqrt());
        let hood = Neighbourhood {
            rects: &rects,
            grid: &grid,
            h_max: Neighbourhood::largest_half_diagonal(&rects),
            range: None,
        };
        let a = if case % 3 == 0 {
            CellApproximation::Tolerance(0.01)
        } else {
            CellApproximation::PaperChords
        };
        // the big fleets: a sample of agents (the brute force is quadratic)
        let agents: Vec<usize> = (0..rects.len())
            .step_by((rects.len() / 40).max(1))
            .collect();
        for &i in &agents {
            builder.local_cell_into(&w, i, &hood, a, &mut cell);
            let reference = all_pairs(&w, &rects, i, a);
            assert!(
                outside_exact(&cell, &rects, i) <= 1e-9,
                "case {case} agent {i}: outside the exact cell"
            );
            let scale = side.max(1.0);
            for &v in reference.vertices() {
                assert!(
                    cell.margin(v) >= -1e-9 * scale,
                    "case {case} agent {i}: the all-pairs cell is not inside"
                );
            }
            let same = (cell.area() - reference.area()).abs() <= 1e-9 * scale * scale;
            pruned_equal += usize::from(same);
            checked += 1;
        }
    }
    println!("{checked} cells checked, {pruned_equal} of the same area as all pairs");
    assert!(checked > 1000);
}

#[test]
fn cells_with_a_range_are_inside_the_exact_cells_and_pairwise_disjoint() {
    let mut rng = SplitMix64::new(99);
    let mut builder = CellBuilder::new();
    let mut grid = PointGrid::new();
    for case in 0..30 {
        let n = [3, 30, 300][case % 3];
        let side = (n as f64).sqrt() * 3.0;
        let rects = fleet(&mut rng, n, side);
        let w = ConvexPolygon::rectangle(Vec2::zeros(), Vec2::repeat(side)).unwrap();
        let centres: Vec<Vec2> = rects.iter().map(|r| r.center()).collect();
        grid.rebuild(&centres, 3.0);
        let h_max = Neighbourhood::largest_half_diagonal(&rects);
        let hood = Neighbourhood {
            rects: &rects,
            grid: &grid,
            h_max,
            range: Some(2.0 * h_max + rng.range(0.5, 8.0)),
        };
        let cells: Vec<ConvexPolygon> = (0..rects.len())
            .map(|i| {
                let mut c = ConvexPolygon::empty();
                builder.local_cell_into(&w, i, &hood, CellApproximation::PaperChords, &mut c);
                c
            })
            .collect();
        for (i, c) in cells.iter().enumerate() {
            assert!(outside_exact(c, &rects, i) <= 1e-9, "case {case} agent {i}");
            // within the range disc's radius of the own centre
            let r = 0.5 * (hood.range.unwrap() - rects[i].half_extent().norm() - h_max);
            for v in c.vertices() {
                assert!((v - rects[i].center()).norm() <= r * (1.0 + 1e-9));
            }
        }
        for i in 0..cells.len() {
            for j in i + 1..cells.len() {
                if cells[i].is_empty() || cells[j].is_empty() {
                    continue;
                }
                let mut both = cells[i].clone();
                for h in cells[j].halfplanes() {
                    if both.is_empty() {
                        break;
                    }
                    both = both.clip(&h);
                }
                assert!(
                    both.area() <= 1e-9,
                    "case {case}: cells {i} and {j} overlap"
                );
            }
        }
    }
}
