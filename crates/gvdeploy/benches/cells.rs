//! One agent's guaranteed Voronoi cell among 4 and among 100 agents, and its Chebyshev centre.

use criterion::{criterion_group, criterion_main, Criterion};
use gvdeploy::chebyshev::ChebyshevSolver;
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::voronoi::{CellApproximation, CellBuilder, UncertainRect};
use std::hint::black_box;

/// `n` agents on a jittered grid in a square of side `side`, rectangles 0.2 × 0.2 (the paper's)
/// or unequal.
fn fleet(n: usize, side: f64) -> (ConvexPolygon, Vec<UncertainRect>) {
    let k = (n as f64).sqrt().ceil() as usize;
    let h = side / 2.0;
    let w = ConvexPolygon::rectangle(Vec2::new(-h, -h), Vec2::new(h, h)).unwrap();
    let step = side / k as f64;
    let mut rng = gvdeploy::rng::SplitMix64::new(12345);
    let mut rnd = move || rng.uniform();
    let agents = (0..n)
        .map(|i| {
            let (ix, iy) = ((i % k) as f64, (i / k) as f64);
            let c = Vec2::new(
                -h + step * (ix + 0.3 + 0.4 * rnd()),
                -h + step * (iy + 0.3 + 0.4 * rnd()),
            );
            UncertainRect::new(c, Vec2::new(0.1 + 0.15 * rnd(), 0.1 + 0.15 * rnd())).unwrap()
        })
        .collect();
    (w, agents)
}

fn bench_cells(c: &mut Criterion) {
    for &(n, side) in &[(4usize, 10.0), (100, 50.0)] {
        let (w, agents) = fleet(n, side);
        let own = agents[0];
        let others: Vec<UncertainRect> = agents[1..].to_vec();
        let mut builder = CellBuilder::new();
        let mut cell = ConvexPolygon::empty();
        for (name, approx) in [
            ("paper_chords", CellApproximation::PaperChords),
            ("tolerance_1e-4", CellApproximation::Tolerance(1e-4)),
        ] {
            c.bench_function(&format!("gv_cell/{name}/{n}_agents"), |b| {
                b.iter(|| {
                    builder.cell_into(
                        black_box(&w),
                        black_box(&own),
                        black_box(&others),
                        approx,
                        &mut cell,
                    );
                    black_box(cell.len())
                })
            });
        }
        builder.cell_into(&w, &own, &others, CellApproximation::PaperChords, &mut cell);
        let mut solver = ChebyshevSolver::default();
        c.bench_function(&format!("chebyshev_center/{n}_agents_cell"), |b| {
            b.iter(|| black_box(solver.solve(black_box(&cell))))
        });
    }
}

/// The spatial index of the broadcasts, rebuilt every step: a counting sort into a uniform grid
/// of the fleet's spacing, for 10,000 and 100,000 centres on a jittered 3 m grid.
fn bench_grid(c: &mut Criterion) {
    use gvdeploy::voronoi::PointGrid;
    for n in [10_000usize, 100_000] {
        let cols = (n as f64).sqrt().ceil() as usize;
        let mut rng = gvdeploy::rng::SplitMix64::new(7);
        let mut jitter = move || rng.range(-0.3, 0.3);
        let points: Vec<Vec2> = (0..n)
            .map(|k| {
                Vec2::new(
                    (k % cols) as f64 * 3.0 + jitter(),
                    (k / cols) as f64 * 3.0 + jitter(),
                )
            })
            .collect();
        let mut grid = PointGrid::new();
        grid.rebuild(&points, 3.0);
        c.bench_function(&format!("point_grid/rebuild/{n}"), |b| {
            b.iter(|| grid.rebuild(std::hint::black_box(&points), 3.0))
        });
    }
}

criterion_group!(benches, bench_cells, bench_grid);
criterion_main!(benches);
