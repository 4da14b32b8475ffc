//! The campaign that attacks the rectangle guarantee (issue 19): seeded random fleets of both
//! plants asking for `guarantee = rectangle`; every accepted one is flown with its declared
//! faults, then with every agent's error drawn in its whole rectangle at every step — its own
//! worst-case sequence, uniform noise, random corners, random values held for random times —
//! and judged by checks that do not reuse the monitor: the exact inequality (6) with (9)–(10)
//! on the logged nominals, for a quadrotor at every 1 ms sample of its flight, and the
//! certificate's own bound `|x − x̄| <= deviation` against the nominal interpolated inside the
//! period. `GVDEPLOY_CAMPAIGN=N` sets the number of fleets per plant (default 200, what CI runs).

mod campaign_common;
use campaign_common::{cases, random_workspace};
use gvdeploy::plant::Vehicle;

use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::plant::QuadrotorParams;
use gvdeploy::rng::SplitMix64;
use gvdeploy::sim::{
    AgentSpec, ErrorTrace, Fault, FaultKind, Guarantee, PlantModel, Scenario, ScenarioError,
    Simulation,
};
use gvdeploy::voronoi::UncertainRect;
use nalgebra::Matrix2;
use std::collections::BTreeMap;
use std::sync::Arc;

fn random_scenario(rng: &mut SplitMix64, quadrotors: bool) -> Scenario {
    let mut s = Scenario::paper();
    s.controller.guarantee = Guarantee::Rectangle;
    s.workspace = random_workspace(rng, 5.0, 10.0);
    let count = 2 + (rng.next_u64() % 5) as usize;
    let extent = |rng: &mut SplitMix64| {
        if rng.uniform() < 0.15 {
            0.0
        } else {
            rng.range(0.02, 0.25)
        }
    };
    s.agents = (0..count)
        .map(|_| AgentSpec {
            initial: None,
            half_extent: Vec2::new(extent(rng), extent(rng)),
        })
        .collect();
    s.faults.clear();
    for agent in 0..count {
        let r0 = s.agents[agent].half_extent;
        let kind = match rng.next_u64() % 3 {
            0 => FaultKind::ConstantBias(Vec2::new(rng.range(-r0.x, r0.x), rng.range(-r0.y, r0.y))),
            1 => FaultKind::UniformNoise { half_extent: r0 },
            _ => continue,
        };
        let start = rng.range(0.0, 6.0);
        s.faults.push(fault(agent, start, kind));
    }
    let tube = &mut s.controller.tube;
    tube.ts = [0.1, 0.2, 0.2, 0.25][(rng.next_u64() % 4) as usize];
    tube.v_max = Vec2::new(rng.range(2.0, 6.0), rng.range(2.0, 6.0));
    tube.l = Matrix2::identity() * [1.0, 0.5, 0.5, 0.3][(rng.next_u64() % 4) as usize];
    tube.gain_rho = rng.range(0.5, 1.0);
    // the quadrotor's certificate needs slow tube gains: mostly λ near 1
    tube.gain_lambda = if quadrotors {
        tube.gain_rho = rng.range(0.5, 0.7);
        tube.l = Matrix2::identity() * [0.5, 0.3][(rng.next_u64() % 2) as usize];
        [0.97, 0.99, 0.99][(rng.next_u64() % 3) as usize]
    } else {
        [0.1, 0.5, 0.9, 0.99][(rng.next_u64() % 4) as usize]
    };
    s.controller.agent.mpc.input_change = match quadrotors {
        true => [None, Some(0.02), Some(0.02), Some(0.05)][(rng.next_u64() % 4) as usize],
        false => [None, Some(0.02), Some(0.05), Some(0.1)][(rng.next_u64() % 4) as usize],
    };
    s.controller.agent.objective_rate = [0.2, 0.5, 1.0, 5.0][(rng.next_u64() % 4) as usize];
    s.seed = rng.next_u64() % 100_000;
    s.duration = 12.0;
    s.plant = if quadrotors {
        PlantModel::Quadrotor(QuadrotorParams::default())
    } else {
        PlantModel::PointMass
    };
    s
}

fn fault(agent: usize, start: f64, kind: FaultKind) -> Fault {
    Fault {
        agent,
        start,
        kind,
        beyond_rectangle: false,
    }
}

/// The attacks: every agent's error over its whole rectangle from t = 0.
fn attacks(s: &Scenario, rng: &mut SplitMix64) -> Vec<(&'static str, Vec<Fault>)> {
    let steps = s.steps() + 2;
    let ts = s.controller.ts();
    let every = |make: &mut dyn FnMut(Vec2) -> FaultKind| -> Vec<Fault> {
        (0..s.agents.len())
            .map(|i| fault(i, 0.0, make(s.agents[i].half_extent)))
            .collect()
    };
    let corners =
        |rng: &mut SplitMix64, r0: Vec2, hold: &mut dyn FnMut(&mut SplitMix64) -> usize| {
            let sign = |rng: &mut SplitMix64| if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
            let mut rows = Vec::new();
            let mut k = 0;
            while k < steps {
                rows.push((k as f64 * ts, Vec2::new(sign(rng) * r0.x, sign(rng) * r0.y)));
                k += hold(rng);
            }
            FaultKind::Trace(Arc::new(ErrorTrace::new(rows).unwrap()))
        };
    let switching = |rng: &mut SplitMix64, r0: Vec2| {
        let mut rows = Vec::new();
        let mut k = 0;
        while k < steps {
            let r = Vec2::new(rng.range(-r0.x, r0.x), rng.range(-r0.y, r0.y));
            rows.push((k as f64 * ts, r));
            k += 1 + (rng.next_u64() % 20) as usize;
        }
        FaultKind::Trace(Arc::new(ErrorTrace::new(rows).unwrap()))
    };
    vec![
        ("declared", s.faults.clone()),
        ("worst case", every(&mut |_| FaultKind::WorstCase)),
        (
            "uniform",
            every(&mut |r0| FaultKind::UniformNoise { half_extent: r0 }),
        ),
        ("corners", every(&mut |r0| corners(rng, r0, &mut |_| 1))),
        ("switching", every(&mut |r0| switching(rng, r0))),
    ]
}

/// What one flight showed.
#[derive(Default)]
struct Flight {
    unsafe_: Option<String>,
    /// The first nominal outside its tightened cell.
    nominal_out: Option<String>,
    /// The largest `|x − x̄| / deviation` per axis over the agents with a certificate.
    ratio: f64,
    samples: usize,
}

fn fly(scenario: Scenario) -> Result<Flight, ScenarioError> {
    let plan = scenario.clone().plan()?;
    let deviation: Vec<Option<[f64; 2]>> = (0..scenario.agents.len())
        .map(|i| plan.certificate(i).map(|c| c.deviation))
        .collect();
    let tubes: Vec<ConvexPolygon> = plan.designs().iter().map(|d| d.tube().clone()).collect();
    assert!((0..scenario.agents.len()).all(|i| plan.guarantee(i) == Some(Guarantee::Rectangle)));
    let point_mass = matches!(scenario.plant, PlantModel::PointMass);
    let mut sim = Simulation::flown(plan, |_| 1)?;
    let halves: Vec<Vec2> = sim
        .scenario()
        .agents
        .iter()
        .map(|a| a.half_extent)
        .collect();
    let workspace = sim.scenario().workspace.clone();
    let ts = sim.scenario().controller.ts();
    let mut flight = Flight::default();
    // the exact cell (6) with (9)–(10) of agent i among the rectangles `rects`
    let inside = |rects: &[UncertainRect], i: usize, p: Vec2| {
        workspace.margin(p) >= -1e-9
            && rects
                .iter()
                .enumerate()
                .all(|(j, r)| j == i || rects[i].gv_slack(r, p) >= -1e-9)
    };
    while !sim.finished() {
        let step = sim.step();
        let t0 = step.t;
        let rects: Vec<UncertainRect> = (step.agents.iter().zip(&halves))
            .map(|(a, &h)| UncertainRect::new(a.nominal, h).unwrap())
            .collect();
        let motion: Vec<(Vec2, Vec2)> = step
            .agents
            .iter()
            .map(|a| (a.nominal, a.plan.first().copied().unwrap_or_default()))
            .collect();
        for (i, a) in step.agents.iter().enumerate() {
            // where a breach comes from: the nominal leaving its tightened cell (the MPC's
            // feasibility, which the tube assumes) is noted first
            if flight.nominal_out.is_none() {
                let tight = ConvexPolygon::from_points(&a.cell)
                    .map(|c| c.pontryagin_difference(&tubes[i]).margin(a.nominal));
                if let Ok(m) = tight {
                    if m < -1e-9 {
                        flight.nominal_out =
                            Some(format!("agent {i}'s nominal {m:.4} m outside its tightened cell at t = {t0} ({:?})", a.outcome));
                    }
                }
            }
            // (18): the real position within the tube around the nominal, at the control steps
            if point_mass && tubes[i].margin(a.real - a.nominal) < -1e-9 {
                flight.unsafe_ = Some(format!("agent {i} outside its tube at t = {t0}"));
            }
            if !(a.real.x.is_finite() && a.real.y.is_finite() && inside(&rects, i, a.real)) {
                flight.unsafe_ = Some(format!(
                    "agent {i} outside its exact cell at t = {t0}: real {:?}, nominal {:?}, {:?}",
                    a.real, a.nominal, a.outcome
                ));
            }
        }
        // the flight inside the period that just began: every 1 ms sample against the cells
        // of this step, and against the certified box around the interpolated nominal
        for (i, plant) in sim.plants_mut().iter_mut().enumerate() {
            let Vehicle::Quadrotor(q) = plant else {
                continue;
            };
            let (x_bar, v_bar) = motion[i];
            for s in q.take_samples() {
                let tau = s.t - t0;
                if !(tau > 1e-9 && tau <= ts + 1e-9) {
                    continue;
                }
                let p = Vec2::new(s.state[0], s.state[1]);
                flight.samples += 1;
                if !inside(&rects, i, p) {
                    flight.unsafe_ =
                        Some(format!("agent {i} outside its exact cell at t = {}", s.t));
                }
                if (s.state[2] - q.params().altitude).abs() > 0.5 {
                    flight.unsafe_ = Some(format!("agent {i} off its altitude at t = {}", s.t));
                }
                if let Some(d) = deviation[i] {
                    let e = p - (x_bar + v_bar * tau);
                    let r = (e.x.abs() / d[0]).max(e.y.abs() / d[1]);
                    flight.ratio = flight.ratio.max(r);
                    if r > 1.0 {
                        flight.unsafe_ = Some(format!(
                            "agent {i}: |x − x̄| = {e:?} beyond the certified ±{d:?} at t = {}",
                            s.t
                        ));
                    }
                }
            }
        }
    }
    if !sim.monitor().safe() && flight.unsafe_.is_none() {
        flight.unsafe_ = Some(format!("monitor: {:?}", sim.monitor().first_violation));
    }
    Ok(flight)
}

fn campaign(n: usize, seed: u64, quadrotors: bool) {
    // one stream per case, so that `GVDEPLOY_CAMPAIGN_CASE=K` flies case K alone
    let only: Option<usize> = std::env::var("GVDEPLOY_CAMPAIGN_CASE")
        .ok()
        .and_then(|v| v.parse().ok());
    let (mut accepted, mut refused) = (0, BTreeMap::<String, usize>::new());
    let (mut flights, mut samples, mut worst_ratio, mut no_start) = (0, 0, 0.0f64, 0);
    let mut unsafe_runs = Vec::new();
    for case in 0..n {
        if only.is_some_and(|k| k != case) {
            continue;
        }
        let mut rng = SplitMix64::new(seed ^ (case as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let scenario = random_scenario(&mut rng, quadrotors);
        if let Err(e) = scenario.clone().plan() {
            let key = match &e {
                ScenarioError::NotCertified { problem, .. } => {
                    let text = problem.failure.to_string();
                    format!(
                        "not certified: {}",
                        text.split(" (").next().unwrap_or(&text)
                    )
                }
                ScenarioError::Invalid { param, .. } => format!("invalid {param}"),
                ScenarioError::Design { .. } => "tube design".into(),
                other => other.to_string().chars().take(40).collect(),
            };
            *refused.entry(key).or_default() += 1;
            continue;
        }
        accepted += 1;
        for (name, faults) in attacks(&scenario, &mut rng) {
            let mut s = scenario.clone();
            s.faults = faults;
            // the start is drawn from the first measurements, so an attack can leave no
            // feasible start: counted, not flown
            let flight = match fly(s) {
                Ok(f) => f,
                Err(ScenarioError::InfeasibleStart { .. }) => {
                    no_start += 1;
                    continue;
                }
                Err(e) => panic!("case {case} {name}: {e}"),
            };
            flights += 1;
            samples += flight.samples;
            worst_ratio = worst_ratio.max(flight.ratio);
            if let Some(mut why) = flight.unsafe_ {
                if let Some(n) = flight.nominal_out {
                    why = format!("{n}; then {why}");
                }
                let why: String = why.chars().take(400).collect();
                unsafe_runs.push(format!(
                    "case {case} ({name}, input_change {:?}, Ts {}, rate {}): {why}",
                    scenario.controller.agent.mpc.input_change,
                    scenario.controller.ts(),
                    scenario.controller.agent.objective_rate
                ));
            }
        }
    }
    let kind = if quadrotors {
        "quadrotor"
    } else {
        "point-mass"
    };
    println!(
        "{n} random {kind} fleets asking for the rectangle: {accepted} accepted, refused {refused:?}; {flights} flights ({samples} 1 ms samples checked, {no_start} attacks without a feasible start), {} unsafe; largest |x − x̄| / certified deviation {worst_ratio:.3}",
        unsafe_runs.len()
    );
    assert!(unsafe_runs.is_empty(), "unsafe: {unsafe_runs:#?}");
    assert!(accepted > 0 || only.is_some());
}

#[test]
fn no_accepted_rectangle_quadrotor_fleet_breaks_under_any_attack() {
    campaign(cases(200), 1919, true);
}

#[test]
fn no_accepted_rectangle_point_mass_fleet_breaks_under_any_attack() {
    campaign(cases(200), 2020, false);
}

/// The paper's four quadrotors as certified (`examples/paper-certified.toml`'s tuning), flown
/// with uniform random errors over the whole rectangle on every agent, and with each agent's
/// worst-case sequence: safe, and inside the certified box.
#[test]
fn the_certified_paper_fleet_survives_errors_over_its_whole_rectangles() {
    let mut s = Scenario::paper();
    s.controller.guarantee = Guarantee::Rectangle;
    s.controller.tube.l = Matrix2::identity() * 0.5;
    s.controller.tube.gain_lambda = 0.99;
    s.controller.agent.mpc.input_change = Some(0.05);
    s.duration = 60.0;
    for kind in [
        FaultKind::UniformNoise {
            half_extent: Vec2::new(0.2, 0.2),
        },
        FaultKind::WorstCase,
    ] {
        for seed in [1, 2, 3] {
            let mut run = s.clone();
            run.seed = seed;
            run.faults = (0..4).map(|i| fault(i, 0.0, kind.clone())).collect();
            let flight = fly(run).unwrap();
            println!(
                "{kind:?} seed {seed}: largest |x − x̄| / certified {:.3}",
                flight.ratio
            );
            assert!(
                flight.unsafe_.is_none(),
                "{kind:?} seed {seed}: {:?}",
                flight.unsafe_
            );
        }
    }
}
