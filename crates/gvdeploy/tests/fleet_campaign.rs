//! Seeded campaigns of random fleets, on quadrotors and on point masses: every scenario that `validate` accepts must fly
//! without breaking its guarantee — the monitor's verdict, checked against the record (every real
//! position finite and inside its agent's cell) and against an oracle independent of the cell
//! code (the exact inequality (6) on the logged nominals). The refusals are counted by reason.
//! `GVDEPLOY_CAMPAIGN=N` sets the number of scenarios per plant (default 300, what CI runs).

mod campaign_common;
use campaign_common::{cases, outside_exact_cells, random_workspace};

use gvdeploy::design::DesignError;
use gvdeploy::geometry::Vec2;
use gvdeploy::plant::QuadrotorParams;
use gvdeploy::rng::SplitMix64;
use gvdeploy::sim::{
    AgentSpec, CascadeProblem, Fault, FaultKind, PlantModel, Scenario, ScenarioError, Simulation,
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
    s.workspace = random_workspace(rng, 4.0, 9.0);
    let count = 2 + (rng.next_u64() % 7) as usize;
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
        s.faults.push(Fault {
            agent,
            start,
            kind,
            beyond_rectangle: false,
        });
    }
    let tube = &mut s.controller.tube;
    tube.ts = [0.1, 0.2, 0.25, 0.3][(rng.next_u64() % 4) as usize];
    tube.v_max = Vec2::new(rng.range(1.0, 10.0), rng.range(1.0, 10.0));
    tube.gain_rho = rng.range(0.5, 1.0);
    tube.l = Matrix2::identity() * [1.0, 0.8, 0.5, 0.3][(rng.next_u64() % 4) as usize];
    // objective points from the paper's 0.2 m/s to 10 m/s (large jumps of the nominal input)
    s.controller.agent.objective_rate = [0.2, 0.2, 1.0, 5.0, 10.0][(rng.next_u64() % 5) as usize];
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
        ScenarioError::Cascade { problem, .. } => match problem {
            CascadeProblem::Unstable { .. } => "cascade unstable".into(),
            CascadeProblem::Saturates { .. } => "cascade saturates".into(),
            CascadeProblem::TooSlow { .. } => "cascade too slow".into(),
            CascadeProblem::Lags { .. } => "quadrotor lags beyond its tube".into(),
            other => format!("cascade: {other}"),
        },
        ScenarioError::InfeasibleStart { .. } => "no feasible start".into(),
        ScenarioError::FleetDoesNotFit { .. } => "fleet does not fit".into(),
        other => format!("{other}"),
    }
}

/// Runs `n` random fleets on quadrotors (or point masses); panics on an accepted unsafe run.
fn campaign(n: usize, seed: u64, quadrotors: bool) {
    let params = QuadrotorParams::default();
    let mut rng = SplitMix64::new(seed);
    let (mut accepted, mut refused) = (0, BTreeMap::<String, usize>::new());
    let mut unsafe_runs = Vec::new();
    for case in 0..n {
        let mut scenario = random_scenario(&mut rng);
        scenario.plant = if quadrotors {
            PlantModel::Quadrotor(params.clone())
        } else {
            PlantModel::PointMass
        };
        let plan = match scenario.clone().plan() {
            Ok(plan) => plan,
            Err(e) => {
                *refused.entry(reason(&e)).or_default() += 1;
                continue;
            }
        };
        accepted += 1;
        let mut sim = Simulation::flown(plan, |_| 0).unwrap();
        let halves: Vec<Vec2> = sim
            .scenario()
            .agents
            .iter()
            .map(|a| a.half_extent)
            .collect();
        let workspace = sim.scenario().workspace.clone();
        let (mut outside, mut outside_exact) = (false, false);
        while !sim.finished() {
            let step = sim.step();
            outside |= step
                .agents
                .iter()
                .any(|a| !(a.real.x.is_finite() && a.real.y.is_finite()) || a.cell_margin < 0.0);
            // an oracle that shares no code with the cells
            outside_exact |= outside_exact_cells(step, &halves, &workspace);
        }
        let m = sim.monitor();
        // what the record shows, the monitor must have seen; the exact cell contains the
        // agent's (inner) cell, so a safe run stays in it too
        assert!(
            !outside || !m.safe(),
            "case {case}: the monitor missed a breach"
        );
        assert!(
            !outside_exact || !m.safe(),
            "case {case}: outside the exact cell, monitor silent"
        );
        if !m.safe() {
            let (sc, c) = (sim.scenario(), &sim.scenario().controller);
            unsafe_runs.push(format!(
                "case {case}: {:?}; {} agents, Ts {}, L {}, v_max {:?}, objective_rate {}, rho {}, seed {}, rectangles {:?}, faults {:?}",
                m.first_violation,
                sc.agents.len(),
                c.tube.ts,
                c.tube.l[(0, 0)],
                c.tube.v_max,
                c.agent.objective_rate,
                c.tube.gain_rho,
                sc.seed,
                sc.agents.iter().map(|a| a.half_extent).collect::<Vec<_>>(),
                sc.faults,
            ));
        }
    }
    let kind = if quadrotors {
        "quadrotor"
    } else {
        "point-mass"
    };
    println!(
        "{n} random {kind} fleets: {accepted} accepted, refused {refused:?}, {} unsafe",
        unsafe_runs.len()
    );
    assert!(
        unsafe_runs.is_empty(),
        "accepted but unsafe: {unsafe_runs:?}"
    );
    assert!(accepted > 0);
}

#[test]
fn every_accepted_quadrotor_fleet_flies_safely() {
    campaign(cases(300), 4242, true);
}

#[test]
fn every_accepted_point_mass_fleet_stays_safe() {
    campaign(cases(300), 77, false);
}
