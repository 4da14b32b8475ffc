//! Broadcasts as an agent hears them over a network that loses, delays and reorders messages:
//! each is used at the current step with its rectangle grown by how far the sender's nominal
//! can have moved since it was sent.
//!
//! The sender `j` broadcast `{x̄_j(s)} ⊕ R0_j` at step `s`, with `σ_j` the per-axis bound on its
//! nominal inputs (the box of its `U ⊖ K S`). Its nominal moves by `Ts v̄` per step, so at step
//! `k`, `|x̄_j(k) − x̄_j(s)| ≤ |k − s| Ts σ_j` per axis and its true rectangle lies inside
//! `{x̄_j(s)} ⊕ (R0_j + |k − s| Ts σ_j)`. A larger rectangle of `j` only shrinks `H_ij` (every
//! point nearer to the smaller rectangle's farthest point stays so), so a cell built from the
//! grown rectangles lies inside the exact cell of the true ones: the cells of a fleet whose
//! agents hear different, stale subsets stay inside their exact cells, hence pairwise disjoint.
//!
//! A sender that has gone silent for good (its process lost) is kept by [`Heard::held`]: the
//! rule states what its vehicle does then (see its documentation).

use super::UncertainRect;
use crate::geometry::Vec2;

/// One broadcast as received.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Heard {
    /// The control step it was sent at.
    pub step: u64,
    /// `{x̄_j(step)} ⊕ R0_j`.
    pub rect: UncertainRect,
    /// The per-axis bound `σ_j` on the sender's nominal inputs (m/s): the box of its `U ⊖ K S`.
    pub speed: Vec2,
}

impl Heard {
    /// The rectangle to use at step `k`: grown per axis by `|k − step| · ts · speed` (see the
    /// module); exactly `rect` when `k == step`.
    pub fn at_step(&self, k: u64, ts: f64) -> UncertainRect {
        let missed = k.abs_diff(self.step) as f64;
        if missed == 0.0 {
            return self.rect;
        }
        let grown = self.rect.half_extent() + self.speed * (missed * ts);
        UncertainRect::new_unchecked(self.rect.center(), grown)
    }

    /// The rectangle of a sender whose process is gone (its liveliness lost), under the rule
    /// that its vehicle's autopilot then holds position: the vehicle's real position stays within
    /// the last tube `{x̄} ⊕ S̃ ⊕ S` around the last nominal grown by the motion possible until
    /// the hold takes effect (`hold_steps` periods at `speed`, counted from the last broadcast),
    /// and then stops. So the rectangle is `{x̄(step)} ⊕ (R0 + tube + hold_steps · ts · speed)`,
    /// for every later step. `tube` is the half-extent of the box bounding the sender's
    /// `S̃ ⊕ S`. What this assumes — a hold on loss that a vehicle really performs — is the
    /// operator's to guarantee.
    pub fn held(&self, tube: Vec2, hold_steps: f64, ts: f64) -> UncertainRect {
        let grown = self.rect.half_extent() + tube + self.speed * (hold_steps.max(0.0) * ts);
        UncertainRect::new_unchecked(self.rect.center(), grown)
    }
}
