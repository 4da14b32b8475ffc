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
mod certify_check;
mod error;
mod fault_check;
mod handed;
mod lossy;
mod monitor;
mod obstacle_check;
mod param;
mod plan;
mod record;
mod scenario;
mod sensor;
mod start;
mod validate;

pub use error::{
    CascadeProblem, Invalid, NotCertified, ScenarioError, INITIAL_HINT, NO_RANDOM_START,
};
pub use handed::PlanParts;
pub use lossy::{LossCounts, MAX_LOSSY_AGENTS};
pub use monitor::{FallbackCounts, SafetyMonitor, Violation, ViolationKind};
pub use param::{Allowed, Param, QuadrotorParam};
pub use plan::FleetPlan;
pub use record::{AgentRecord, StepRecord};
pub use scenario::{AgentSpec, ControllerParams, Guarantee, PlantModel, Scenario};
pub use sensor::{ErrorTrace, Fault, FaultKind, Sensor, TraceError, WorstCaseErrors};
pub use validate::{MAX_STEPS, MAX_WORKSPACE_VERTICES};

use crate::agent::{Agent, Broadcast, StepInput};
use crate::geometry::{ConvexPolygon, Vec2};
use crate::protocol::{FleetConstants, HeardCounts, Hearing, LeashBounds, LinkFaults};
use crate::voronoi::{closest_pair_distance, Neighbourhood, PointGrid};
use rayon::prelude::*;

/// The mean spacing of `n` agents in `workspace`: `sqrt(area / n)`, the side of the grid's
/// cells (about one agent per cell). A front end that steps one agent alone (a process of its
/// own) builds its grid with it, so that its cell is the in-process one to the bit.
pub fn mean_spacing(workspace: &ConvexPolygon, n: usize) -> f64 {
    (workspace.area() / n.max(1) as f64).sqrt()
}
use crate::plant::{Plant, Vehicle};

pub use crate::voronoi::PARALLEL_FROM;

/// A running simulation over plants of type `P`. The agents step in parallel (on rayon's
/// current thread pool; fleets under [`PARALLEL_FROM`] agents on the caller's thread), each from the broadcasts of its neighbourhood only
/// ([`Others::Near`](crate::agent::Others::Near)); every agent's step depends only on the broadcasts, so a run is
/// bit-identical for any number of threads.
pub struct Simulation<P: Plant> {
    scenario: Scenario,
    agents: Vec<Agent>,
    plants: Vec<P>,
    sensors: Vec<Sensor>,
    monitor: SafetyMonitor,
    k: usize,
    steps: usize,
    broadcasts: Vec<Broadcast>,
    centres: Vec<Vec2>,
    grid: PointGrid,
    real_grid: PointGrid,
    /// The grid's cell size: the fleet's mean spacing.
    spacing: f64,
    h_max: f64,
    real: Vec<Vec2>,
    record: StepRecord,
    /// The protocol over lossy links, if the run has faults.
    lossy: Option<lossy::Lossy>,
    /// Per agent, its hearing of the fleet (lossy runs).
    hearings: Vec<Option<Hearing>>,
    /// Per agent, what its hearing counted at the last step (lossy runs).
    heard_counts: Vec<(HeardCounts, bool)>,
}

impl Simulation<Vehicle> {
    /// The simulation of the vehicles the plan flies ([`FleetPlan::vehicle`]), agent `i`'s
    /// logging every `log_every(i)`-th 1 ms sample (0: none).
    pub fn flown(
        plan: FleetPlan,
        log_every: impl Fn(usize) -> usize,
    ) -> Result<Self, ScenarioError> {
        let vehicles = (0..plan.initial.len())
            .filter_map(|i| plan.vehicle(i, log_every(i)))
            .collect();
        Self::assemble(plan, vehicles)
    }
}

impl<P: Plant> Simulation<P> {
    /// Plans the scenario ([`Scenario::plan`]), builds its agents, and builds the plants with
    /// `make_plant(initial position)`.
    pub fn new(
        scenario: Scenario,
        make_plant: impl FnMut(Vec2) -> P,
    ) -> Result<Self, ScenarioError> {
        Self::from_plan(scenario.plan()?, make_plant)
    }

    /// The same from a plan (a front end that needs the plan, e.g. to say the guarantees
    /// before the run, plans once).
    pub fn from_plan(
        plan: FleetPlan,
        make_plant: impl FnMut(Vec2) -> P,
    ) -> Result<Self, ScenarioError> {
        let plants = plan.initial.iter().copied().map(make_plant).collect();
        Self::assemble(plan, plants)
    }

    /// The simulation of a plan with its plants, one per agent in order.
    fn assemble(plan: FleetPlan, plants: Vec<P>) -> Result<Self, ScenarioError> {
        let agents = (0..plan.initial.len())
            .map(|i| plan.agent(i))
            .collect::<Result<Vec<_>, _>>()?;
        let FleetPlan {
            scenario,
            sensors,
            h_max,
            ..
        } = plan;
        // the first measurement is taken again in step 0 (same bias; noise redrawn)
        let n = agents.len();
        let record = StepRecord {
            t: 0.0,
            agents: (0..n).map(AgentRecord::empty).collect(),
            coverage_cost: None,
        };
        Ok(Self {
            spacing: mean_spacing(&scenario.workspace, n),
            h_max,
            centres: Vec::with_capacity(n),
            grid: PointGrid::new(),
            real_grid: PointGrid::new(),
            agents,
            plants,
            sensors,
            monitor: SafetyMonitor::default(),
            k: 0,
            steps: scenario.steps(),
            broadcasts: Vec::with_capacity(n),
            real: Vec::with_capacity(n),
            record,
            lossy: None,
            hearings: vec![None; n],
            heard_counts: vec![(HeardCounts::default(), false); n],
            scenario,
        })
    }

    /// The same run over lossy links: every agent hears the others through the protocol every
    /// agent process runs ([`Hearing`]: grown stale broadcasts, the
    /// acknowledged-motion rule with `window`, kept cells), the links losing and delaying
    /// broadcasts as `faults` draws it per link and step ([`LossyLinks`](crate::protocol::LossyLinks):
    /// lockstep, or `realtime`). With the same faults and window a lockstep run of one process
    /// per agent hears the same. With `leash` every agent flies a leash of those bounds
    /// instead of braking ([`Agent::fly_leash`]). `None` for a fleet of more than
    /// [`MAX_LOSSY_AGENTS`] agents, or a leash whose bounds are not `0 < min <= max`.
    pub fn with_faults(
        mut self,
        faults: LinkFaults,
        realtime: bool,
        window: u64,
        leash: Option<LeashBounds>,
    ) -> Option<Self> {
        if self.agents.len() > MAX_LOSSY_AGENTS {
            return None;
        }
        if let Some(l) = leash {
            for a in &mut self.agents {
                a.fly_leash(l).then_some(())?;
            }
        }
        let fleet = FleetConstants {
            ts: self.scenario.controller.ts(),
            spacing: self.spacing,
            h_max: self.h_max,
            range: self.scenario.controller.comm_range,
            window,
            hold_steps: DEFAULT_HOLD_STEPS,
        };
        let (lossy, hearings) = lossy::Lossy::new(&self.agents, faults, realtime, fleet);
        self.lossy = Some(lossy);
        self.hearings = hearings.into_iter().map(Some).collect();
        Some(self)
    }

    /// What the protocol did so far, for a run over lossy links.
    pub fn loss_counts(&self) -> Option<LossCounts> {
        self.lossy.as_ref().map(lossy::Lossy::counts)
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
        self.step_with(Given::Sensors)
    }

    /// One control step with the agents' measurements `y(k)` given (one per agent, in fleet
    /// order) instead of drawn from their sensors: for closed-loop experiments with a user's
    /// own estimator or sensor model. `None` where the slice's length is not the fleet's.
    pub fn step_measured(&mut self, measured: &[Vec2]) -> Option<&StepRecord> {
        (measured.len() == self.agents.len()).then(|| self.step_with(Given::All(measured)))
    }

    /// One control step in which some vehicles' poses did not arrive (`None`): those agents
    /// step without a measurement and brake to hold ([`StepInput::measured`](crate::agent::StepInput::measured)), the others
    /// use the measurement given. What an agent over ROS 2 does when its vehicle falls silent;
    /// a missing measurement is recorded as NaN. `None` where the slice's length is not the
    /// fleet's.
    pub fn step_poses(&mut self, poses: &[Option<Vec2>]) -> Option<&StepRecord> {
        (poses.len() == self.agents.len()).then(|| self.step_with(Given::Some(poses)))
    }

    fn step_with(&mut self, given: Given<'_>) -> &StepRecord {
        let ts = self.scenario.controller.ts();
        let t = self.k as f64 * ts;
        self.broadcasts.clear();
        self.broadcasts
            .extend(self.agents.iter().map(Agent::broadcast));
        self.record.t = t;
        // over lossy links every agent has its own view of the fleet; without, every agent's
        // neighbourhood comes from one grid
        if let Some(lossy) = self.lossy.as_mut() {
            lossy.send(&self.agents, &self.hearings, self.k as u64, self.h_max);
        } else {
            self.centres.clear();
            self.centres
                .extend(self.broadcasts.iter().map(|b| b.center()));
            self.grid.rebuild(&self.centres, self.spacing);
        }
        let k = self.k as u64;
        let views = self.lossy.as_ref().map(|l| l.links.views());
        let hood = Neighbourhood {
            rects: &self.broadcasts,
            grid: &self.grid,
            h_max: self.h_max,
            range: self.scenario.controller.comm_range,
        };
        let sensors = &self.sensors;
        let step_agent = |(i, ((agent, plant), (rec, (hearing, counts)))): StepItem<'_, P>| {
            let real = plant.position();
            let measured = match given {
                Given::Sensors => Some(sensors[i].measure(real, t)),
                Given::All(y) => Some(y[i]),
                Given::Some(y) => y[i],
            };
            let step = match (hearing.as_mut(), views) {
                (Some(hearing), Some(views)) => {
                    let (step, c) = hearing.step(agent, &views[i], k, measured);
                    *counts = (c, step.kept);
                    step
                }
                _ => agent.step(StepInput::near(measured, i, &hood)),
            };
            rec.update(real, measured.unwrap_or(Vec2::repeat(f64::NAN)), &step);
        };

        // a small fleet steps on this thread: waking the pool costs more than it saves, and
        // leaves the other cores to the outputs' writer (the same result either way)
        if self.agents.len() < PARALLEL_FROM {
            (self.agents.iter_mut())
                .zip(self.plants.iter())
                .zip(
                    self.record
                        .agents
                        .iter_mut()
                        .zip(self.hearings.iter_mut().zip(self.heard_counts.iter_mut())),
                )
                .enumerate()
                .for_each(step_agent);
        } else {
            (self.agents.par_iter_mut())
                .zip(self.plants.par_iter())
                .zip(
                    self.record.agents.par_iter_mut().zip(
                        self.hearings
                            .par_iter_mut()
                            .zip(self.heard_counts.par_iter_mut()),
                    ),
                )
                .enumerate()
                .for_each(step_agent);
        }
        if let Some(lossy) = self.lossy.as_mut() {
            for &(c, kept) in &self.heard_counts {
                lossy.count(c, kept);
            }
        }
        self.real.clear();
        self.real.extend(self.record.agents.iter().map(|a| a.real));
        let pair = closest_pair_distance(&self.real, &mut self.real_grid, self.spacing);
        self.record.coverage_cost = self.scenario.coverage_cost(t, &self.real);
        let altitudes = self.plants.iter().map(Plant::altitude_error);
        self.monitor
            .observe_step(&self.record, |_| true, pair, altitudes);
        if self.k < self.steps {
            let advance = |(plant, a): (&mut P, &AgentRecord)| plant.advance(a.command, ts);
            if self.agents.len() < PARALLEL_FROM {
                (self.plants.iter_mut())
                    .zip(self.record.agents.iter())
                    .for_each(advance);
            } else {
                (self.plants.par_iter_mut())
                    .zip(self.record.agents.par_iter())
                    .for_each(advance);
            }
            for (i, (plant, a)) in self.plants.iter().zip(&self.record.agents).enumerate() {
                // model (1): x(k+1) = x(k) + Ts v(k)
                let predicted = a.real + a.command * ts;
                self.monitor.observe_model(i, predicted, plant.position());
            }
        }
        self.k += 1;
        &self.record
    }

    /// The record of the last step run (empty before the first).
    pub fn last_record(&self) -> &StepRecord {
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

    /// The plants, to take what they log (a vehicle's autopilot may also be driven here: the
    /// next step measures wherever a plant is).
    pub fn plants_mut(&mut self) -> &mut [P] {
        &mut self.plants
    }

    /// The scenario being run.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }
}

/// One agent's part of a step: its agent, plant, record, and over lossy links its hearing and
/// the counts of its step.
type StepItem<'a, P> = (
    usize,
    (
        (&'a mut Agent, &'a P),
        (
            &'a mut AgentRecord,
            (&'a mut Option<Hearing>, &'a mut (HeardCounts, bool)),
        ),
    ),
);

/// Periods after a dead agent's last broadcast until its vehicle holds position (in process no
/// agent dies; an agent process takes `--hold-steps`).
pub const DEFAULT_HOLD_STEPS: u64 = 2;

/// Where a step's measurements come from.
#[derive(Clone, Copy)]
enum Given<'a> {
    /// The agents' sensors.
    Sensors,
    /// One per agent, given.
    All(&'a [Vec2]),
    /// One per agent, given, or missing.
    Some(&'a [Option<Vec2>]),
}
