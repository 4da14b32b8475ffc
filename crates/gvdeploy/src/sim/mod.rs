//! The fleet simulation: N agents, their plants and sensors, and the safety monitor.
//!
//! Data flows one way each control step `k`: every agent broadcasts `{x̄_α(k)} ⊕ R0_α`; each
//! sensor measures its plant; each agent steps with its measurement and the others' broadcasts
//! and returns the record of its step; the monitor checks the real positions against the cells;
//! the plants advance one period.
//!
//! ```
//! use gvdeploy::plant::PointMass;
//! use gvdeploy::sim::{Scenario, Simulation};
//!
//! let mut scenario = Scenario::paper();
//! scenario.duration = 2.0;
//! let mut sim = Simulation::new(scenario, PointMass::new).unwrap();
//! while !sim.finished() {
//!     let step = sim.step();
//!     assert!(step.agents.iter().all(|a| a.cell_margin >= 0.0));
//! }
//! assert!(sim.monitor().min_cell_margin >= 0.0);
//! assert_eq!(sim.monitor().fallback_steps, 0);
//! ```

mod cascade_check;
mod error;
mod monitor;
mod param;
mod plan;
mod rng;
mod scenario;
mod sensor;
mod start;
mod validate;

pub use error::{CascadeProblem, Invalid, ScenarioError, INITIAL_HINT, NO_RANDOM_START};
pub use monitor::{SafetyMonitor, Violation, ViolationKind};
pub use param::{Allowed, Param, QuadrotorParam};
pub use plan::FleetPlan;
pub use rng::SplitMix64;
pub use scenario::{AgentSpec, ControllerParams, PlantModel, Scenario};
pub use sensor::{Fault, FaultKind, Sensor};
pub use validate::{MAX_STEPS, MAX_WORKSPACE_VERTICES};

use crate::agent::{Agent, AgentStep, Broadcast, StepOutcome};
use crate::geometry::Vec2;
use crate::plant::Plant;
use crate::qp::QpStatus;

/// One agent at one control step (all at time `t = k Ts`, before the step's update).
#[derive(Debug, Clone, PartialEq)]
pub struct AgentRecord {
    /// The agent (0-based).
    pub id: usize,
    /// The real position `x(k)` (only the monitor sees it).
    pub real: Vec2,
    /// The measurement `y(k)`.
    pub measured: Vec2,
    /// The estimate `x̂(k)`.
    pub estimate: Vec2,
    /// The nominal position `x̄(k)`.
    pub nominal: Vec2,
    /// The objective point.
    pub objective: Vec2,
    /// The Chebyshev centre of the cell; `None` for an empty cell.
    pub chebyshev: Option<Vec2>,
    /// The Chebyshev radius (0 for an empty cell).
    pub chebyshev_radius: f64,
    /// The cell's vertices.
    pub cell: Vec<Vec2>,
    /// The nominal inputs planned.
    pub plan: Vec<Vec2>,
    /// The command `v(k)`.
    pub command: Vec2,
    /// How the step ended.
    pub outcome: StepOutcome,
    /// The QP's status.
    pub qp_status: QpStatus,
    /// Signed margin of the real position in the cell.
    pub cell_margin: f64,
}

impl AgentRecord {
    fn new(id: usize, real: Vec2, measured: Vec2, step: &AgentStep<'_>) -> Self {
        Self {
            id,
            real,
            measured,
            estimate: step.estimate,
            nominal: step.nominal,
            objective: step.objective,
            chebyshev: step.chebyshev.map(|b| b.center),
            chebyshev_radius: step.chebyshev.map_or(0.0, |b| b.radius),
            cell: step.cell.vertices().to_vec(),
            plan: step.plan.to_vec(),
            command: step.command,
            outcome: step.outcome,
            qp_status: step.qp.status,
            cell_margin: step.cell.margin(real),
        }
    }
}

/// The fleet at one control step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StepRecord {
    /// Time `k Ts` (s).
    pub t: f64,
    /// Every agent, in fleet order.
    pub agents: Vec<AgentRecord>,
}

/// A running simulation over plants of type `P`.
pub struct Simulation<P: Plant> {
    scenario: Scenario,
    agents: Vec<Agent>,
    plants: Vec<P>,
    sensors: Vec<Sensor>,
    monitor: SafetyMonitor,
    k: usize,
    steps: usize,
    broadcasts: Vec<Broadcast>,
    others: Vec<Broadcast>,
    real: Vec<Vec2>,
    record: StepRecord,
}

impl<P: Plant> Simulation<P> {
    /// Validates the scenario ([`Scenario::validate`]), builds its agents, and builds the plants
    /// with `make_plant(initial position)`.
    pub fn new(
        scenario: Scenario,
        make_plant: impl FnMut(Vec2) -> P,
    ) -> Result<Self, ScenarioError> {
        let plan = scenario.validate()?;
        Self::from_plan(scenario, plan, make_plant)
    }

    /// The same from a plan that [`Scenario::validate`] returned for this scenario (a front end
    /// that needs the plan, e.g. for the quadrotors' gains, validates once).
    pub fn from_plan(
        scenario: Scenario,
        plan: FleetPlan,
        make_plant: impl FnMut(Vec2) -> P,
    ) -> Result<Self, ScenarioError> {
        let (agents, planned) = (scenario.agents.len(), plan.initial.len());
        if agents != planned {
            return Err(ScenarioError::PlanMismatch { agents, planned });
        }
        let mut config = scenario.controller.agent.clone();
        config.mpc.input_change = plan.input_change;
        let mut agents = Vec::with_capacity(plan.initial.len());
        for (i, (&x0, d)) in plan.initial.iter().zip(&plan.designs).enumerate() {
            // the estimate and nominal start at the first measurement
            let y0 = plan.sensors[i].measure(x0, 0.0);
            let agent = Agent::new(i, d.clone(), config.clone(), scenario.workspace.clone(), y0)
                .map_err(|source| ScenarioError::Agent { agent: i, source })?;
            agents.push(agent);
        }
        // the first measurement is taken again in step 0 (same bias; noise redrawn)
        let plants = plan.initial.iter().copied().map(make_plant).collect();
        Ok(Self {
            agents,
            plants,
            sensors: plan.sensors,
            monitor: SafetyMonitor::default(),
            k: 0,
            steps: scenario.steps(),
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
        let ts = self.scenario.controller.ts();
        let t = self.k as f64 * ts;
        self.broadcasts.clear();
        self.broadcasts
            .extend(self.agents.iter().map(Agent::broadcast));
        self.record.t = t;
        self.record.agents.clear();
        for (i, agent) in self.agents.iter_mut().enumerate() {
            let real = self.plants[i].position();
            let measured = self.sensors[i].measure(real, t);
            self.others.clear();
            let others = self.broadcasts.iter().enumerate().filter(|&(j, _)| j != i);
            self.others.extend(others.map(|(_, b)| *b));
            let step = agent.step(measured, &self.others);
            self.record
                .agents
                .push(AgentRecord::new(i, real, measured, &step));
        }
        self.real.clear();
        self.real.extend(self.record.agents.iter().map(|a| a.real));
        self.monitor.observe(
            t,
            &self.real,
            self.agents.iter().map(Agent::cell),
            self.record.agents.iter().map(|a| a.outcome),
        );
        let altitudes = self.plants.iter().map(Plant::altitude_error);
        self.monitor.observe_altitudes(t, altitudes);
        if self.k < self.steps {
            let plants = self.plants.iter_mut().zip(&self.record.agents);
            for (i, (plant, a)) in plants.enumerate() {
                plant.advance(a.command, ts);
                // model (1): x(k+1) = x(k) + Ts v(k)
                let predicted = a.real + a.command * ts;
                self.monitor.observe_model(i, predicted, plant.position());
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
    pub fn plants(&self) -> &[P] {
        &self.plants
    }

    /// The scenario being run.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }
}
