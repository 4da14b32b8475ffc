//! Issue 37: a seeded campaign of random importance densities (mixtures of 1–4 Gaussians, some
//! moving), fleets of 3–8 agents with random rectangles and faults inside them, point masses and
//! certified quadrotors. Each scenario flies twice from the same start, with the centroid
//! objective and with the paper's Chebyshev objective. Every run must be safe by the monitor and
//! by an oracle that shares no code with the cells (the exact inequality (6) on the logged
//! nominals); on static densities the centroid objective's final cost must come within a few
//! percent of a centralised Lloyd iteration from the same start and below the Chebyshev
//! objective's; on moving ones it must stay below the Chebyshev objective's and near the
//! centroidal configuration of the moment. `GVDEPLOY_CAMPAIGN=N` sets the number of scenarios
//! (default 300, what CI runs).

mod campaign_common;
use campaign_common::{cases, outside_exact_cells};

use gvdeploy::agent::Objective;
use gvdeploy::density::{Density, Gaussian};
use gvdeploy::geometry::Vec2;
use gvdeploy::plant::QuadrotorParams;
use gvdeploy::rng::SplitMix64;
use gvdeploy::sim::{AgentSpec, Fault, FaultKind, Guarantee, PlantModel, Scenario, Simulation};
use gvdeploy::voronoi::{lloyd, locational_cost};
use nalgebra::Matrix2;
use std::sync::Arc;

fn mixture(rng: &mut SplitMix64, moving: bool) -> Density {
    let k = 1 + (rng.next_u64() % 4) as usize;
    let features = (0..k)
        .map(|_| {
            let (a, b) = (rng.range(0.6, 2.0), rng.range(0.6, 2.0));
            let c = rng.range(-0.5, 0.5) * a * b;
            let speed = if moving { 0.04 } else { 0.0 };
            Gaussian {
                mean: Vec2::new(rng.range(-3.5, 3.5), rng.range(-3.5, 3.5)),
                covariance: Matrix2::new(a * a, c, c, b * b),
                weight: rng.range(0.3, 1.5),
                velocity: Vec2::new(rng.range(-speed, speed), rng.range(-speed, speed)),
            }
        })
        .collect();
    Density::Gaussians {
        floor: 0.005,
        features,
    }
}

fn random_scenario(rng: &mut SplitMix64, case: usize) -> (Scenario, bool) {
    let mut s = Scenario::paper();
    let count = 3 + (rng.next_u64() % 6) as usize;
    s.agents = (0..count)
        .map(|_| AgentSpec {
            initial: None,
            half_extent: Vec2::repeat(rng.range(0.1, 0.2)),
        })
        .collect();
    s.faults.clear();
    for agent in 0..count {
        if rng.uniform() < 0.3 {
            let r0 = s.agents[agent].half_extent;
            s.faults.push(Fault {
                agent,
                start: rng.range(0.0, 20.0),
                kind: FaultKind::ConstantBias(Vec2::new(
                    rng.range(-r0.x, r0.x),
                    rng.range(-r0.y, r0.y),
                )),
                beyond_rectangle: false,
            });
        }
    }
    let moving = rng.uniform() < 0.25;
    s.density = Some(mixture(rng, moving));
    // one in five on certified quadrotors (examples/paper-certified.toml's tuning)
    if case % 5 == 4 {
        s.plant = PlantModel::Quadrotor(QuadrotorParams::default());
        // the rectangle that tuning is certified for
        for a in &mut s.agents {
            a.half_extent = Vec2::repeat(0.2);
        }
        s.controller.tube.l = Matrix2::identity() * 0.5;
        s.controller.tube.gain_lambda = 0.99;
        s.controller.agent.mpc.input_change = Some(0.05);
        s.controller.guarantee = Guarantee::Rectangle;
        s.duration = 50.0;
    } else {
        s.plant = PlantModel::PointMass;
        s.controller.guarantee = Guarantee::Rectangle;
        s.duration = 40.0;
    }
    s.seed = rng.next_u64() % 100_000;
    (s, moving)
}

/// One flight: the start, the final real positions and their cost, and whether the oracle saw
/// a real position outside its exact cell; `None` when the scenario is refused.
/// What [`fly`] saw.
struct Flight {
    start: Vec<Vec2>,
    end: Vec<Vec2>,
    cost: f64,
    outside_exact: bool,
    safe: bool,
}

fn fly(sc: Scenario) -> Option<Flight> {
    let plan = match sc.plan() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("refused: {e}");
            return None;
        }
    };
    let mut sim = Simulation::flown(plan, |_| 0).ok()?;
    let halves: Vec<Vec2> = sim
        .scenario()
        .agents
        .iter()
        .map(|a| a.half_extent)
        .collect();
    let workspace = sim.scenario().workspace.clone();
    let (mut start, mut last, mut cost, mut outside) = (Vec::new(), Vec::new(), f64::NAN, false);
    while !sim.finished() {
        let step = sim.step();
        let real: Vec<Vec2> = step.agents.iter().map(|a| a.real).collect();
        if start.is_empty() {
            start = real.clone();
        }
        outside |= outside_exact_cells(step, &halves, &workspace);
        cost = step.coverage_cost.unwrap();
        last = real;
    }
    let safe = sim.monitor().safe();
    Some(Flight {
        start,
        end: last,
        cost,
        outside_exact: outside,
        safe,
    })
}

fn nearest_rank(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1]
}

#[test]
fn the_centroid_objective_covers_as_lloyd_does_and_stays_safe() {
    let mut rng = SplitMix64::new(3737);
    let n = cases(300);
    let (mut to_lloyd, mut below, mut flown) = (Vec::new(), 0, 0);
    let (mut moving_ratio, mut moving_below, mut moving_flown) = (Vec::new(), 0, 0);
    for case in 0..n {
        let (centroid, moving) = random_scenario(&mut rng, case);
        let mut chebyshev = centroid.clone();
        let density = Arc::new(centroid.density.clone().unwrap());
        let mut centroid = centroid;
        centroid.controller.agent.objective = Objective::Centroid(density.clone());
        chebyshev.controller.agent.objective = Objective::Chebyshev;
        let (Some(a), Some(b)) = (fly(centroid.clone()), fly(chebyshev)) else {
            continue;
        };
        let (start, end, cost) = (a.start, a.end, a.cost);
        let chebyshev_cost = b.cost;
        let safe = a.safe && b.safe && !a.outside_exact && !b.outside_exact;
        assert!(safe, "case {case}: unsafe");
        let (w, t) = (&centroid.workspace, centroid.duration);
        if moving {
            moving_flown += 1;
            moving_below += usize::from(cost < chebyshev_cost);
            let now = lloyd(w, &[], &density, t, &end, 2_000, 1e-7);
            moving_ratio.push(cost / locational_cost(w, &[], &density, t, &now).unwrap());
        } else {
            flown += 1;
            below += usize::from(cost < chebyshev_cost);
            let reached = lloyd(w, &[], &density, t, &start, 2_000, 1e-7);
            to_lloyd.push(cost / locational_cost(w, &[], &density, t, &reached).unwrap());
        }
    }
    let (p50, p90) = (
        nearest_rank(&mut to_lloyd, 0.5),
        nearest_rank(&mut to_lloyd, 0.9),
    );
    let moving_p90 = nearest_rank(&mut moving_ratio, 0.9);
    println!(
        "{n} scenarios: static {flown} flown, cost over Lloyd from the same start p50 {p50:.4} p90 {p90:.4} max {:.4}, below the Chebyshev objective's in {below}; moving {moving_flown} flown, over Lloyd of the moment p90 {moving_p90:.4}, below Chebyshev in {moving_below}",
        to_lloyd.last().unwrap()
    );
    assert!(
        flown >= n / 2 && moving_flown >= n / 10,
        "{flown} {moving_flown}"
    );
    assert!(p50 <= 1.03 && p90 <= 1.10, "p50 {p50} p90 {p90}");
    assert!(below as f64 >= 0.95 * flown as f64, "{below} of {flown}");
    assert!(moving_below as f64 >= 0.9 * moving_flown as f64 && moving_p90 <= 1.25);
}
