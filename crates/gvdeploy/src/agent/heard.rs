//! What an agent tells its neighbours: its broadcast, the bounds that let a neighbour grow it
//! when later ones are lost, and the leash it flies under loss ([`LeashState`]).

use super::leash::{LeashState, Sides};
use super::LeashBounds;
use super::{Agent, Broadcast};
use crate::geometry::Vec2;
use crate::voronoi::{Heard, Leash, UncertainRect};

impl Agent {
    /// What it broadcasts now: `{x̄(k)} ⊕ R0`.
    pub fn broadcast(&self) -> Broadcast {
        UncertainRect::new_unchecked(self.x_bar, self.design.params().half_extent)
    }

    /// Its broadcast of step `step` as a neighbour hears it: the rectangle, and the bounds that
    /// let a neighbour grow it when later broadcasts are lost ([`Heard`]): the nominal input
    /// box `σ`, the last nominal input and the limit on its change (`2 max σ` without one).
    pub fn heard(&self, step: u64) -> Heard {
        let speed = self.design.nominal_speed_bound();
        Heard {
            step,
            rect: self.broadcast(),
            speed,
            input: self.v_bar_prev,
            input_change: self.mpc.input_change().unwrap_or(2.0 * speed.amax()),
            leash: self.leash(),
        }
    }

    /// The half-extents of the box bounding its tube `S̃ ⊕ S` (for [`Heard::held`]).
    pub fn tube_half_extent(&self) -> crate::geometry::Vec2 {
        (self.design.tube().bounding_box())
            .map_or(crate::geometry::Vec2::zeros(), |(lo, hi)| (hi - lo) * 0.5)
    }

    /// Flies a leash from now on (`docs/protocol.md`, "The leash"): the nominal stays within a
    /// box around an anchor, of half-size `max` at first and then between `min` and `max` (m,
    /// `0 < min <= max`), and its input changes by at most `input_change` per period where the
    /// MPC has no limit of its own; false, and nothing changed, for other values. For a run over
    /// lossy links: its neighbours bound it by its leash however long they hear nothing, and it
    /// moves without waiting for acknowledgements at every step.
    pub fn fly_leash(&mut self, bounds: LeashBounds) -> bool {
        let Some(leash) = LeashState::new(self.x_bar, bounds.max, bounds.min) else {
            return false;
        };
        if !self.mpc.limit_input_change(bounds.input_change) {
            return false;
        }
        self.leash = Some(leash);
        true
    }

    /// The leash it flies, if any (what its next broadcast carries).
    pub fn leash(&self) -> Option<Leash> {
        self.leash.as_ref().map(|l| l.leash)
    }

    /// The leash's end of a step that applied `v_bar` ([`LeashState::end_step`]): the room on
    /// each side is half the gap to the nearest neighbour facing it, less the tube.
    pub(super) fn leash_end_step(&mut self, v_bar: Vec2) {
        let Some(may) = self.leash.as_ref().map(|l| l.may_move) else {
            return;
        };
        let tube = self.tube_half_extent().amax();
        // half the gap to the nearest neighbour, less the tube: what that neighbour's cell
        // leaves between them for this agent's growth (the same for both of a pair)
        let room = may.map_or(Sides::all(f64::INFINITY), |gaps| {
            gaps.map(|gap| gap / 2.0 - tube)
        });
        let aim = self.ball.map(|b| (b.center, room));
        let (ts, delta) = (self.design.params().settings.ts, self.mpc.input_change());
        if let Some(l) = &mut self.leash {
            l.end_step((self.x_bar, v_bar), ts, delta, aim);
        }
    }

    /// Whether the box may move at the end of the next step — every live agent is known to
    /// have heard a broadcast carrying the current leash (the hearing's call) — and if so, on
    /// each side, the distance from the agent's rectangle to the nearest other rectangle facing
    /// that side (m), which bounds the next box there.
    pub fn allow_anchor_move(&mut self, allowed: Option<Sides>) {
        if let Some(l) = &mut self.leash {
            l.may_move = allowed;
        }
    }
}
