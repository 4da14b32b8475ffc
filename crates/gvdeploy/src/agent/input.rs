//! [`StepInput`]: everything one control step of an agent takes in — its measurement (or none),
//! the others' broadcasts (all of them, or its neighbourhood), and under loss what it heard —
//! and [`Agent::step`], the one step that every front end calls: the in-process simulation, the
//! agent processes, the benchmarks.

use super::{Agent, AgentStep, Broadcast};
use crate::geometry::Vec2;
use crate::voronoi::{Neighbourhood, UncertainRect};

/// One control step's inputs.
#[derive(Clone, Copy)]
pub struct StepInput<'a> {
    /// The measurement `y(k)`; `None`: the vehicle's pose did not arrive, and the vehicle
    /// brakes to hold. The cell is built from the broadcasts as usual and the MPC solved under
    /// the same constraints, but the objective point stays where the nominal was at the first
    /// step without a pose, and the observer (12) predicts without correcting,
    /// `x̂(k+1) = x̂(k) + Ts v(k)` (as if `y(k) = x̂(k)`).
    ///
    /// The tube stays valid for model (1): with `x(k+1) = x(k) + Ts v(k)` the estimation error
    /// `x − x̂` does not change, and the tracking error `x̂ − x̄` moves by `(I + Ts K)` with no
    /// disturbance, i.e. with the disturbance `0 ∈ W`, so the error stays in the RPI set it was
    /// in; the nominal input obeys the same input and rate constraints, so the neighbours'
    /// growth of this agent's broadcast ([`Heard::at_step`](crate::voronoi::Heard::at_step))
    /// still covers it.
    pub measured: Option<Vec2>,
    /// The others' broadcasts the cell is built from.
    pub others: Others<'a>,
}

/// The broadcasts a step builds its cell from.
#[derive(Clone, Copy)]
pub enum Others<'a> {
    /// Every other agent's broadcast (the paper's step: the GV cell (6) of all of them).
    All(&'a [Broadcast]),
    /// The agent's neighbourhood
    /// ([`CellBuilder::local_cell_into`](crate::voronoi::CellBuilder::local_cell_into): far
    /// agents pruned exactly, and a communication range if the neighbourhood has one); `me` is
    /// the agent's index in `hood.rects`, which must hold its current
    /// [`broadcast`](Agent::broadcast).
    Near {
        /// The agent's index in `hood.rects`.
        me: usize,
        /// Every agent's rectangle of the step and their grid.
        hood: &'a Neighbourhood<'a>,
        /// What the agent heard under loss (nothing: every broadcast of the step heard).
        lossy: Lossy<'a>,
    },
}

/// A step over a network that loses messages (`docs/protocol.md`).
///
/// With `reach` — for every agent of the neighbourhood, in the same order and with the same
/// centres, a rectangle that holds all its owner's rectangles of the next step, from what was
/// heard of it (its own entry is replaced by the agent's own) — the MPC plans its next nominal
/// into the cell of those rectangles, intersected with this step's cell, so that its tube of
/// the next step lies in the exact cell of the next step whatever the others do ("Kept cells");
/// and when this step's cell from the grown information no longer holds the agent's tube, the
/// agent keeps the hull of it and the next cell it planned into at the previous step. With
/// `brake` (the acknowledged-motion rule: some live agent has not acknowledged a recent
/// broadcast of this one) the step brakes whatever the MPC would do. With `aim` (for an agent
/// that flies a leash: every agent's last broadcast heard, ungrown) the objective moves towards
/// the Chebyshev centre of the cell of those — where its cell is if nobody moved since — rather
/// than of the cell it plans into, which every lost broadcast shrinks and moves; the
/// constraints are the same.
#[derive(Clone, Copy, Default)]
pub struct Lossy<'a> {
    /// Every agent's reach (a rectangle holding its rectangles of the next step).
    pub reach: Option<&'a Neighbourhood<'a>>,
    /// Every agent's last broadcast heard, ungrown.
    pub aim: Option<&'a Neighbourhood<'a>>,
    /// Brake whatever the MPC would do.
    pub brake: bool,
}

impl<'a> StepInput<'a> {
    /// A step on every other agent's broadcast.
    pub fn all(measured: Option<Vec2>, others: &'a [Broadcast]) -> Self {
        Self {
            measured,
            others: Others::All(others),
        }
    }

    /// A step on the agent's neighbourhood, every broadcast of the step heard.
    pub fn near(measured: Option<Vec2>, me: usize, hood: &'a Neighbourhood<'a>) -> Self {
        let lossy = Lossy::default();
        Self {
            measured,
            others: Others::Near { me, hood, lossy },
        }
    }
}

impl Agent {
    /// One control step: the measurement and the others' broadcasts in; the record of the
    /// step, with the command `v(k)`, out.
    pub fn step(&mut self, input: StepInput<'_>) -> AgentStep<'_> {
        match input.others {
            Others::All(others) => self.cell_from(others),
            Others::Near { me, hood, lossy } => {
                self.cell_from_hood(me, hood);
                self.under_loss_extras(me, lossy);
            }
        }
        self.step_in_cell(input.measured)
    }

    /// The GV cell (and with braking plans the next one) from the agent's neighbourhood.
    fn cell_from_hood(&mut self, me: usize, hood: &Neighbourhood<'_>) {
        self.cell_builder.local_cell_into(
            &self.workspace,
            me,
            hood,
            self.config.approximation,
            &mut self.cell,
        );
        if let Some(m) = self.next_motion() {
            let (w, approx) = (&self.workspace, self.config.approximation);
            self.next
                .build_local(&mut self.cell_builder, w, me, hood, m, approx);
        }
        self.keep_cell();
    }

    /// The loss's part of a step on a neighbourhood (see [`Lossy`]), after its fresh cell.
    fn under_loss_extras(&mut self, me: usize, lossy: Lossy<'_>) {
        let Lossy { reach, aim, brake } = lossy;
        self.brake = brake;
        if let Some(aim) = aim.filter(|_| self.leash.is_some()) {
            // built as the cell it plans into is when it hears everything
            let motion = self.next_motion();
            let (w, approx) = (&self.workspace, self.config.approximation);
            let (builder, cell) = (&mut self.cell_builder, &mut self.aim.0);
            match motion {
                Some(m) => cell.build_local(builder, w, me, aim, m, approx),
                None => builder.local_cell_into(w, me, aim, approx, &mut cell.cell),
            }
            let (tube, x_bar) = (self.design.tube(), self.x_bar);
            self.obstacle_cut.apply(&mut self.aim.0.cell, tube, x_bar);
            self.aim.1 = true;
        }
        if let Some(reach) = reach {
            let own = self.own_reach();
            let (w, approx) = (&self.workspace, self.config.approximation);
            let (builder, cells) = (&mut self.cell_builder, (w, &self.cell));
            self.next
                .build_reach(builder, cells, me, reach, own, approx);
            self.under_loss = true;
        }
    }

    /// A rectangle centred on the agent's broadcast that holds its rectangle of the next step:
    /// its nominal moves by `Ts v̄` with `v̄` within its input box and, with a change limit,
    /// within `δ` of the input applied last ([`Heard::at_step`](crate::voronoi::Heard)).
    fn own_reach(&self) -> UncertainRect {
        let heard = self.heard(0);
        if self.brake {
            // braking: the next nominal is known
            let v = super::leash::braked(self.v_bar_prev, self.mpc.input_change());
            let c = heard.rect.center();
            let ts = self.design.params().settings.ts;
            let next = UncertainRect::new_unchecked(c + v * ts, heard.rect.half_extent());
            return UncertainRect::around(c, &[next]);
        }
        let next = heard.at_step(1, self.design.params().settings.ts);
        UncertainRect::around(heard.rect.center(), &[next])
    }
}
