//! One decentralised agent (Sections III and V): it sees nothing but its own measurement `y(k)`
//! and the broadcasts of the others (their nominal positions and rectangles), and returns its
//! velocity command (11).
//!
//! Each step: the GV cell from the broadcasts, its Chebyshev centre (20), the objective point
//! moved towards it at a bounded rate, the tightened sets and terminal set (21), the MPC (19),
//! then the control law (11), the observer (12) and the nominal update.
//!
//! ```
//! use gvdeploy::agent::{Agent, AgentConfig};
//! use gvdeploy::design::TubeDesign;
//! use gvdeploy::geometry::{ConvexPolygon, Vec2};
//! use gvdeploy::voronoi::UncertainRect;
//! use std::sync::Arc;
//!
//! let w = ConvexPolygon::centered_box(Vec2::zeros(), Vec2::new(5.0, 5.0));
//! let design = Arc::new(TubeDesign::paper().unwrap());
//! let mut agent = Agent::new(0, design, AgentConfig::paper(), w, Vec2::new(-2.0, -2.0)).unwrap();
//! // one neighbour broadcast its nominal position and rectangle
//! let others = [UncertainRect::new(Vec2::new(2.0, 2.0), Vec2::new(0.2, 0.2)).unwrap()];
//! let v = agent.step(Vec2::new(-2.0, -2.0), &others);
//! assert!(v.x.is_finite() && v.y.is_finite());
//! assert!(agent.cell().contains(Vec2::new(-2.0, -2.0)));
//! ```

use crate::chebyshev::{ChebyshevBall, ChebyshevSolver};
use crate::design::{SetsScratch, TightenedSets, TubeDesign};
use crate::geometry::{ConvexPolygon, Vec2};
use crate::mpc::{MpcConfig, TubeMpc};
use crate::qp::QpStatus;
use crate::voronoi::{CellApproximation, CellBuilder, UncertainRect};
use crate::Error;
use std::sync::Arc;

/// What an agent tells the others every step: its nominal position and its rectangle.
pub type Broadcast = UncertainRect;

/// How the agent's step ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepOutcome {
    /// The MPC was solved; its first input was applied.
    Optimal,
    /// The MPC had no solution (or the solver failed): the safe fallback was applied.
    Fallback(Fallback),
}

/// The safe fallbacks, in the order they are tried.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fallback {
    /// The next input of the previous plan, still admissible in the current sets.
    PlanTail,
    /// Nominal input zero: the nominal position is held (it is still in `X`).
    Hold,
    /// The nominal position is outside `X` (the cell moved away from it): it is driven towards
    /// the cell's Chebyshev centre at the largest admissible speed, to regain `X`.
    Recover,
}

/// The agent's tuning beyond the tube design.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentConfig {
    /// The MPC's tuning.
    pub mpc: MpcConfig,
    /// Largest speed of the objective point per axis (m/s) (0.2 in the paper).
    pub objective_rate: f64,
    /// Chord approximation of the cells.
    pub approximation: CellApproximation,
}

impl AgentConfig {
    /// The paper's.
    pub fn paper() -> Self {
        Self {
            mpc: MpcConfig::paper(),
            objective_rate: 0.2,
            approximation: CellApproximation::PaperChords,
        }
    }
}

/// One agent's state and its reusable buffers.
#[derive(Debug, Clone)]
pub struct Agent {
    id: usize,
    design: Arc<TubeDesign>,
    config: AgentConfig,
    mpc: TubeMpc,
    workspace: ConvexPolygon,
    /// Estimate `x̂(k)`.
    x_hat: Vec2,
    /// Nominal `x̄(k)`.
    x_bar: Vec2,
    /// Objective point `x_obj(k)`.
    x_obj: Vec2,
    plan: Vec<Vec2>,
    cell_builder: CellBuilder,
    chebyshev_solver: ChebyshevSolver,
    cell: ConvexPolygon,
    sets: TightenedSets,
    sets_scratch: SetsScratch,
    ball: Option<ChebyshevBall>,
    command: Vec2,
    outcome: StepOutcome,
    fallbacks: usize,
}

impl Agent {
    /// An agent whose first measurement is `y0`: the estimate and the nominal start there, and so
    /// does the objective point.
    pub fn new(
        id: usize,
        design: Arc<TubeDesign>,
        config: AgentConfig,
        workspace: ConvexPolygon,
        y0: Vec2,
    ) -> Result<Self, Error> {
        if !(config.objective_rate.is_finite() && config.objective_rate >= 0.0) {
            return Err(Error::OutOfRange {
                what: "objective_rate".into(),
                value: config.objective_rate,
                allowed: "a finite number >= 0".into(),
            });
        }
        let mpc = TubeMpc::new(&design, &config.mpc)?;
        Ok(Self {
            id,
            design,
            mpc,
            workspace,
            x_hat: y0,
            x_bar: y0,
            x_obj: y0,
            plan: Vec::new(),
            cell_builder: CellBuilder::new(),
            chebyshev_solver: ChebyshevSolver::default(),
            cell: ConvexPolygon::empty(),
            sets: TightenedSets::default(),
            sets_scratch: SetsScratch::default(),
            ball: None,
            command: Vec2::zeros(),
            outcome: StepOutcome::Optimal,
            fallbacks: 0,
            config,
        })
    }

    /// The agent's index in the fleet.
    pub fn id(&self) -> usize {
        self.id
    }

    /// What it broadcasts now: `{x̄(k)} ⊕ R0`.
    pub fn broadcast(&self) -> Broadcast {
        UncertainRect {
            center: self.x_bar,
            half_extent: self.design.params.half_extent,
        }
    }

    /// One control step: measurement `y(k)` and the others' broadcasts in, command `v(k)` out.
    pub fn step(&mut self, y: Vec2, others: &[Broadcast]) -> Vec2 {
        let own = self.broadcast();
        self.cell_builder.cell_into(
            &self.workspace,
            &own,
            others,
            self.config.approximation,
            &mut self.cell,
        );
        self.ball = self.chebyshev_solver.solve(&self.cell);
        if let Some(ball) = self.ball {
            // the objective moves towards the centre by at most rate·Ts per axis
            let max = self.config.objective_rate * self.design.params.ts;
            let d = ball.center - self.x_obj;
            self.x_obj += Vec2::new(d.x.clamp(-max, max), d.y.clamp(-max, max));
        }
        let mut sets = std::mem::take(&mut self.sets);
        self.design.tightened_sets_into(
            &self.cell,
            self.x_obj,
            self.config.mpc.terminal_lambda,
            &mut sets,
            &mut self.sets_scratch,
        );
        let mut plan = std::mem::take(&mut self.plan);
        let status = self
            .mpc
            .solve(self.x_bar, self.x_obj, &sets.x, &sets.terminal, &mut plan);
        let v_bar = if status == QpStatus::Optimal {
            self.outcome = StepOutcome::Optimal;
            plan[0]
        } else {
            self.fallbacks += 1;
            self.fallback(&mut plan, &sets.x)
        };
        self.plan = plan;
        self.sets = sets;
        // (11) v = v̄ + K (x̂ − x̄); never a non-finite command
        let mut v = v_bar + self.design.k * (self.x_hat - self.x_bar);
        if !(v.x.is_finite() && v.y.is_finite()) {
            v = Vec2::zeros();
        }
        self.command = v;
        let ts = self.design.params.ts;
        // (12) observer, and the nominal system driven by v̄
        self.x_hat = self.x_hat + v * ts + self.design.params.l * (y - self.x_hat);
        self.x_bar += v_bar * ts;
        v
    }

    /// The tail of the previous plan when its next input keeps the nominal state in `X` and is
    /// admissible; otherwise holding the nominal position if it is in `X`; otherwise moving it
    /// towards the Chebyshev centre. Leaves the plan it applies in `plan`.
    fn fallback(&mut self, plan: &mut Vec<Vec2>, x_set: &ConvexPolygon) -> Vec2 {
        if plan.len() >= 2 {
            let v = plan[1];
            let next = self.x_bar + v * self.design.params.ts;
            let admissible = self.mpc.input_set().iter().all(|h| h.value(v) <= 1e-12);
            if admissible && x_set.margin(next) >= 0.0 {
                plan.remove(0);
                plan.push(Vec2::zeros());
                self.outcome = StepOutcome::Fallback(Fallback::PlanTail);
                return v;
            }
        }
        plan.clear();
        plan.resize(self.mpc.horizon(), Vec2::zeros());
        let target = self.ball.map(|b| b.center);
        match target {
            Some(c) if x_set.margin(self.x_bar) < 0.0 => {
                // the largest step towards the centre that the tightened input set admits
                let d = (c - self.x_bar) / self.design.params.ts;
                let mut s: f64 = 1.0;
                for h in self.mpc.input_set() {
                    let nd = h.normal.dot(&d);
                    if nd > h.offset && nd > 0.0 {
                        s = s.min(h.offset / nd);
                    }
                }
                let v = d * s.max(0.0);
                plan[0] = v;
                self.outcome = StepOutcome::Fallback(Fallback::Recover);
                v
            }
            _ => {
                self.outcome = StepOutcome::Fallback(Fallback::Hold);
                Vec2::zeros()
            }
        }
    }

    /// The estimate `x̂` (after the last step: `x̂(k+1)`).
    pub fn estimate(&self) -> Vec2 {
        self.x_hat
    }
    /// The nominal position `x̄` (after the last step: `x̄(k+1)`).
    pub fn nominal(&self) -> Vec2 {
        self.x_bar
    }
    /// The objective point of the last step.
    pub fn objective(&self) -> Vec2 {
        self.x_obj
    }
    /// The GV cell of the last step.
    pub fn cell(&self) -> &ConvexPolygon {
        &self.cell
    }
    /// The Chebyshev ball of the last step's cell.
    pub fn chebyshev(&self) -> Option<ChebyshevBall> {
        self.ball
    }
    /// The nominal inputs planned at the last step.
    pub fn plan(&self) -> &[Vec2] {
        &self.plan
    }
    /// The last command `v(k)`.
    pub fn command(&self) -> Vec2 {
        self.command
    }
    /// How the last step ended.
    pub fn outcome(&self) -> StepOutcome {
        self.outcome
    }
    /// Steps that used the fallback so far.
    pub fn fallbacks(&self) -> usize {
        self.fallbacks
    }
    /// The tube design the agent runs.
    pub fn design(&self) -> &TubeDesign {
        &self.design
    }
}
