//! One agent's complete control step (GV cell, Chebyshev centre, tightened sets, MPC, control
//! law, observer) among 4 agents, with the own active-set QP solver and with Clarabel.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use gvdeploy::agent::{Agent, AgentConfig, StepInput};
use gvdeploy::design::TubeDesign;
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::qp::QpSolverKind;
use gvdeploy::voronoi::UncertainRect;
use std::hint::black_box;
use std::sync::Arc;

fn bench_step(c: &mut Criterion) {
    let design = Arc::new(TubeDesign::paper().unwrap());
    let w = ConvexPolygon::centered_box(Vec2::zeros(), Vec2::new(5.0, 5.0)).unwrap();
    let r0 = Vec2::new(0.2, 0.2);
    // agent 1 mid-way to its centre, the others where the paper's run has them early on
    let others = [
        Vec2::new(-3.9, 3.6),
        Vec2::new(0.6, 2.4),
        Vec2::new(2.7, 0.9),
    ]
    .map(|p| UncertainRect::new(p, r0).unwrap());
    let y = Vec2::new(-1.9, -1.2);
    for (name, solver) in [
        ("active_set", QpSolverKind::ActiveSet),
        ("clarabel", QpSolverKind::Clarabel),
    ] {
        let mut config = AgentConfig::paper();
        config.mpc.solver = solver;
        let mut agent = Agent::new(0, design.clone(), config, w.clone(), y).unwrap();
        // warm up: a few steps so that the plan and the warm start are in place
        for _ in 0..3 {
            agent.step(StepInput::all(Some(y), &others));
        }
        c.bench_function(&format!("agent_step/{name}/4_agents"), |b| {
            b.iter_batched(
                || agent.clone(),
                |mut a| {
                    black_box(
                        a.step(StepInput::all(Some(black_box(y)), black_box(&others)))
                            .command,
                    )
                },
                BatchSize::SmallInput,
            )
        });
    }
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
