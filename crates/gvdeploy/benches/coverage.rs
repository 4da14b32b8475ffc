//! The cost of coverage (issue 37): fleet steps of 1,000 and 4,000 point masses on a jittered
//! 3 m grid with the paper's Chebyshev objective, with the centroid objective under a density of
//! 32 Gaussian features per 1,000 agents (the same per cell at either size), and with the locational cost reported as well — each timed over steps 6
//! to 10 from the same start, so that the three fly the same geometry; and one cell's weighted
//! centroid against its Chebyshev centre.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use gvdeploy::agent::Objective;
use gvdeploy::chebyshev::ChebyshevSolver;
use gvdeploy::density::{Density, Gaussian};
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::plant::PointMass;
use gvdeploy::rng::SplitMix64;
use gvdeploy::sim::{Scenario, Simulation};
use nalgebra::Matrix2;
use std::hint::black_box;
use std::sync::Arc;
use std::time::Duration;

/// `k` features over the square `[lo, hi]²`, sigma 1–4 m (CoverageControl's default is 32).
fn features(k: usize, lo: f64, hi: f64) -> Density {
    let mut rng = SplitMix64::new(32);
    let features = (0..k)
        .map(|_| {
            let s = rng.range(1.0, 4.0);
            Gaussian {
                mean: Vec2::new(rng.range(lo, hi), rng.range(lo, hi)),
                covariance: Matrix2::new(s * s, 0.0, 0.0, s * s),
                weight: rng.range(0.5, 2.0),
                velocity: Vec2::zeros(),
            }
        })
        .collect();
    Density::Gaussians {
        floor: 0.001,
        features,
    }
}

/// Steps timed per run, after the warm-up steps.
const TIMED: usize = 5;

fn simulation(n: usize, objective: bool, cost: bool) -> Simulation<PointMass> {
    let mut s = Scenario::grid_fleet(n, 3.0, Some(0.3), 1);
    s.duration = 1e5;
    let (lo, hi) = s.workspace.bounding_box().unwrap();
    // 32 features per 1,000 agents: the same density of features over a larger square
    let d = features(32 * n / 1000, lo.x, hi.x);
    if objective {
        s.controller.agent.objective = Objective::Centroid(Arc::new(d.clone()));
    }
    if cost {
        s.density = Some(d);
    }
    let mut sim = Simulation::new(s, PointMass::new).unwrap();
    for _ in 0..5 {
        sim.step();
    }
    sim
}

fn bench_coverage(c: &mut Criterion) {
    let mut group = c.benchmark_group("coverage_step");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(4));
    for n in [1000, 4000] {
        for (name, objective, cost) in [
            ("chebyshev", false, false),
            ("centroid", true, false),
            ("centroid_and_cost", true, true),
        ] {
            group.bench_with_input(BenchmarkId::new(name, n), &n, |b, &n| {
                b.iter_custom(|runs| {
                    let mut total = Duration::ZERO;
                    for _ in 0..runs {
                        let mut sim = simulation(n, objective, cost);
                        let start = std::time::Instant::now();
                        for _ in 0..TIMED {
                            black_box(sim.step().agents.len());
                        }
                        total += start.elapsed() / TIMED as u32;
                    }
                    total
                })
            });
        }
    }
    group.finish();
    let cell = ConvexPolygon::from_points(&[
        Vec2::new(-5.0, -5.0),
        Vec2::new(-0.3, -5.0),
        Vec2::new(-0.2, -0.4),
        Vec2::new(-5.0, -0.1),
    ])
    .unwrap();
    let d = features(3, -5.0, 5.0);
    c.bench_function("objective/centroid/3_gaussians", |b| {
        b.iter(|| black_box(d.centroid(black_box(&cell), 0.0)))
    });
    let mut solver = ChebyshevSolver::default();
    c.bench_function("objective/chebyshev_center", |b| {
        b.iter(|| black_box(solver.solve(black_box(&cell))))
    });
}

criterion_group!(benches, bench_coverage);
criterion_main!(benches);
