//! The steps of an agent that builds its cell from its neighbourhood: in process, and over a
//! network that loses messages ([`Agent::step_heard`]).

use super::{Agent, AgentStep};
use crate::geometry::Vec2;
use crate::voronoi::{Neighbourhood, UncertainRect};

impl Agent {
    /// The same step with the cell built from the agent's neighbourhood only
    /// ([`CellBuilder::local_cell_into`](crate::voronoi::CellBuilder::local_cell_into): far agents pruned exactly, and a communication range
    /// if the neighbourhood has one); `me` is the agent's index in `hood.rects`, which must hold
    /// its current [`broadcast`](Self::broadcast).
    pub fn step_local(&mut self, y: Vec2, me: usize, hood: &Neighbourhood<'_>) -> AgentStep<'_> {
        self.cell_from_hood(me, hood);
        self.step_in_cell(Some(y))
    }

    /// [`step_local`](Self::step_local) without a measurement (the vehicle's pose did not
    /// arrive): the vehicle brakes to hold. The cell is built from the broadcasts as usual and
    /// the MPC solved under the same constraints, but the objective point stays where the
    /// nominal was at the first step without a pose, and the observer (12) predicts without
    /// correcting, `x̂(k+1) = x̂(k) + Ts v(k)` (as if `y(k) = x̂(k)`).
    ///
    /// The tube stays valid for model (1): with `x(k+1) = x(k) + Ts v(k)` the estimation error
    /// `x − x̂` does not change, and the tracking error `x̂ − x̄` moves by `(I + Ts K)` with no
    /// disturbance, i.e. with the disturbance `0 ∈ W`, so the error stays in the RPI set it was
    /// in; the nominal input obeys the same input and rate constraints, so the neighbours'
    /// growth of this agent's broadcast ([`Heard::at_step`](crate::voronoi::Heard::at_step)) still covers it.
    pub fn step_local_blind(&mut self, me: usize, hood: &Neighbourhood<'_>) -> AgentStep<'_> {
        self.cell_from_hood(me, hood);
        self.step_in_cell(None)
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

    /// A step over a network that loses messages. Without `reach` (every neighbour's broadcast
    /// of this step heard) it is [`step_local`](Self::step_local) (or
    /// [`step_local_blind`](Self::step_local_blind) without a measurement `y`). With `reach` —
    /// for every agent of `hood`, in the same order and with the same centres, a rectangle that
    /// holds all its owner's rectangles of the next step, from what was heard of it (its own
    /// entry is replaced by the agent's own) — the MPC plans its next nominal into the cell of
    /// those rectangles, intersected with this step's cell, so that its tube of the next step
    /// lies in the exact cell of the next step whatever the others do (`docs/protocol.md`, "Kept
    /// cells"); and when this step's cell from the grown information no longer holds the agent's
    /// tube, the agent keeps the hull of it and the next cell it planned into at the previous
    /// step. With
    /// `brake` (the acknowledged-motion rule of `docs/protocol.md`: some live agent has not
    /// acknowledged a recent broadcast of this one) the step brakes whatever the MPC would do.
    /// With `aim` (under loss, for an agent that flies a leash: every agent's last broadcast
    /// heard, ungrown) the objective moves towards the Chebyshev centre of the cell of those —
    /// where its cell is if nobody moved since — rather than of the cell it plans into, which
    /// every lost broadcast shrinks and moves; the constraints are the same.
    pub fn step_heard(
        &mut self,
        y: Option<Vec2>,
        me: usize,
        hood: &Neighbourhood<'_>,
        (reach, aim): (Option<&Neighbourhood<'_>>, Option<&Neighbourhood<'_>>),
        brake: bool,
    ) -> AgentStep<'_> {
        self.cell_from_hood(me, hood);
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
        self.step_in_cell(y)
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
