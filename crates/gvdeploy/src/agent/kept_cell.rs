//! The cell an agent keeps when the cell from its latest information no longer holds its tube
//! (heavy message loss: its neighbours' stale rectangles grown until the cell shrank away from
//! where the agent already is).
//!
//! Why it is safe (`docs/protocol.md`, "Kept cells"): let `E(k)` be the agent's exact guaranteed
//! cell of the true rectangles of step `k` — the workspace intersected with the half-planes
//! `{x : |x − a| ≤ |x − b|}` over every point `a` of its own rectangle and `b` of another's, so
//! convex, and disjoint (but for its boundary) from every other agent's exact cell. A cell built
//! from rectangles that contain the true ones lies inside `E(k)` ((6): a larger rectangle only
//! shrinks it). The fresh cell `Q(k)` is built from such rectangles; so was the *next cell*
//! `N(k − 1)` the agent planned into at the step before, from every rectangle grown by all its
//! owner can move in one period. Hence `conv(Q(k) ∪ N(k − 1)) ⊆ E(k)`: disjoint from every cell
//! any neighbour can build at step `k`, whatever it heard. When the agent's tube at `k` lies in
//! `N(k − 1)` (its plan put it there) but not in `Q(k)`, that hull is its cell for step `k`: it
//! holds the tube, and the monitor judges the agent against it.

use crate::geometry::{ConvexPolygon, Vec2};

/// The next cell planned into at the previous step, and the hull's buffers.
#[derive(Debug, Clone, Default)]
pub(super) struct KeptCell {
    /// `N(k − 1)`, when the previous step planned into a next cell.
    previous: Option<ConvexPolygon>,
    points: Vec<Vec2>,
}

/// Whether the tube around `x` (`{x} ⊕ tube`) lies in `cell`.
pub(super) fn holds_tube(cell: &ConvexPolygon, tube: &ConvexPolygon, x: Vec2) -> bool {
    cell.is_full_dimensional()
        && cell
            .halfplanes()
            .all(|h| h.value(x) + tube.support(h.normal()) <= 1e-9 * (1.0 + h.offset().abs()))
}

impl KeptCell {
    /// Remembers the cell the step planned into when it is a next cell (built from rectangles
    /// that contain every agent's rectangle of the next step), forgets it otherwise.
    pub(super) fn remember(&mut self, planned: Option<&ConvexPolygon>) {
        match (planned, &mut self.previous) {
            (Some(p), Some(kept)) => kept.clone_from(p),
            (Some(p), None) => self.previous = Some(p.clone()),
            (None, _) => self.previous = None,
        }
    }

    /// The cell of step `k`: `cell` (the fresh `Q(k)`) when it holds the tube around the
    /// nominal `x`, else `conv(Q(k) ∪ N(k − 1))` when `N(k − 1)` holds it. True when kept.
    pub(super) fn keep(&mut self, cell: &mut ConvexPolygon, tube: &ConvexPolygon, x: Vec2) -> bool {
        let Some(previous) = &self.previous else {
            return false;
        };
        if holds_tube(cell, tube, x) || !holds_tube(previous, tube, x) {
            return false;
        }
        self.points.clear();
        self.points.extend_from_slice(cell.vertices());
        self.points.extend_from_slice(previous.vertices());
        match ConvexPolygon::from_points(&self.points) {
            Ok(hull) => {
                *cell = hull;
                true
            }
            Err(_) => false,
        }
    }
}
