//! One control step of a whole fleet (broadcasts, grid, every agent's local cell, Chebyshev
//! centre, tightened sets, MPC and observer, the monitor, the plants), point masses with the
//! paper's tuning, at N = 10 … 10,000 agents: on a jittered 3 m grid and from the random
//! feasible start (4 m pitch). `scripts/scaling.py` runs the same at 100,000 and draws the
//! growth curve.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use gvdeploy::plant::PointMass;
use gvdeploy::sim::{Scenario, Simulation};
use std::time::Duration;

fn simulation(n: usize, grid: bool) -> Simulation<PointMass> {
    let mut s = if grid {
        Scenario::grid_fleet(n, 3.0, Some(0.3), 1)
    } else {
        Scenario::grid_fleet(n, 4.0, None, 1)
    };
    s.duration = 1e5; // never finishes within a benchmark
    let mut sim = Simulation::new(s, PointMass::new).unwrap();
    // past the first steps, where every plan is cold
    for _ in 0..5 {
        sim.step();
    }
    sim
}

fn bench_fleet(c: &mut Criterion) {
    let mut group = c.benchmark_group("fleet_step");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(4));
    for n in [10, 100, 1000, 10_000] {
        for (name, grid) in [("grid", true), ("random", false)] {
            let mut sim = simulation(n, grid);
            group.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| sim.step().agents.len())
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench_fleet);
criterion_main!(benches);
