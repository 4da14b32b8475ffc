//! The leash an agent flies under message loss (`docs/protocol.md`, "The leash"): its nominal
//! stays in a box around an anchor, so that a neighbour that hears nothing of it knows where it
//! is however long the silence lasts, and nobody has to brake for lost acknowledgements.
//!
//! The invariant kept at every step: the agent's *hardest brake* from its state — the nominal
//! `x̄(k)` and the input applied last `v̄(k − 1)`, then every input moved towards zero by the
//! change limit `δ` (zero at once without one) — stays in the box. An input is admitted only if
//! the invariant holds after it; the hold of the fallback is the hardest brake's next input, so
//! it is always admitted, and the nominal never leaves the box. The box moves only when the
//! agent's hearing says every live agent has heard a broadcast carrying the current leash, to
//! the next box announced (its reach `below` and `above` an anchor) about an anchor in the
//! current box that holds the bounding box of the hardest brake from the new state (the one
//! nearest the centre aimed at); the invariant then holds in the new box too. Each side of the
//! next box is the distance to the Chebyshev centre, within `[min, max]` and at most half the
//! room between the agent and the nearest neighbour facing that side: a converged agent flies a
//! short leash, and its silence grows it little in its neighbours' cells.

use crate::design::TightenedSets;
use crate::geometry::{ConvexPolygon, Vec2};
use crate::voronoi::Leash;

/// The most brake steps followed (a brake from any admissible input ends long before).
const MAX_BRAKE_STEPS: usize = 100_000;

/// The share of the room between an agent and its nearest neighbour its next box may take
/// (`docs/protocol.md`, "The lengths": 3/4 let a dense random fleet breach its own cell).
const ROOM_SHARE: f64 = 0.5;

/// A length on each side of an agent, below and above its nominal per axis (m): the gaps to the
/// nearest neighbours that face each side, or the room they leave (infinite: none faces it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sides {
    /// Below the nominal, per axis (towards −x, −y).
    pub below: Vec2,
    /// Above the nominal, per axis (towards +x, +y).
    pub above: Vec2,
}

impl Sides {
    /// The same length on every side.
    pub fn all(l: f64) -> Self {
        Self {
            below: Vec2::repeat(l),
            above: Vec2::repeat(l),
        }
    }

    /// Each side's length mapped by `f`.
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        Self {
            below: self.below.map(&f),
            above: self.above.map(&f),
        }
    }
}

/// An agent's leash, its bounds and the box as a polygon (for the MPC's sets).
#[derive(Debug, Clone)]
pub(super) struct LeashState {
    pub(super) leash: Leash,
    max: f64,
    min: f64,
    /// Whether the hearing allowed a move of the box at the end of this step, with the gaps
    /// to the nearest neighbours on each side.
    pub(super) may_move: Option<Sides>,
    shape: ConvexPolygon,
    clip: Vec<Vec2>,
    /// The nominal when the anchor last moved.
    moved_from: Vec2,
}

/// The bounding box of the hardest brake from the nominal `x` after it applied `v`: `x`, then
/// `x + Ts b1`, `x + Ts (b1 + b2)`, … with `b_{i+1}` the brake after `b_i` ([`braked`]).
fn brake_bounds(x: Vec2, v: Vec2, ts: f64, delta: Option<f64>) -> (Vec2, Vec2) {
    let (mut lo, mut hi, mut x, mut v) = (x, x, x, v);
    for _ in 0..MAX_BRAKE_STEPS {
        if v == Vec2::zeros() {
            break;
        }
        v = braked(v, delta);
        x += v * ts;
        (lo, hi) = (lo.inf(&x), hi.sup(&x));
    }
    (lo, hi)
}

impl LeashState {
    /// A leash around the start `x0` (the agent at rest), of half-size `min`, its later boxes'
    /// between `min` and `max`; `None` unless `0 < min <= max`, both finite.
    pub(super) fn new(x0: Vec2, max: f64, min: f64) -> Option<Self> {
        let ok = min > 0.0 && min <= max && max.is_finite();
        ok.then(|| {
            // the shortest at first: nothing is known yet of how close the neighbours are
            let m = Vec2::repeat(min);
            let leash = Leash {
                lo: x0 - m,
                hi: x0 + m,
                below: m,
                above: m,
                epoch: 0,
            };
            Self {
                shape: box_of(&leash),
                leash,
                max,
                min,
                may_move: None,
                clip: Vec::new(),
                moved_from: x0,
            }
        })
    }

    /// The point of the box nearest `p` (the objective point, kept in the box).
    pub(super) fn clip(&self, p: Vec2) -> Vec2 {
        let (lo, hi) = self.leash.bounds();
        p.sup(&lo).inf(&hi)
    }

    /// The MPC's state and terminal sets intersected with the box.
    pub(super) fn constrain(&mut self, sets: &mut TightenedSets) {
        sets.x.intersect_in_place(&self.shape, &mut self.clip);
        sets.terminal
            .intersect_in_place(&self.shape, &mut self.clip);
    }

    /// Whether the invariant holds after the nominal at `x` applies `v`: the hardest brake from
    /// `x + Ts v` stays in the box (the same arithmetic as the nominal's update).
    pub(super) fn admits(&self, x: Vec2, v: Vec2, ts: f64, delta: Option<f64>) -> bool {
        let next = x + v * ts;
        let (lo, hi) = brake_bounds(next, v, ts, delta);
        self.leash.holds(lo, hi)
    }

    /// At the end of a step (nominal `x` after applying `v`): the box moved if the hearing
    /// allowed it and the hardest brake from here fits the next box announced about an anchor
    /// in the current box (the one nearest the centre aimed at, `aim.0`). The next box reaches,
    /// on each side, the distance to the centre aimed at plus the distance travelled since the
    /// box last moved, at most half the room `aim.1` on that side (half the gap to the nearest
    /// neighbour facing it, less the tube: where the fleet is dense its neighbours' cells have
    /// little room for this agent's growth, and a side that faces nobody close has the room
    /// to go), within `[min, max]`.
    pub(super) fn end_step(
        &mut self,
        (x, v): (Vec2, Vec2),
        ts: f64,
        delta: Option<f64>,
        aim: Option<(Vec2, Sides)>,
    ) {
        if self.may_move.take().is_none() {
            return;
        }
        let (lo, hi) = brake_bounds(x, v, ts, delta);
        let (below, above) = (self.leash.below, self.leash.above);
        // the anchors whose box holds the hardest brake and lie in the current box: the one
        // nearest the centre aimed at
        let (blo, bhi) = self.leash.bounds();
        let flo = (hi - above).sup(&blo);
        let fhi = (lo + below).inf(&bhi);
        if flo.x > fhi.x || flo.y > fhi.y {
            return;
        }
        let target = aim.map_or((lo + hi) * 0.5, |(c, _)| c);
        let anchor = target.sup(&flo).inf(&fhi);
        let (far, room) = aim.map_or((self.max, Sides::all(f64::INFINITY)), |(c, room)| {
            ((c - x).amax(), room)
        });
        // a centre that moves with the agent stays near it: the box also holds the last one's
        // travel, so that an agent that moved keeps moving for the next round of acknowledgements
        let moved = (x - std::mem::replace(&mut self.moved_from, x)).amax();
        let need = far + moved + self.min;
        let next = room.map(|r| need.min(r * ROOM_SHARE).clamp(self.min, self.max));
        self.leash = Leash {
            lo: anchor - below,
            hi: anchor + above,
            below: next.below,
            above: next.above,
            epoch: self.leash.epoch + 1,
        };
        self.shape = box_of(&self.leash);
    }
}

fn box_of(leash: &Leash) -> ConvexPolygon {
    let (lo, hi) = leash.bounds();
    ConvexPolygon::rectangle(lo, hi).unwrap_or_else(|_| ConvexPolygon::empty())
}

/// The braking input after `prev`: moved towards zero by the change limit `δ` (`amax` norm),
/// zero at once without one — [`limited_towards`] zero, and what the agent's neighbours assume
/// of it under the acknowledged-motion rule.
pub(super) fn braked(prev: Vec2, delta: Option<f64>) -> Vec2 {
    limited_towards(prev, Vec2::zeros(), delta)
}

/// `target` when the change limit `delta` allows it after `prev` (or there is none), else the
/// point of the segment from `prev` to `target` that changes by exactly the limit (a convex
/// combination of two admissible inputs: admissible).
pub(super) fn limited_towards(prev: Vec2, target: Vec2, delta: Option<f64>) -> Vec2 {
    match delta {
        Some(d) => {
            let change = (target - prev).amax();
            if change <= d {
                target
            } else {
                prev + (target - prev) * (d / change)
            }
        }
        None => target,
    }
}

/// The bounds of the leash every agent flies under loss (`docs/protocol.md`, "The leash"): its
/// first box's half-size is `min`, each side of a later one the distance to its Chebyshev centre
/// (and the room on that side) within `[min, max]` (m); an agent whose MPC has no limit on its
/// input's change gets `input_change`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeashBounds {
    /// The longest half-size (m).
    pub max: f64,
    /// The shortest half-size (m).
    pub min: f64,
    /// The limit on the nominal input's change per period (m/s) for an agent without one.
    pub input_change: f64,
}

impl LeashBounds {
    /// The default for a fleet of control period `ts` and objective rate `rate` (m/s) whose
    /// cells leave `room` (m) for a nominal ([`FleetPlan::leash`](crate::sim::FleetPlan::leash):
    /// half the mean spacing less the largest half-diagonal and tube), given the longest
    /// half-size `max` or not: `max` = the smaller of 24 `Ts` × rate (24 periods of the
    /// objective's motion: an anchor moved every 12 periods keeps up with it) and `room` / 2 (a
    /// silent neighbour grows by at most twice that, and a dense fleet's cells keep room for
    /// their tubes), at least 1 mm; `min` = `max` / 8; and the change limit 2 × rate per period
    /// (the objective's speed reached in one period; at least 1 mm/s).
    pub fn for_fleet(ts: f64, rate: f64, room: f64, max: Option<f64>) -> Self {
        let max = max.unwrap_or((24.0 * ts * rate).min(room / 2.0).max(1e-3));
        Self {
            max,
            min: max / 8.0,
            input_change: (2.0 * rate).max(1e-3),
        }
    }
}
