//! One decentralised agent (Sections III and V): it sees nothing but its own measurement `y(k)`
//! and the broadcasts of the others (their nominal positions and rectangles), and returns its
//! velocity command (11).
//!
//! Each step: the GV cell from the broadcasts, its Chebyshev centre (20), the objective point
//! moved towards it at a bounded rate, the tightened sets and terminal set (21), the MPC (19),
//! then the control law (11), the observer (12) and the nominal update.
//!
//! ```
//! use gvdeploy::agent::{Agent, AgentConfig, StepInput, StepOutcome};
//! use gvdeploy::design::TubeDesign;
//! use gvdeploy::geometry::{ConvexPolygon, Vec2};
//! use gvdeploy::voronoi::UncertainRect;
//! use std::sync::Arc;
//!
//! let w = ConvexPolygon::centered_box(Vec2::zeros(), Vec2::new(5.0, 5.0)).unwrap();
//! let design = Arc::new(TubeDesign::paper().unwrap());
//! let mut agent = Agent::new(0, design, AgentConfig::paper(), w, Vec2::new(-2.0, -2.0)).unwrap();
//! // one neighbour broadcast its nominal position and rectangle
//! let others = [UncertainRect::new(Vec2::new(2.0, 2.0), Vec2::new(0.2, 0.2)).unwrap()];
//! let step = agent.step(StepInput::all(Some(Vec2::new(-2.0, -2.0)), &others));
//! assert!(step.command.x.is_finite() && step.command.y.is_finite());
//! assert!(step.cell.contains(Vec2::new(-2.0, -2.0)));
//! assert_eq!(step.outcome, StepOutcome::Optimal);
//! ```

use crate::chebyshev::{ChebyshevBall, ChebyshevSolver};
use crate::design::{SetsScratch, TightenedSets, TubeDesign};
use crate::geometry::{ConvexPolygon, Vec2};
use crate::mpc::{MpcConfig, MpcError, TubeMpc};
use crate::qp::{QpSolution, QpStatus};
use crate::voronoi::{CellApproximation, CellBuilder, UncertainRect};
use std::sync::Arc;

mod fallback;
mod heard;
mod input;
mod kept_cell;
mod leash;
mod next_cell;
mod objective;
mod obstacle_cut;
mod state;

use fallback::SafeFallback;
pub use input::{Lossy, Others, StepInput};
use kept_cell::KeptCell;
use leash::LeashState;
pub use leash::{LeashBounds, Sides};
use next_cell::NextCell;
use objective::CentroidTarget;
pub use objective::Objective;
use obstacle_cut::ObstacleCut;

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

impl StepOutcome {
    /// Its name in the records: `"optimal"`, `"plan_tail"`, `"hold"`, `"recover"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Optimal => "optimal",
            Self::Fallback(Fallback::PlanTail) => "plan_tail",
            Self::Fallback(Fallback::Hold) => "hold",
            Self::Fallback(Fallback::Recover) => "recover",
        }
    }

    /// The outcome of a name ([`name`](Self::name)'s inverse).
    pub fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "optimal" => Self::Optimal,
            "plan_tail" => Self::Fallback(Fallback::PlanTail),
            "hold" => Self::Fallback(Fallback::Hold),
            "recover" => Self::Fallback(Fallback::Recover),
            _ => return None,
        })
    }
}

#[cfg(feature = "serde")]
crate::serde_by_name!(StepOutcome, "optimal, plan_tail, hold, recover");

/// The safe fallbacks, in the order they are tried.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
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
    /// What the objective point moves towards.
    pub objective: Objective,
}

impl AgentConfig {
    /// The paper's.
    pub fn paper() -> Self {
        Self {
            mpc: MpcConfig::paper(),
            objective_rate: 0.2,
            approximation: CellApproximation::PaperChords,
            objective: Objective::Chebyshev,
        }
    }
}

/// What one control step of an agent did, borrowed from the agent until its next step: the
/// state at step `k` it started from, what it computed, and the command it returned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AgentStep<'a> {
    /// The estimate `x̂(k)` the step started from.
    pub estimate: Vec2,
    /// The nominal position `x̄(k)` the step started from (the one broadcast at `k`).
    pub nominal: Vec2,
    /// The objective point `x_obj(k)` after its move towards the centre.
    pub objective: Vec2,
    /// The GV cell `V^g(k)`.
    pub cell: &'a ConvexPolygon,
    /// Its Chebyshev ball (20); `None` when the cell is empty.
    pub chebyshev: Option<ChebyshevBall>,
    /// With the centroid objective, the projected centroid aimed at.
    pub centroid: Option<Vec2>,
    /// The nominal inputs planned (the fallback's plan when the MPC failed).
    pub plan: &'a [Vec2],
    /// The command `v(k)`, (11).
    pub command: Vec2,
    /// How the step ended.
    pub outcome: StepOutcome,
    /// The QP solve's status and iterations.
    pub qp: QpSolution,
    /// Whether `cell` is a kept cell (heavy loss: [`Lossy`]).
    pub kept: bool,
}

/// Why an agent could not be built.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AgentError {
    /// The objective rate is negative or not finite.
    #[error("objective_rate = {value} is out of range; allowed: a finite number >= 0")]
    ObjectiveRate {
        /// The rate given.
        value: f64,
    },
    /// A chord tolerance is refused.
    #[error("chord tolerance: {0}")]
    ChordTolerance(#[source] crate::voronoi::ToleranceError),
    /// The MPC could not be built.
    #[error(transparent)]
    Mpc(#[from] MpcError),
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
    /// The nominal input applied last, `v̄(k−1)` (zero before the first step: the vehicle
    /// starts at rest).
    v_bar_prev: Vec2,
    plan: Vec<Vec2>,
    cell_builder: CellBuilder,
    chebyshev_solver: ChebyshevSolver,
    cell: ConvexPolygon,
    /// With braking plans, the cell the MPC plans in (see [`NextCell`]).
    next: NextCell,
    /// Under loss: the step plans into the next cell of what it heard.
    under_loss: bool,
    /// The next cell planned into at the previous step, for a kept cell.
    kept: KeptCell,
    kept_now: bool,
    /// This step brakes whatever the MPC would do (the acknowledged-motion rule).
    brake: bool,
    /// The leash it flies under loss, if any.
    leash: Option<LeashState>,
    /// Under loss with a leash: the cell of the last broadcasts heard, ungrown, and whether
    /// this step aims at its centre.
    aim: (NextCell, bool),
    sets: TightenedSets,
    sets_scratch: SetsScratch,
    ball: Option<ChebyshevBall>,
    qp: QpSolution,
    fallbacks: usize,
    /// Where the objective holds while steps run without a measurement.
    hold: Option<Vec2>,
    /// The obstacles kept out of its cells.
    obstacle_cut: ObstacleCut,
    centroid: CentroidTarget,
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
    ) -> Result<Self, AgentError> {
        let rate = config.objective_rate;
        if !(rate.is_finite() && rate >= 0.0) {
            return Err(AgentError::ObjectiveRate { value: rate });
        }
        if let CellApproximation::Tolerance(t) = config.approximation {
            CellApproximation::tolerance(t, &workspace).map_err(AgentError::ChordTolerance)?;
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
            v_bar_prev: Vec2::zeros(),
            plan: Vec::new(),
            cell_builder: CellBuilder::new(),
            chebyshev_solver: ChebyshevSolver::default(),
            cell: ConvexPolygon::empty(),
            next: NextCell::default(),
            under_loss: false,
            kept: KeptCell::default(),
            kept_now: false,
            brake: false,
            leash: None,
            aim: (NextCell::default(), false),
            sets: TightenedSets::default(),
            sets_scratch: SetsScratch::default(),
            ball: None,
            qp: QpSolution {
                status: QpStatus::Optimal,
                iterations: 0,
            },
            fallbacks: 0,
            hold: None,
            obstacle_cut: ObstacleCut::default(),
            centroid: CentroidTarget::default(),
            config,
        })
    }

    /// The agent's index in the fleet.
    pub fn id(&self) -> usize {
        self.id
    }

    /// The GV cell (and with braking plans the next one) from all the others' broadcasts.
    fn cell_from(&mut self, others: &[Broadcast]) {
        let own = self.broadcast();
        self.cell_builder.cell_into(
            &self.workspace,
            &own,
            others,
            self.config.approximation,
            &mut self.cell,
        );
        if let Some(m) = self.next_motion() {
            let (w, approx) = (&self.workspace, self.config.approximation);
            self.next
                .build(&mut self.cell_builder, w, &own, others, m, approx);
        }
        self.keep_cell();
    }

    /// After a fresh cell: no loss mode or brake yet (a lossy step sets them after), and the
    /// kept cell when the fresh one no longer holds the tube.
    fn keep_cell(&mut self) {
        self.under_loss = false;
        self.brake = false;
        self.aim.1 = false;
        self.cut_obstacles();
        self.kept_now = (self.kept).keep(&mut self.cell, self.design.tube(), self.x_bar);
        if self.kept_now {
            // the hull of two cut cells may reach round an obstacle's corner
            self.cut_obstacles();
        }
    }

    /// With braking plans, the most a nominal moves per axis in one period: `Ts Np δ`.
    fn next_motion(&self) -> Option<f64> {
        let delta = self
            .mpc
            .input_change()
            .filter(|_| self.config.mpc.braking)?;
        Some(self.design.params().settings.ts * self.mpc.horizon() as f64 * delta)
    }

    /// The step after the cell: Chebyshev centre, objective, tightened sets, MPC, law (11),
    /// observer (12); `y` `None`: braking to hold without a measurement.
    fn step_in_cell(&mut self, y: Option<Vec2>) -> AgentStep<'_> {
        let (estimate, nominal) = (self.x_hat, self.x_bar);
        let into_next = self.under_loss || self.next_motion().is_some();
        let planned = if into_next {
            &self.next.cell
        } else {
            &self.cell
        };
        self.mpc.set_start_outside(self.under_loss);
        self.kept.remember(into_next.then_some(planned));
        // under loss a leashed agent aims at the centre of the cell of what it last heard
        let aim = if self.aim.1 {
            &self.aim.0.cell
        } else {
            planned
        };
        self.ball = self.chebyshev_solver.solve(aim);
        let t = self.centroid.steps as f64 * self.design.params().settings.ts;
        self.centroid.steps += 1;
        let target = match &self.config.objective {
            Objective::Centroid(d) => self.centroid.target(d, aim, self.design.tube(), t),
            Objective::Chebyshev => None,
        };
        if y.is_some() {
            self.hold = None;
        }
        if y.is_none() {
            // hold: the objective where the nominal was when the poses stopped
            let hold = *self.hold.get_or_insert(self.x_bar);
            self.x_obj = hold;
        } else if let Some(goal) = target.or(self.ball.map(|b| b.center)) {
            // the objective moves towards its goal by at most rate·Ts per axis
            let max = self.config.objective_rate * self.design.params().settings.ts;
            let d = goal - self.x_obj;
            self.x_obj += Vec2::new(d.x.clamp(-max, max), d.y.clamp(-max, max));
        }
        if let Some(l) = &self.leash {
            self.x_obj = l.clip(self.x_obj);
        }
        self.design.tightened_sets_into(
            planned,
            self.x_obj,
            self.config.mpc.terminal_lambda,
            &mut self.sets,
            &mut self.sets_scratch,
        );
        if let Some(l) = &mut self.leash {
            l.constrain(&mut self.sets);
        }
        self.qp = self.mpc.solve(
            self.x_bar,
            self.v_bar_prev,
            self.x_obj,
            &self.sets.x,
            &self.sets.terminal,
            &mut self.plan,
        );
        let ts = self.design.params().settings.ts;
        let optimal = !self.brake
            && self.qp.status == QpStatus::Optimal
            && (self.leash.as_ref())
                .is_none_or(|l| l.admits(self.x_bar, self.plan[0], ts, self.mpc.input_change()));
        // a recovery heads for the cell it plans in, wherever it aims (solved only for one)
        let recover_to = match (self.aim.1, optimal || self.brake) {
            (true, false) => (self.chebyshev_solver).solve(if into_next {
                &self.next.cell
            } else {
                &self.cell
            }),
            _ => self.ball,
        };
        let fallback = SafeFallback {
            x_bar: self.x_bar,
            ts,
            input_set: self.mpc.input_set(),
            change: self.mpc.input_change().map(|d| (self.v_bar_prev, d)),
            horizon: self.mpc.horizon(),
            centre: recover_to.map(|b| b.center),
            speed: self.next_motion().map(|m| m / ts),
            leash: self.leash.as_ref(),
        };
        let (v_bar, outcome) = if self.brake {
            self.fallbacks += 1;
            let v = fallback.brake(&mut self.plan);
            (v, StepOutcome::Fallback(Fallback::Hold))
        } else if optimal {
            (self.plan[0], StepOutcome::Optimal)
        } else {
            self.fallbacks += 1;
            let (v, kind) = fallback.apply(&mut self.plan, &self.sets.x);
            (v, StepOutcome::Fallback(kind))
        };
        // (11) v = v̄ + K (x̂ − x̄); never a non-finite command
        let mut v = v_bar + self.design.k() * (self.x_hat - self.x_bar);
        if !(v.x.is_finite() && v.y.is_finite()) {
            v = Vec2::zeros();
        }
        // (12) observer, and the nominal system driven by v̄
        let y = y.unwrap_or(self.x_hat);
        self.x_hat = self.x_hat + v * ts + self.design.params().settings.l * (y - self.x_hat);
        self.x_bar += v_bar * ts;
        self.v_bar_prev = v_bar;
        self.leash_end_step(v_bar);
        AgentStep {
            estimate,
            nominal,
            objective: self.x_obj,
            cell: &self.cell,
            chebyshev: self.ball,
            centroid: target,
            plan: &self.plan,
            command: v,
            outcome,
            qp: self.qp,
            kept: self.kept_now,
        }
    }

    /// The tube design the agent runs.
    pub fn design(&self) -> &TubeDesign {
        &self.design
    }
}
