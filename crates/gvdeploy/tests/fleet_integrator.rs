//! The paper's scenario and randomised fleets on the point-mass plant (1): the guarantees hold.

use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::plant::PointMass;
use gvdeploy::sim::{AgentSpec, Fault, FaultKind, PlantModel, Scenario, Simulation, StepRecord};

fn run(scenario: Scenario) -> (Simulation<PointMass>, Vec<StepRecord>) {
    let mut sim = Simulation::new(scenario, PointMass::new).unwrap();
    let mut records = Vec::new();
    while !sim.finished() {
        records.push(sim.step().clone());
    }
    (sim, records)
}

#[test]
fn papers_scenario_on_the_point_mass() {
    let (sim, records) = run(Scenario::paper());
    let m = sim.monitor();
    println!(
        "min margin {} at {:?}, min pair {}, fallbacks {}",
        m.min_cell_margin, m.min_cell_margin_at, m.min_pair_distance, m.fallback_steps
    );
    assert_eq!(records.len(), 151);
    assert!(
        m.min_cell_margin >= 0.0,
        "a real position left its cell: {}",
        m.min_cell_margin
    );
    assert_eq!(m.fallback_steps, 0);
    let last = records.last().unwrap();
    assert!((last.t - 30.0).abs() < 1e-9);
    for a in &last.agents {
        let c = a.chebyshev.unwrap();
        let d_nc = (a.nominal - c).norm();
        let d_rn = (a.real - a.nominal).norm();
        println!(
            "agent {}: |nominal - chebyshev| = {d_nc:.2e}, |real - nominal| = {d_rn:.4}",
            a.id + 1
        );
        assert!(
            d_nc < 1e-2,
            "agent {} nominal {d_nc} from its centre",
            a.id + 1
        );
        if a.id == 3 {
            assert!(
                (d_rn - 0.2f64.hypot(0.2)).abs() < 1e-3,
                "agent 4 offset {d_rn}"
            );
        } else {
            assert!(d_rn < 1e-6, "agent {} real {d_rn} from nominal", a.id + 1);
        }
    }
}

/// A regular hexagon of circumradius `r`.
fn hexagon(r: f64) -> ConvexPolygon {
    let pts: Vec<Vec2> = (0..6)
        .map(|i| {
            let t = std::f64::consts::PI / 3.0 * i as f64;
            Vec2::new(r * t.cos(), r * t.sin())
        })
        .collect();
    ConvexPolygon::from_points(&pts).unwrap()
}

#[test]
fn randomised_hexagon_fleets_keep_the_guarantees() {
    for seed in 1..=6u64 {
        let mut rng = gvdeploy::rng::SplitMix64::new(seed * 7919);
        let agents: Vec<AgentSpec> = (0..8)
            .map(|_| AgentSpec {
                initial: None,
                half_extent: Vec2::new(rng.range(0.05, 0.2), rng.range(0.05, 0.2)),
            })
            .collect();
        let mut faults = Vec::new();
        for (i, a) in agents.iter().enumerate() {
            let r0 = a.half_extent;
            let kind = match i % 4 {
                0 => FaultKind::UniformNoise { half_extent: r0 },
                1 => FaultKind::ConstantBias(Vec2::new(
                    rng.range(-r0.x, r0.x),
                    rng.range(-r0.y, r0.y),
                )),
                2 => FaultKind::Drift {
                    rate: Vec2::new(0.02, -0.03),
                    limit: r0,
                },
                _ => continue,
            };
            faults.push(Fault {
                beyond_rectangle: false,
                agent: i,
                start: rng.range(0.0, 15.0),
                kind,
            });
        }
        let mut scenario = Scenario {
            workspace: hexagon(8.0),
            agents,
            seed,
            faults,
            plant: PlantModel::PointMass,
            ..Scenario::paper()
        };
        scenario.controller.tube.gain_rho = 0.64;
        scenario.duration = 20.0;
        let (sim, records) = run(scenario);
        let m = sim.monitor();
        println!(
            "seed {seed}: min margin {:.4}, min pair {:.3}, fallbacks {}",
            m.min_cell_margin, m.min_pair_distance, m.fallback_steps
        );
        assert!(
            m.min_cell_margin >= 0.0,
            "seed {seed}: margin {} at {:?}",
            m.min_cell_margin,
            m.min_cell_margin_at
        );
        assert_eq!(m.violations, 0);
        assert_eq!(m.fallback_steps, 0, "seed {seed}");
        // the tube holds: real position within S̃ ⊕ S of the nominal, every step
        for rec in &records {
            for (a, agent) in rec.agents.iter().zip(sim.agents()) {
                let s_sum = &agent.design().s_sum();
                assert!(
                    s_sum.margin(a.real - a.nominal) >= -1e-9,
                    "seed {seed} t {} agent {}",
                    rec.t,
                    a.id
                );
                assert!(a.command.x.is_finite() && a.command.y.is_finite());
            }
        }
    }
}
