//! The record of a control step: every agent's positions, cell, plan and command, as the
//! outputs, the monitor and the front ends read it.

use crate::agent::{AgentStep, StepOutcome};
use crate::geometry::Vec2;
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
    /// With the centroid objective, the projected centroid its objective moved towards.
    pub centroid: Option<Vec2>,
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
    /// The point its objective moved towards: the projected centroid, else the Chebyshev centre.
    pub fn target(&self) -> Option<Vec2> {
        self.centroid.or(self.chebyshev)
    }

    /// A record to be filled by [`update`](Self::update).
    pub(super) fn empty(id: usize) -> Self {
        let z = Vec2::zeros();
        Self {
            id,
            real: z,
            measured: z,
            estimate: z,
            nominal: z,
            objective: z,
            chebyshev: None,
            chebyshev_radius: 0.0,
            centroid: None,
            cell: Vec::new(),
            plan: Vec::new(),
            command: z,
            outcome: StepOutcome::Optimal,
            qp_status: QpStatus::Optimal,
            cell_margin: 0.0,
        }
    }

    /// The record of agent `id`'s step, from its real position `x(k)` and measurement `y(k)`
    /// (for a front end that steps one agent alone, as a process of its own).
    pub fn from_step(id: usize, real: Vec2, measured: Vec2, step: &AgentStep<'_>) -> Self {
        let mut r = Self::empty(id);
        r.update(real, measured, step);
        r
    }

    /// Overwrites the record with a step, reusing its buffers.
    pub(super) fn update(&mut self, real: Vec2, measured: Vec2, step: &AgentStep<'_>) {
        self.real = real;
        self.measured = measured;
        self.estimate = step.estimate;
        self.nominal = step.nominal;
        self.objective = step.objective;
        self.chebyshev = step.chebyshev.map(|b| b.center);
        self.chebyshev_radius = step.chebyshev.map_or(0.0, |b| b.radius);
        self.centroid = step.centroid;
        self.cell.clear();
        self.cell.extend_from_slice(step.cell.vertices());
        self.plan.clear();
        self.plan.extend_from_slice(step.plan);
        self.command = step.command;
        self.outcome = step.outcome;
        self.qp_status = step.qp.status;
        self.cell_margin = step.cell.margin(real);
    }
}

/// The fleet at one control step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StepRecord {
    /// Time `k Ts` (s).
    pub t: f64,
    /// Every agent, in fleet order.
    pub agents: Vec<AgentRecord>,
    /// The locational cost `H` of the real positions at `t`, when the scenario declares a
    /// density ([`locational_cost`](crate::voronoi::locational_cost)).
    pub coverage_cost: Option<f64>,
}
