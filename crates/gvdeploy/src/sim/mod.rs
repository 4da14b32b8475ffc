//! The fleet simulation: N agents, their plants and sensors, and the safety monitor.
//!
//! Data flows one way each control step `k`: every agent broadcasts `{x̄_α(k)} ⊕ R0_α`; each
//! sensor measures its plant; each agent steps with its measurement and the others' broadcasts;
//! the monitor checks the real positions against the cells; the plants advance one period.
//!
//! ```
//! use gvdeploy::plant::PointMass;
//! use gvdeploy::sim::{Scenario, Simulation};
//!
//! let mut scenario = Scenario::paper();
//! scenario.duration = 2.0;
//! let mut sim = Simulation::new(scenario, |x| Box::new(PointMass::new(x))).unwrap();
//! while !sim.finished() {
//!     sim.step();
//! }
//! assert!(sim.monitor().min_cell_margin >= 0.0);
//! assert_eq!(sim.monitor().fallback_steps, 0);
//! ```

mod monitor;
mod rng;
mod scenario;
mod sensor;

pub use monitor::SafetyMonitor;
pub use rng::SplitMix64;
pub use scenario::{AgentSpec, ControllerParams, Scenario};
pub use sensor::{Fault, FaultKind, Sensor};

use crate::agent::{Agent, Broadcast, StepOutcome};
use crate::design::TubeDesign;
use crate::geometry::{ConvexPolygon, Vec2};
use crate::plant::Plant;
use crate::voronoi::{guaranteed_cells, UncertainRect};
use crate::Error;
use std::sync::Arc;

/// One agent at one control step (all at time `t = k Ts`, before the step's update).
#[derive(Debug, Clone, PartialEq)]
pub struct AgentRecord {
    pub id: usize,
    pub real: Vec2,
    pub measured: Vec2,
    pub estimate: Vec2,
    pub nominal: Vec2,
    pub objective: Vec2,
    pub chebyshev: Option<Vec2>,
    pub chebyshev_radius: f64,
    pub cell: Vec<Vec2>,
    pub plan: Vec<Vec2>,
    pub command: Vec2,
    pub outcome: StepOutcome,
    /// Signed margin of the real position in the cell.
    pub cell_margin: f64,
}

/// The fleet at one control step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StepRecord {
    pub t: f64,
    pub agents: Vec<AgentRecord>,
}

/// A running simulation.
pub struct Simulation {
    scenario: Scenario,
    agents: Vec<Agent>,
    plants: Vec<Box<dyn Plant>>,
    sensors: Vec<Sensor>,
    monitor: SafetyMonitor,
    k: usize,
    steps: usize,
    broadcasts: Vec<Broadcast>,
    others: Vec<Broadcast>,
    real: Vec<Vec2>,
    record: StepRecord,
}

impl Simulation {
    /// Designs every agent's tube (once per distinct rectangle), draws the random start where
    /// positions are not given, and builds plants with `make_plant(initial position)`.
    pub fn new(
        scenario: Scenario,
        mut make_plant: impl FnMut(Vec2) -> Box<dyn Plant>,
    ) -> Result<Self, Error> {
        if scenario.agents.is_empty() {
            return Err(Error::OutOfRange {
                what: "number of agents".into(),
                value: 0.0,
                allowed: ">= 1".into(),
            });
        }
        let c = &scenario.controller;
        let agent_designs = design_fleet(&scenario)?;
        let initial = initial_positions(&scenario, &agent_designs)?;
        let sensors = sensors(&scenario);
        let config = c.agent_config();
        let mut agents = Vec::with_capacity(initial.len());
        for (i, (&x0, d)) in initial.iter().zip(&agent_designs).enumerate() {
            // the estimate and nominal start at the first measurement
            let y0 = sensors[i].measure(x0, 0.0);
            agents.push(Agent::new(
                i,
                d.clone(),
                config.clone(),
                scenario.workspace.clone(),
                y0,
            )?);
        }
        // the first measurement is taken again in step 0 (same bias; noise redrawn)
        let plants = initial.iter().map(|&x| make_plant(x)).collect();
        let steps = (scenario.duration / c.ts).round() as usize;
        Ok(Self {
            agents,
            plants,
            sensors,
            monitor: SafetyMonitor::default(),
            k: 0,
            steps,
            broadcasts: Vec::new(),
            others: Vec::new(),
            real: Vec::new(),
            record: StepRecord::default(),
            scenario,
        })
    }

    /// Control steps of a full run: `t = 0, Ts, …, duration` (the last one closes the run).
    pub fn total_steps(&self) -> usize {
        self.steps + 1
    }

    /// Whether the run is over.
    pub fn finished(&self) -> bool {
        self.k > self.steps
    }

    /// One control step; returns its record.
    pub fn step(&mut self) -> &StepRecord {
        let ts = self.scenario.controller.ts;
        let t = self.k as f64 * ts;
        self.broadcasts.clear();
        self.broadcasts
            .extend(self.agents.iter().map(Agent::broadcast));
        self.record.t = t;
        self.record.agents.clear();
        for i in 0..self.agents.len() {
            let real = self.plants[i].position();
            let measured = self.sensors[i].measure(real, t);
            self.others.clear();
            self.others.extend(
                self.broadcasts
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != i)
                    .map(|(_, b)| *b),
            );
            let agent = &mut self.agents[i];
            let (estimate, nominal) = (agent.estimate(), agent.nominal());
            let command = agent.step(measured, &self.others);
            let ball = agent.chebyshev();
            self.record.agents.push(AgentRecord {
                id: i,
                real,
                measured,
                estimate,
                nominal,
                objective: agent.objective(),
                chebyshev: ball.map(|b| b.center),
                chebyshev_radius: ball.map_or(0.0, |b| b.radius),
                cell: agent.cell().vertices().to_vec(),
                plan: agent.plan().to_vec(),
                command,
                outcome: agent.outcome(),
                cell_margin: agent.cell().margin(real),
            });
        }
        self.real.clear();
        self.real.extend(self.record.agents.iter().map(|a| a.real));
        self.monitor.observe(
            t,
            &self.real,
            self.agents.iter().map(Agent::cell),
            self.agents.iter().map(Agent::outcome),
        );
        if self.k < self.steps {
            for (plant, a) in self.plants.iter_mut().zip(&self.record.agents) {
                plant.advance(a.command, ts);
            }
        }
        self.k += 1;
        &self.record
    }

    /// The safety figures so far.
    pub fn monitor(&self) -> &SafetyMonitor {
        &self.monitor
    }

    /// The agents.
    pub fn agents(&self) -> &[Agent] {
        &self.agents
    }

    /// The plants.
    pub fn plants(&self) -> &[Box<dyn Plant>] {
        &self.plants
    }

    /// The scenario being run.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }
}

/// Every agent's tube design, computed once per distinct rectangle and shared; an error names
/// the first agent whose design fails.
pub fn design_fleet(scenario: &Scenario) -> Result<Vec<Arc<TubeDesign>>, Error> {
    let c = &scenario.controller;
    let mut designs: Vec<Arc<TubeDesign>> = Vec::new();
    scenario
        .agents
        .iter()
        .enumerate()
        .map(|(i, a)| {
            if let Some(d) = designs
                .iter()
                .find(|d| d.params.half_extent == a.half_extent)
            {
                return Ok(d.clone());
            }
            let d = TubeDesign::new(c.design_params(a.half_extent, &scenario.workspace)).map_err(
                |e| Error::ForAgent {
                    agent: i,
                    source: Box::new(e),
                },
            )?;
            let d = Arc::new(d);
            designs.push(d.clone());
            Ok(d)
        })
        .collect()
}

/// The agents' sensors, with their faults and noise seeds.
pub fn sensors(scenario: &Scenario) -> Vec<Sensor> {
    (0..scenario.agents.len())
        .map(|i| {
            let faults = scenario
                .faults
                .iter()
                .filter(|f| f.agent == i)
                .copied()
                .collect();
            Sensor::new(faults, scenario.seed ^ (0xA5A5_0000 + i as u64))
        })
        .collect()
}

/// Initial real positions: the given ones, and a seeded random feasible start for the others.
/// Feasible (Section IV-B): with the nominal positions the agents start from — their first
/// measurements `y(0) = x(0) + r(0)` — every nominal lies in its own GV cell tightened by
/// `S̃ ⊕ S`, which is the `l = 0` constraint of (19); then `x(0) ∈ V^g(0)` follows. Random agents
/// that are not feasible are redrawn, round after round.
pub fn initial_positions(
    scenario: &Scenario,
    designs: &[Arc<TubeDesign>],
) -> Result<Vec<Vec2>, Error> {
    let n = scenario.agents.len();
    let mut rng = SplitMix64::new(scenario.seed);
    let region = &designs[0].w_tightened;
    let Some((lo, hi)) = region.bounding_box() else {
        return Err(Error::EmptyTightenedSet {
            what: "workspace".into(),
            hint: "enlarge the workspace".into(),
        });
    };
    let draw = |rng: &mut SplitMix64, d: &TubeDesign| -> Vec2 {
        for _ in 0..10_000 {
            let p = Vec2::new(rng.range(lo.x, hi.x), rng.range(lo.y, hi.y));
            if d.w_tightened.margin(p) >= 0.0 {
                return p;
            }
        }
        d.w_tightened.centroid().unwrap_or(lo)
    };
    let mut pos: Vec<Vec2> = scenario
        .agents
        .iter()
        .zip(designs)
        .map(|(a, d)| a.initial.unwrap_or_else(|| draw(&mut rng, d)))
        .collect();
    let sensors = sensors(scenario);
    for _round in 0..2000 {
        let nominal: Vec<Vec2> = pos
            .iter()
            .zip(&sensors)
            .map(|(&x, s)| s.measure(x, 0.0))
            .collect();
        let rects: Vec<UncertainRect> = nominal
            .iter()
            .zip(&scenario.agents)
            .map(|(&c, a)| UncertainRect {
                center: c,
                half_extent: a.half_extent,
            })
            .collect();
        let cells = guaranteed_cells(
            &scenario.workspace,
            &rects,
            scenario.controller.approximation,
        );
        let bad: Vec<usize> = (0..n)
            .filter(|&i| !feasible_start(&cells[i], &designs[i], nominal[i]))
            .collect();
        if bad.is_empty() {
            return Ok(pos);
        }
        if let Some(&i) = bad.iter().find(|&&i| scenario.agents[i].initial.is_some()) {
            return Err(Error::InfeasibleStart {
                agent: i,
                hint: "its given initial position is not inside its guaranteed cell tightened by the tube (S̃ ⊕ S): move it away from the others and from the workspace boundary".into(),
            });
        }
        for i in bad {
            pos[i] = draw(&mut rng, &designs[i]);
        }
    }
    Err(Error::InfeasibleStart {
        agent: 0,
        hint: format!("no random feasible start found for {n} agents; give initial positions, shrink the rectangles or enlarge the workspace"),
    })
}

fn feasible_start(cell: &ConvexPolygon, design: &TubeDesign, x: Vec2) -> bool {
    let x_set = cell.pontryagin_difference(&design.s_sum);
    x_set.is_full_dimensional() && x_set.margin(x) >= 0.0
}
