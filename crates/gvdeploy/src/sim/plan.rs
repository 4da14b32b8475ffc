//! [`FleetPlan`]: what [`Scenario::plan`](super::Scenario::plan) returns and a
//! [`Simulation`](super::Simulation) runs.

use super::scenario::Guarantee;
use super::sensor::Sensor;
use crate::design::TubeDesign;
use crate::geometry::Vec2;
use crate::plant::Vehicle;
use crate::plant::{InnerLoopGains, PointMass, Quadrotor, QuadrotorCertificate, QuadrotorParams};
use std::sync::Arc;

/// A validated scenario's plan: every agent's tube, its sensor and its initial position, and the
/// quadrotors' inner-loop gains where the plant is a quadrotor.
#[derive(Debug, Clone)]
pub struct FleetPlan {
    /// The scenario planned.
    pub(super) scenario: super::Scenario,
    pub(super) designs: Vec<Arc<TubeDesign>>,
    pub(super) sensors: Vec<Sensor>,
    pub(super) initial: Vec<Vec2>,
    /// The fleet-wide bound on half-diagonals (declared, or the largest).
    pub(super) h_max: f64,
    pub(super) inner_loops: Option<InnerLoopGains>,
    /// The quadrotors' parameters, for a quadrotor scenario.
    pub(super) quadrotor: Option<QuadrotorParams>,
    pub(super) input_change: Option<f64>,
    pub(super) beyond_guarantees: Vec<usize>,
    pub(super) guarantees: Vec<Guarantee>,
    /// Whether the MPC plans whole braking sequences ([`MpcConfig::braking`](crate::mpc::MpcConfig::braking)).
    pub(super) braking: bool,
    pub(super) certificates: Vec<Option<Arc<QuadrotorCertificate>>>,
    /// The obstacles every agent's cells keep out, if there are any.
    pub(super) obstacles: Option<Arc<crate::voronoi::Obstacles>>,
}

/// What planning computes, before the plan is put together ([`Scenario::into_plan`]).
pub(super) struct Planned {
    pub designs: Vec<Arc<TubeDesign>>,
    pub sensors: Vec<Sensor>,
    pub initial: Vec<Vec2>,
    pub h_max: f64,
    pub inner_loops: Option<InnerLoopGains>,
    pub input_change: Option<f64>,
    pub certificates: Vec<Option<Arc<QuadrotorCertificate>>>,
    pub obstacles: Option<Arc<crate::voronoi::Obstacles>>,
}

impl super::Scenario {
    /// The plan of this scenario from what was computed (planned here, or handed): the parts
    /// that follow from the scenario alone (the quadrotor's parameters, the faults beyond the
    /// guarantees, each agent's guarantee level, whether the MPC plans braking sequences).
    pub(super) fn into_plan(self, p: Planned) -> FleetPlan {
        FleetPlan {
            obstacles: p.obstacles,
            designs: p.designs,
            sensors: p.sensors,
            initial: p.initial,
            h_max: p.h_max,
            inner_loops: p.inner_loops,
            quadrotor: self.plant.quadrotor().cloned(),
            input_change: p.input_change,
            beyond_guarantees: (self.faults.iter().enumerate())
                .filter_map(|(i, f)| f.beyond_rectangle.then_some(i))
                .collect(),
            guarantees: self.guarantees(),
            braking: self.controller.guarantee == Guarantee::Rectangle && p.input_change.is_some(),
            certificates: p.certificates,
            scenario: self,
        }
    }
}

impl FleetPlan {
    /// The scenario this is the plan of.
    pub fn scenario(&self) -> &super::Scenario {
        &self.scenario
    }

    /// What agent `i`'s guarantee is proved against: [`Guarantee::Rectangle`] when every error
    /// sequence in its rectangle is covered for the plant flown (model (1) always, a quadrotor
    /// with its certificate) and none of its faults is declared beyond it.
    pub fn guarantee(&self, i: usize) -> Option<Guarantee> {
        self.guarantees.get(i).copied()
    }

    /// Agent `i`'s quadrotor certificate, where it has one.
    pub fn certificate(&self, i: usize) -> Option<&QuadrotorCertificate> {
        self.certificates.get(i).and_then(|c| c.as_deref())
    }

    /// Every agent's tube design; agents with equal rectangles share one.
    pub fn designs(&self) -> &[Arc<TubeDesign>] {
        &self.designs
    }

    /// The distinct designs, in the order of the first agent that uses each.
    pub fn distinct_designs(&self) -> Vec<&Arc<TubeDesign>> {
        let mut out: Vec<&Arc<TubeDesign>> = Vec::new();
        for d in &self.designs {
            if !out.iter().any(|e| Arc::ptr_eq(e, d)) {
                out.push(d);
            }
        }
        out
    }

    /// Agent `i` of `scenario` (the scenario this plan was validated for), as the simulation
    /// builds it: its design, the validated input-change limit, the estimate and nominal at its
    /// first measurement. A front end that runs one agent per process builds it the same way.
    pub fn agent(&self, i: usize) -> Result<crate::agent::Agent, super::ScenarioError> {
        let scenario = &self.scenario;
        let (Some(&x0), Some(design), Some(sensor)) = (
            self.initial.get(i),
            self.designs.get(i),
            self.sensors.get(i),
        ) else {
            let (agents, planned) = (i, self.initial.len());
            return Err(super::ScenarioError::PlanMismatch { agents, planned });
        };
        let mut config = scenario.controller.agent.clone();
        config.mpc.input_change = self.input_change;
        config.mpc.braking = self.braking;
        // the estimate and nominal start at the first measurement
        let y0 = sensor.measure(x0, 0.0);
        let workspace = scenario.workspace.clone();
        let agent = crate::agent::Agent::new(i, design.clone(), config, workspace, y0)
            .map_err(|source| super::ScenarioError::Agent { agent: i, source })?;
        Ok(match &self.obstacles {
            Some(o) => agent.with_obstacles(o.clone()),
            None => agent,
        })
    }

    /// The acknowledged-motion rule's window (`docs/protocol.md`, "Choosing the window"): `given`,
    /// else 1 where the plant's tube is proved for every input sequence, braking ones included
    /// (model (1), a certified quadrotor fleet: a silent neighbour then grows least), else 2 (a
    /// declared plant's tube is not proved for a brake and go again, which the window 1 makes
    /// far more frequent). Every agent of a fleet resolves the same from the same scenario.
    pub fn ack_window(&self, given: Option<u64>) -> u64 {
        given.unwrap_or(if self.scenario.every_input_proved() {
            1
        } else {
            2
        })
    }

    /// The leash every agent flies under loss (`docs/protocol.md`, "The leash"): the default,
    /// or with the longest half-size `max` ([`LeashBounds::for_fleet`](crate::protocol::LeashBounds::for_fleet)), from the room the
    /// fleet's cells leave a nominal: half the mean spacing less the largest half-diagonal and
    /// the largest half-extent of a tube.
    pub fn leash(&self, max: Option<f64>) -> crate::protocol::LeashBounds {
        let s = &self.scenario;
        let tube = (self.designs.iter())
            .filter_map(|d| d.tube().bounding_box())
            .fold(0.0_f64, |m, (lo, hi)| m.max(((hi - lo) * 0.5).amax()));
        let spacing = super::mean_spacing(&s.workspace, self.initial.len());
        let room = spacing / 2.0 - self.h_max - tube;
        let (ts, rate) = (s.controller.ts(), s.controller.agent.objective_rate);
        crate::protocol::LeashBounds::for_fleet(ts, rate, room, max)
    }

    /// The obstacles the agents' cells keep out, if there are any.
    pub fn obstacles(&self) -> Option<&crate::voronoi::Obstacles> {
        self.obstacles.as_deref()
    }

    /// The fleet-wide bound on half-diagonals the cells use (declared, or the largest).
    pub fn h_max(&self) -> f64 {
        self.h_max
    }

    /// The agents' initial real positions (given or drawn), feasible for (19).
    pub fn initial_positions(&self) -> &[Vec2] {
        &self.initial
    }

    /// The agents' sensors, with their faults and noise seeds.
    pub fn sensors(&self) -> &[Sensor] {
        &self.sensors
    }

    /// The faults (indices) declared beyond their agents' rectangles: where the run leaves the
    /// guarantees on purpose. Empty for a scenario the guarantees cover.
    pub fn beyond_guarantees(&self) -> &[usize] {
        &self.beyond_guarantees
    }

    /// The quadrotors' inner-loop gains, for a quadrotor scenario.
    pub fn inner_loops(&self) -> Option<&InnerLoopGains> {
        self.inner_loops.as_ref()
    }

    /// Agent `i`'s vehicle at its initial position, the plant the scenario flies: model (1), or
    /// the quadrotor with the plan's inner-loop gains, logging every `log_every`-th 1 ms sample
    /// (0: no log). `None` for an index beyond the fleet.
    pub fn vehicle(&self, i: usize, log_every: usize) -> Option<Vehicle> {
        let at = *self.initial.get(i)?;
        Some(match (&self.quadrotor, &self.inner_loops) {
            (Some(params), Some(gains)) => Vehicle::Quadrotor(Box::new(
                Quadrotor::with_gains(params.clone(), gains.clone(), at).log_every(log_every),
            )),
            _ => Vehicle::PointMass(PointMass::new(at)),
        })
    }

    /// The limit on the change of `v̄` per period that the agents' MPCs apply: the scenario's
    /// [`MpcConfig::input_change`](crate::mpc::MpcConfig::input_change), or for a quadrotor
    /// without one, [`CascadeReport::input_change_limit`](crate::plant::CascadeReport).
    pub fn input_change(&self) -> Option<f64> {
        self.input_change
    }
}
