//! The step of a fleet among obstacles against the same fleet without them (issue 26's bar:
//! 100 obstacles among 10,000 agents cost at most 1.5 times the step): point masses from the
//! random feasible start at a 4 m pitch, and 100 convex obstacles (triangles to hexagons, 1 to
//! 3 m across, any orientation) scattered over the workspace, seeded.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::plant::PointMass;
use gvdeploy::rng::SplitMix64;
use gvdeploy::sim::{Scenario, Simulation};
use std::time::Duration;

fn obstacles(side: f64, count: usize) -> Vec<ConvexPolygon> {
    let mut rng = SplitMix64::new(26);
    (0..count)
        .map(|_| {
            let c = Vec2::new(rng.range(2.0, side - 2.0), rng.range(2.0, side - 2.0));
            let (n, r, turn) = (
                3 + (rng.range(0.0, 4.0) as usize),
                rng.range(0.5, 1.5),
                rng.range(0.0, 6.3),
            );
            let pts: Vec<Vec2> = (0..n)
                .map(|k| {
                    let t = turn + std::f64::consts::TAU * k as f64 / n as f64;
                    c + Vec2::new(r * t.cos(), r * t.sin())
                })
                .collect();
            ConvexPolygon::from_points(&pts).expect("a polygon")
        })
        .collect()
}

fn simulation(n: usize, with: bool) -> Simulation<PointMass> {
    let mut s = Scenario::grid_fleet(n, 4.0, None, 1);
    if with {
        let (lo, hi) = s.workspace.bounding_box().expect("a workspace");
        s.obstacles = obstacles(hi.x - lo.x, 100)
            .into_iter()
            .map(|o| o.translated(lo))
            .collect();
    }
    s.duration = 1e5;
    let mut sim = Simulation::new(s, PointMass::new).expect("a feasible fleet");
    for _ in 0..5 {
        sim.step();
    }
    sim
}

fn bench_obstacles(c: &mut Criterion) {
    let mut group = c.benchmark_group("obstacles_step");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(6));
    for n in [1000, 10_000] {
        for (name, with) in [("none", false), ("100_obstacles", true)] {
            let mut sim = simulation(n, with);
            group.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| sim.step().agents.len())
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench_obstacles);
criterion_main!(benches);
