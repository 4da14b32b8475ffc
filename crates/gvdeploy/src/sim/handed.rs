//! A plan handed to another process: what [`Scenario::plan`] computes at a cost — every
//! agent's tube design (the LMIs of (15)–(17), the RPI sets of (13), (14)), the quadrotors'
//! inner loops and certificates, the start drawn — as a value (serde, feature `serde`), so that
//! a fleet run in several processes plans once and every process flies the same plan to the bit.

use super::error::ScenarioError;
use super::plan::{FleetPlan, Planned};
use super::scenario::{Guarantee, Scenario};
use crate::design::TubeDesign;
use crate::geometry::Vec2;
use crate::plant::{InnerLoopGains, QuadrotorCertificate};
use std::sync::Arc;

/// The computed parts of a [`FleetPlan`]; with the scenario it was planned for,
/// [`Scenario::with_plan`] puts the plan back together without computing them again.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PlanParts {
    /// The distinct designs, in the order of the first agent that uses each.
    designs: Vec<TubeDesign>,
    /// Each agent's design, an index into `designs`.
    design_of: Vec<usize>,
    /// The distinct certificates (a certified quadrotor fleet's).
    certificates: Vec<QuadrotorCertificate>,
    /// Each agent's certificate, an index into `certificates`.
    certificate_of: Vec<Option<usize>>,
    inner_loops: Option<InnerLoopGains>,
    input_change: Option<f64>,
    initial: Vec<Vec2>,
}

/// The distinct values of `items` (by pointer) and each item's index among them.
fn distinct<T: Clone>(items: &[Option<&Arc<T>>]) -> (Vec<T>, Vec<Option<usize>>) {
    let mut seen: Vec<&Arc<T>> = Vec::new();
    let index = (items.iter())
        .map(|item| {
            let item = (*item)?;
            Some(match seen.iter().position(|s| Arc::ptr_eq(s, item)) {
                Some(k) => k,
                None => {
                    seen.push(item);
                    seen.len() - 1
                }
            })
        })
        .collect();
    (seen.into_iter().map(|a| (**a).clone()).collect(), index)
}

impl FleetPlan {
    /// The plan's computed parts, to hand to a process that flies it.
    pub fn parts(&self) -> PlanParts {
        let designs: Vec<_> = self.designs.iter().map(Some).collect();
        let (designs, design_of) = distinct(&designs);
        let certificates: Vec<_> = self.certificates.iter().map(Option::as_ref).collect();
        let (certificates, certificate_of) = distinct(&certificates);
        PlanParts {
            designs,
            design_of: design_of.into_iter().flatten().collect(),
            certificates,
            certificate_of,
            inner_loops: self.inner_loops.clone(),
            input_change: self.input_change,
            initial: self.initial.clone(),
        }
    }
}

impl Scenario {
    /// The plan of this scenario from its computed parts (a plan handed by the process that
    /// planned it): the parameters' ranges are checked again and the cheap parts (sensors,
    /// obstacles, guarantee levels) rebuilt, nothing designed, certified or searched; the result
    /// equals [`plan`](Self::plan)'s. Parts that do not fit the scenario — another fleet size,
    /// a design for another rectangle, workspace or controller — are
    /// [`ScenarioError::HandedPlan`].
    pub fn with_plan(self, parts: PlanParts) -> Result<FleetPlan, ScenarioError> {
        self.check_parameters()?;
        let designs = self.handed_designs(&parts)?;
        let h_max = self.check_range()?;
        let certificates = self.handed_certificates(&parts)?;
        let inner_loops = parts.inner_loops;
        if inner_loops.is_some() != self.plant.quadrotor().is_some() {
            return Err(ScenarioError::HandedPlan { agent: 0 });
        }
        let sensors = self.sensors(&designs, inner_loops.as_ref());
        let obstacles = self.check_obstacles(&designs)?;
        Ok(self.into_plan(Planned {
            designs,
            sensors,
            initial: parts.initial,
            h_max,
            inner_loops,
            input_change: parts.input_change,
            certificates,
            obstacles,
        }))
    }

    /// Each agent's handed certificate: one for every agent of a certified quadrotor fleet, none
    /// otherwise.
    fn handed_certificates(
        &self,
        parts: &PlanParts,
    ) -> Result<Vec<Option<Arc<QuadrotorCertificate>>>, ScenarioError> {
        let certified =
            self.plant.quadrotor().is_some() && self.controller.guarantee == Guarantee::Rectangle;
        let shared: Vec<_> = parts.certificates.iter().cloned().map(Arc::new).collect();
        (parts.certificate_of.iter().enumerate())
            .map(|(agent, k)| match (k, certified) {
                (None, false) => Ok(None),
                (Some(k), true) => {
                    (shared.get(*k).cloned().map(Some)).ok_or(ScenarioError::HandedPlan { agent })
                }
                _ => Err(ScenarioError::HandedPlan { agent }),
            })
            .collect()
    }

    /// Each agent's handed design, checked to be for its rectangle and this scenario's
    /// workspace and controller, shared as [`plan`](Self::plan) shares them.
    fn handed_designs(&self, parts: &PlanParts) -> Result<Vec<Arc<TubeDesign>>, ScenarioError> {
        let n = self.agents.len();
        let sizes = [
            parts.design_of.len(),
            parts.certificate_of.len(),
            parts.initial.len(),
        ];
        if sizes.iter().any(|&s| s != n) {
            return Err(ScenarioError::HandedPlan {
                agent: n.min(sizes[0]),
            });
        }
        let shared: Vec<Arc<TubeDesign>> = parts.designs.iter().cloned().map(Arc::new).collect();
        (self.agents.iter().zip(&parts.design_of).enumerate())
            .map(|(agent, (a, &k))| {
                let d = shared.get(k).ok_or(ScenarioError::HandedPlan { agent })?;
                let params = (self.controller).design_params(a.half_extent, &self.workspace);
                match *d.params() == params {
                    true => Ok(d.clone()),
                    false => Err(ScenarioError::HandedPlan { agent }),
                }
            })
            .collect()
    }
}
