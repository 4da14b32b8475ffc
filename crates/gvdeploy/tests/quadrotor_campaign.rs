//! A seeded campaign of random quadrotor fleets: every scenario that `validate` accepts must fly
//! without breaking its guarantee (the monitor's verdict, and an independent look at the record:
//! every real position inside its agent's cell, finite, at every step). The refusals are counted
//! by reason. `GVDEPLOY_CAMPAIGN=N` sets the number of scenarios (default 40).

use gvdeploy::design::DesignError;
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::plant::{InnerLoopGains, Quadrotor, QuadrotorParams};
use gvdeploy::sim::{
    AgentSpec, Fault, FaultKind, PlantModel, Scenario, ScenarioError, Simulation, SplitMix64,
};
use nalgebra::Matrix2;
use std::collections::BTreeMap;

fn extent(rng: &mut SplitMix64) -> f64 {
    if rng.uniform() < 0.25 {
        0.0
    } else {
        rng.range(0.02, 0.25)
    }
}

fn random_scenario(rng: &mut SplitMix64) -> Scenario {
    let mut s = Scenario::paper();
    let r = rng.range(4.0, 9.0);
    let n = 5 + (rng.next_u64() % 4) as usize;
    let pts: Vec<Vec2> = (0..n)
        .map(|i| {
            let t = std::f64::consts::TAU * (i as f64 + rng.range(-0.2, 0.2)) / n as f64;
            Vec2::new(r * t.cos(), r * t.sin())
        })
        .collect();
    s.workspace = ConvexPolygon::from_points(&pts).unwrap();
    let count = 2 + (rng.next_u64() % 4) as usize;
    let shared = Vec2::new(extent(rng), extent(rng));
    s.agents = (0..count)
        .map(|_| AgentSpec {
            initial: None,
            half_extent: if rng.uniform() < 0.5 {
                shared
            } else {
                Vec2::new(extent(rng), extent(rng))
            },
        })
        .collect();
    s.faults.clear();
    for agent in 0..count {
        let r0 = s.agents[agent].half_extent;
        let start = rng.range(0.0, 8.0);
        let kind = match rng.next_u64() % 4 {
            0 => FaultKind::ConstantBias(Vec2::new(rng.range(-r0.x, r0.x), rng.range(-r0.y, r0.y))),
            1 => FaultKind::Drift {
                rate: Vec2::new(rng.range(-0.05, 0.05), rng.range(-0.05, 0.05)),
                limit: r0,
            },
            2 => FaultKind::UniformNoise {
                half_extent: r0 * rng.range(0.0, 1.0),
            },
            _ => continue,
        };
        s.faults.push(Fault { agent, start, kind });
    }
    let tube = &mut s.controller.tube;
    tube.ts = [0.1, 0.2, 0.25, 0.3][(rng.next_u64() % 4) as usize];
    tube.v_max = Vec2::new(rng.range(1.0, 6.0), rng.range(1.0, 6.0));
    tube.gain_rho = rng.range(0.5, 1.0);
    tube.l = Matrix2::identity() * [1.0, 0.8, 0.5, 0.3][(rng.next_u64() % 4) as usize];
    s.seed = rng.next_u64() % 100_000;
    s.duration = 12.0;
    s
}

fn reason(e: &ScenarioError) -> String {
    match e {
        ScenarioError::Invalid { param, .. } => format!("invalid {param}"),
        ScenarioError::Design { source, .. } => match source {
            DesignError::LmiInfeasible { .. } => "tube LMIs infeasible".into(),
            DesignError::EmptyTightenedSet { .. } => "tightened set empty".into(),
            other => format!("design: {other}"),
        },
        ScenarioError::Cascade { problem, .. } => {
            let text = problem.to_string();
            if text.contains("unstable") {
                "cascade unstable".into()
            } else if text.contains("saturate") {
                "cascade saturates".into()
            } else {
                "cascade too slow".into()
            }
        }
        ScenarioError::InfeasibleStart { .. } => "no feasible start".into(),
        ScenarioError::FleetDoesNotFit { .. } => "fleet does not fit".into(),
        other => format!("{other}"),
    }
}

#[test]
fn every_accepted_quadrotor_fleet_flies_safely() {
    let n: usize = std::env::var("GVDEPLOY_CAMPAIGN")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(40);
    let params = QuadrotorParams::default();
    let gains = InnerLoopGains::design(&params).unwrap();
    let mut rng = SplitMix64::new(4242);
    let (mut accepted, mut refused) = (0, BTreeMap::<String, usize>::new());
    let mut unsafe_runs = Vec::new();
    for case in 0..n {
        let mut scenario = random_scenario(&mut rng);
        scenario.plant = PlantModel::Quadrotor(params.clone());
        let plan = match scenario.validate() {
            Ok(plan) => plan,
            Err(e) => {
                *refused.entry(reason(&e)).or_default() += 1;
                continue;
            }
        };
        accepted += 1;
        let mut sim = Simulation::from_plan(scenario, plan, |x| {
            Quadrotor::with_gains(params.clone(), gains.clone(), x)
        })
        .unwrap();
        let mut outside = false;
        while !sim.finished() {
            let step = sim.step();
            outside |= step
                .agents
                .iter()
                .any(|a| !(a.real.x.is_finite() && a.real.y.is_finite()) || a.cell_margin < 0.0);
        }
        let m = sim.monitor();
        // what the record shows, the monitor must have seen
        assert!(
            !outside || !m.safe(),
            "case {case}: the monitor missed a breach"
        );
        if !m.safe() {
            unsafe_runs.push(format!("case {case}: {:?}", m.first_violation));
        }
    }
    println!(
        "{n} random quadrotor fleets: {accepted} accepted, refused {refused:?}, {} unsafe",
        unsafe_runs.len()
    );
    assert!(
        unsafe_runs.is_empty(),
        "accepted but unsafe: {unsafe_runs:?}"
    );
    assert!(accepted > 0);
}
