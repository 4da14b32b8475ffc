//! The faults' rules ([`Scenario::plan`]): each within its agent's rectangle unless declared
//! beyond it, their sum too, and the sensors that carry them — with each agent's worst-case
//! errors computed for its own loop where a fault asks for them.

use super::error::{Invalid, ScenarioError};
use super::param::{Allowed, Param};
use super::scenario::{PlantModel, Scenario};
use super::sensor::{FaultKind, Sensor, WorstCaseErrors};
use super::validate::{number, vector};
use crate::design::TubeDesign;
use crate::geometry::Vec2;
use crate::plant::{worst_case_errors, worst_case_errors_point_mass, InnerLoopGains};
use std::sync::Arc;

impl Scenario {
    pub(super) fn check_faults(&self) -> Result<(), ScenarioError> {
        let count = self.agents.len();
        for (fault, f) in self.faults.iter().enumerate() {
            if f.agent >= count {
                let reason = Invalid::NotAnAgent {
                    agent: f.agent,
                    count,
                };
                return Err(ScenarioError::invalid(Param::FaultAgent { fault }, reason));
            }
            number(Param::FaultStart { fault }, f.start, Allowed::NonNegative)?;
            let r0 = self.agents[f.agent].half_extent;
            let within = |param: Param, v: Vec2| -> Result<(), ScenarioError> {
                let inside = v.x.abs() <= r0.x + 1e-12 && v.y.abs() <= r0.y + 1e-12;
                if inside || f.beyond_rectangle {
                    return Ok(());
                }
                let reason = Invalid::ExceedsRectangle {
                    value: [v.x, v.y],
                    agent: f.agent,
                    bound: [r0.x, r0.y],
                };
                Err(ScenarioError::invalid(param, reason))
            };
            match &f.kind {
                FaultKind::ConstantBias(b) => {
                    let param = Param::FaultBias { fault };
                    vector(param, *b, Allowed::FiniteEntries)?;
                    within(param, *b)?;
                }
                FaultKind::Trace(trace) => within(Param::FaultKind { fault }, trace.bound())?,
                FaultKind::WorstCase => {}
                &FaultKind::Drift { rate, limit } => {
                    vector(Param::FaultRate { fault }, rate, Allowed::FiniteEntries)?;
                    let param = Param::FaultLimit { fault };
                    vector(param, limit, Allowed::NonNegativeEntries)?;
                    within(param, limit)?;
                }
                &FaultKind::UniformNoise { half_extent } => {
                    let param = Param::FaultNoise { fault };
                    vector(param, half_extent, Allowed::NonNegativeEntries)?;
                    within(param, half_extent)?;
                }
            }
        }
        self.check_stacked_faults()
    }

    /// What must lie in `R0` is the sum of an agent's faults (they never end, so after the last
    /// start all are concurrent), unless one of them is declared beyond it.
    fn check_stacked_faults(&self) -> Result<(), ScenarioError> {
        for (agent, a) in self.agents.iter().enumerate() {
            let mine = || {
                self.faults
                    .iter()
                    .enumerate()
                    .filter(move |(_, f)| f.agent == agent)
            };
            if mine().any(|(_, f)| f.beyond_rectangle) {
                continue;
            }
            let r0 = a.half_extent;
            let mut sum = Vec2::zeros();
            for (fault, f) in mine() {
                sum += f.kind.bound(r0);
                let within = |s: f64, r: f64| s <= r * (1.0 + 1e-12) + 1e-12;
                if !(within(sum.x, r0.x) && within(sum.y, r0.y)) {
                    let reason = Invalid::StackedFaultsExceedRectangle {
                        value: [sum.x, sum.y],
                        agent,
                        bound: [r0.x, r0.y],
                    };
                    return Err(ScenarioError::invalid(Param::FaultKind { fault }, reason));
                }
            }
        }
        Ok(())
    }

    /// The agents' sensors, with their faults and noise seeds, and each agent's worst-case
    /// errors where one of its faults asks for them (computed for its own loop and rectangle).
    pub(super) fn sensors(
        &self,
        designs: &[Arc<TubeDesign>],
        inner_loops: Option<&InnerLoopGains>,
    ) -> Vec<Sensor> {
        (0..self.agents.len())
            .map(|i| {
                let faults: Vec<_> = self
                    .faults
                    .iter()
                    .filter(|f| f.agent == i)
                    .cloned()
                    .collect();
                let wants = faults.iter().any(|f| f.kind == FaultKind::WorstCase);
                let sensor = Sensor::new(faults, self.seed ^ (0xA5A5_0000 + i as u64));
                if !wants {
                    return sensor;
                }
                let d = &designs[i];
                let (ts, k, l) = (d.params().settings.ts, &d.k(), &d.params().settings.l);
                let a = [d.params().half_extent.x, d.params().half_extent.y];
                let blocks = match (&self.plant, inner_loops) {
                    (PlantModel::Quadrotor(q), Some(g)) => worst_case_errors(q, g, ts, k, l, a),
                    _ => worst_case_errors_point_mass(ts, k, l, a),
                };
                sensor.with_worst_case(Arc::new(WorstCaseErrors { ts, blocks }))
            })
            .collect()
    }
}
