//! Broadcasts as an agent hears them over a network that loses, delays and reorders messages:
//! each is used at the current step with its rectangle grown by how far the sender's nominal
//! can have moved since it was sent.
//!
//! The sender `j` broadcast `{x̄_j(s)} ⊕ R0_j` at step `s`, with its last nominal input
//! `a = v̄_j(s − 1)`, the per-axis bound `σ_j` on its nominal inputs (the box of its `U ⊖ K S`)
//! and its limit `δ_j` on their change per period (`|v̄(k) − v̄(k − 1)| ≤ δ`, rows of its MPC
//! and of its fallbacks). Its nominal moves by `Ts v̄` per step, so per axis
//! `x̄_j(s + m) − x̄_j(s) = Ts Σ_{i<m} v̄_j(s + i)` with
//! `v̄_j(s + i) ∈ [max(−σ, a − (i + 1) δ), min(σ, a + (i + 1) δ)]`: the true rectangle at step
//! `s + m` lies in `{x̄_j(s)} ⊕ R0_j` moved by that interval of displacements (and likewise
//! backwards for a broadcast from a later step). A sender without a change limit declares
//! `δ = 2σ`, which never binds: then the bound is `m Ts σ`. A larger rectangle of `j` only
//! shrinks `H_ij` (every point nearer to the smaller rectangle's farthest point stays so), so a
//! cell built from the grown rectangles lies inside the exact cell of the true ones: the cells
//! of a fleet whose agents hear different, stale subsets stay inside their exact cells, hence
//! pairwise disjoint.
//!
//! The limit `δ` tightens the growth where it matters, for a converged or slowly moving agent:
//! one lost step grows the paper's rectangle by `Ts δ` = 0.105 m instead of `Ts σ` = 0.6 m.
//!
//! A sender that has gone silent for good (its process lost) is kept by [`Heard::held`]: the
//! rule states what its vehicle does then (see its documentation).

use super::UncertainRect;
use crate::geometry::Vec2;

/// Relative slack on the declared bounds: the QP meets its rows to its tolerance only.
const SLACK: f64 = 1e-6;

/// One broadcast as received.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Heard {
    /// The control step it was sent at.
    pub step: u64,
    /// `{x̄_j(step)} ⊕ R0_j`.
    pub rect: UncertainRect,
    /// The per-axis bound `σ_j` on the sender's nominal inputs (m/s): the box of its `U ⊖ K S`.
    pub speed: Vec2,
    /// The sender's last nominal input `v̄_j(step − 1)` (m/s; zero before its first step).
    pub input: Vec2,
    /// The sender's limit `δ_j` on the change of its nominal input per period (m/s; `2σ` when
    /// it has none).
    pub input_change: f64,
    /// The sender's leash, if it flies one.
    pub leash: Option<Leash>,
}

/// A sender's leash (`docs/protocol.md`, "The leash"): its nominal stays in the box
/// `[lo, hi]` until it moves the box, which it does only once every live agent is known to have
/// heard one of its broadcasts carrying this leash, and then to a box
/// `[a − below, a + above]` (per axis) about an anchor `a` in `[lo, hi]`. So a receiver whose
/// newest broadcast of the sender carries this leash knows its nominal within
/// `[lo − below, hi + above]` at every later step, however long it hears nothing more: a second
/// move would need its acknowledgement of a broadcast it has not heard. The next box is longer
/// on the sides that face no close neighbour (version 7 of the payload).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leash {
    /// The box's lower corner.
    pub lo: Vec2,
    /// The box's upper corner.
    pub hi: Vec2,
    /// How far the sender's next box reaches below its anchor, per axis (m, > 0).
    pub below: Vec2,
    /// How far the sender's next box reaches above its anchor, per axis (m, > 0).
    pub above: Vec2,
    /// How many times the sender has moved its box (0: its box around its start, which every
    /// agent knows from the plan).
    pub epoch: u64,
}

impl Leash {
    /// Per axis, the interval `[lo, hi]` holding the sender's nominal at this broadcast's step
    /// and every later one, whatever the receiver hears later: `[lo − below, hi + above]` (with
    /// the slack of the solver's tolerance).
    pub fn reach(&self) -> (Vec2, Vec2) {
        let c = (self.lo + self.hi) * 0.5;
        let half = (self.hi - self.lo) * 0.5;
        let grow = |e: Vec2| (half + e) * (1.0 + SLACK) + Vec2::repeat(1e-9);
        (c - grow(self.below), c + grow(self.above))
    }

    /// Whether the box `[lo, hi]` holds the box `[lo, hi]` given.
    pub fn holds(&self, lo: Vec2, hi: Vec2) -> bool {
        lo.x >= self.lo.x && lo.y >= self.lo.y && hi.x <= self.hi.x && hi.y <= self.hi.y
    }

    /// The box, as its corners.
    pub fn bounds(&self) -> (Vec2, Vec2) {
        (self.lo, self.hi)
    }
}

impl Heard {
    /// A broadcast of a sender without a change limit (`δ = 2σ`, `v̄(s − 1)` unknown: zero
    /// with that `δ` still covers every admissible input).
    pub fn without_change_limit(step: u64, rect: UncertainRect, speed: Vec2) -> Self {
        Self {
            step,
            rect,
            speed,
            input: Vec2::zeros(),
            input_change: 2.0 * speed.amax(),
            leash: None,
        }
    }

    /// The rectangle to use at step `k`: moved by every displacement the sender's nominal can
    /// have made between `step` and `k` (see the module); exactly `rect` when `k == step`.
    pub fn at_step(&self, k: u64, ts: f64) -> UncertainRect {
        self.at_step_braking(k, ts, u64::MAX)
    }

    /// [`at_step`](Self::at_step) for a sender under the acknowledged-motion rule
    /// (`docs/protocol.md`): its nominal inputs of steps after `free_until` brake — each is
    /// the last one moved towards zero by the change limit `δ` (`amax` norm; zero at once
    /// without a limit), so per axis it lies between zero and the one before, and its largest
    /// component is at most the one before less `δ`. Equal to `at_step` until `free_until`,
    /// it stops growing once the sender has come to rest.
    pub fn at_step_braking(&self, k: u64, ts: f64, free_until: u64) -> UncertainRect {
        if k == self.step {
            return self.rect;
        }
        let forward = k > self.step;
        let m = k.abs_diff(self.step);
        let (lo, hi) = if forward {
            // inputs v̄(s + i) with s + i <= free_until are free
            let free = free_until.saturating_sub(self.step).saturating_add(1);
            self.displacement(m, true, ts, free)
        } else {
            self.displacement(m, false, ts, u64::MAX)
        };
        // the nominal at k lies in x̄(s) + [lo, hi] per axis, and forwards in its leash's reach
        let x = self.rect.center();
        let (mut lo, mut hi) = (x + lo, x + hi);
        if let Some((rlo, rhi)) = self.leash.filter(|_| forward).map(|l| l.reach()) {
            let (clo, chi) = (lo.sup(&rlo), hi.inf(&rhi));
            // empty only for a sender that broke its leash: the growth alone then
            if clo.x <= chi.x && clo.y <= chi.y {
                (lo, hi) = (clo, chi);
            }
        }
        let grown = self.rect.half_extent() + (hi - lo) * 0.5;
        UncertainRect::new_unchecked((lo + hi) * 0.5, grown)
    }

    /// Per axis, the interval `[lo, hi]` of `x̄(s ± m) − x̄(s)` over `m` periods, forwards or
    /// backwards in time; forwards, the inputs after the first `free` brake.
    fn displacement(&self, m: u64, forward: bool, ts: f64, free: u64) -> (Vec2, Vec2) {
        let sigma = self.speed * (1.0 + SLACK);
        let delta = self.input_change * (1.0 + SLACK) + 1e-12;
        let a = self.input;
        let (mut lo, mut hi) = (Vec2::zeros(), Vec2::zeros());
        // the interval of the input of the period before (forwards: v̄(s − 1) = a, known)
        let (mut vl, mut vh) = (a, a);
        for i in 0..m {
            // forwards: v̄(s + i), i + 1 changes after a; backwards: v̄(s − 1 − i), i changes
            // before a, counted as i + 1 so that an unknown input (zero, with δ = 2σ) is covered
            let changes = (i + 1) as f64 * delta;
            let bound = |a: f64, s: f64| {
                let (l, h) = ((a - changes).max(-s), (a + changes).min(s));
                // a sender that broke its own bounds: fall back to the input box
                if l <= h {
                    (l, h)
                } else {
                    (-s, s)
                }
            };
            let (lx, hx) = bound(a.x, sigma.x);
            let (ly, hy) = bound(a.y, sigma.y);
            let (free_lo, free_hi) = (Vec2::new(lx, ly), Vec2::new(hx, hy));
            if forward && i >= free {
                // braking: between zero and the input before, its largest component down by δ
                // (taken a little smaller: a faster brake would understate the motion), and
                // within the free bounds, which a brake keeps too
                let slow = self.input_change * (1.0 - SLACK);
                let cap = (vl.amax().max(vh.amax()) - slow).max(0.0);
                let bl = Vec2::new(vl.x.min(0.0).max(-cap), vl.y.min(0.0).max(-cap));
                let bh = Vec2::new(vh.x.max(0.0).min(cap), vh.y.max(0.0).min(cap));
                (vl, vh) = (bl.sup(&free_lo), bh.inf(&free_hi));
                if vl.x > vh.x || vl.y > vh.y {
                    (vl, vh) = (bl, bh);
                }
                lo += vl * ts;
                hi += vh * ts;
                if cap == 0.0 {
                    // at rest for good
                    return (lo, hi);
                }
                continue;
            }
            (vl, vh) = (free_lo, free_hi);
            if forward {
                lo += vl * ts;
                hi += vh * ts;
            } else {
                lo -= vh * ts;
                hi -= vl * ts;
            }
            let whole = lx <= -sigma.x && ly <= -sigma.y && hx >= sigma.x && hy >= sigma.y;
            if whole && !(forward && free < m) {
                // every later period adds the whole box
                let rest = (m - i - 1) as f64 * ts;
                return (lo - sigma * rest, hi + sigma * rest);
            }
        }
        (lo, hi)
    }

    /// The rectangle of a sender whose process is gone (its liveliness lost), under the rule
    /// that its vehicle's autopilot then holds position: the vehicle's real position stays within
    /// the last tube `{x̄} ⊕ S̃ ⊕ S` around its nominal when the hold takes effect, `hold_steps`
    /// periods after its last broadcast (the nominal moved as [`at_step`](Self::at_step)
    /// allows until then), and then stops. So the rectangle is `at_step(step + hold_steps)`
    /// grown by the half-extents `tube` of the box bounding the sender's `S̃ ⊕ S`, for every
    /// later step. What this assumes — a hold on loss that a vehicle really performs, within
    /// its tube — is the operator's to guarantee.
    pub fn held(&self, tube: Vec2, hold_steps: u64, ts: f64) -> UncertainRect {
        let moved = self.at_step(self.step + hold_steps, ts);
        UncertainRect::new_unchecked(moved.center(), moved.half_extent() + tube)
    }
}
