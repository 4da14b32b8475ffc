//! Large fleets: the run does not depend on the number of threads, and 10,000 agents start and
//! step safely.

use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::plant::PointMass;
use gvdeploy::sim::{AgentSpec, PlantModel, Scenario, Simulation, StepRecord};

/// `n` point-mass agents with the paper's tuning in a square of 16 m² per agent, random
/// feasible start.
fn fleet(n: usize, seed: u64) -> Scenario {
    let mut s = Scenario::paper();
    s.plant = PlantModel::PointMass;
    s.seed = seed;
    let side = 4.0 * (n as f64).sqrt();
    s.workspace = ConvexPolygon::rectangle(Vec2::zeros(), Vec2::repeat(side)).unwrap();
    let h = s.agents[0].half_extent;
    s.agents = vec![
        AgentSpec {
            initial: None,
            half_extent: h,
        };
        n
    ];
    s.faults.truncate(0);
    s
}

fn run(scenario: Scenario, steps: usize, threads: usize) -> Vec<StepRecord> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sim = Simulation::new(scenario, PointMass::new).unwrap();
        (0..steps).map(|_| sim.step().clone()).collect()
    })
}

#[test]
fn a_run_is_bit_identical_for_any_number_of_threads() {
    let mut scenario = fleet(300, 7);
    scenario.controller.comm_range = Some(5.0);
    let one = run(scenario.clone(), 6, 1);
    for threads in [2, 3, 8] {
        // PartialEq on f64 fields: equal bits (no NaN in a safe run)
        assert!(
            run(scenario.clone(), 6, threads) == one,
            "{threads} threads"
        );
    }
}

#[test]
fn ten_thousand_agents_start_and_step_safely() {
    let n = 10_000;
    let mut sim = Simulation::new(fleet(n, 3), PointMass::new).unwrap();
    for _ in 0..3 {
        let step = sim.step();
        assert_eq!(step.agents.len(), n);
        assert!(step.agents.iter().all(|a| a.cell_margin >= 0.0));
    }
    let m = sim.monitor();
    assert!(
        m.safe() && m.min_pair_distance > 0.0,
        "{:?}",
        m.first_violation
    );
}
