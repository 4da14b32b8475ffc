//! The agent's state and cells after its last step.

use super::Agent;
use crate::geometry::{ConvexPolygon, Vec2};

impl Agent {
    /// The estimate `x̂` (after the last step: `x̂(k+1)`).
    pub fn estimate(&self) -> Vec2 {
        self.x_hat
    }
    /// The nominal position `x̄` (after the last step: `x̄(k+1)`).
    pub fn nominal(&self) -> Vec2 {
        self.x_bar
    }
    /// The GV cell of the last step.
    pub fn cell(&self) -> &ConvexPolygon {
        &self.cell
    }
    /// The tightened cell `X` of the last step, where the nominal must stay.
    pub fn tightened(&self) -> &ConvexPolygon {
        &self.sets.x
    }
    /// Steps that used the fallback so far.
    pub fn fallbacks(&self) -> usize {
        self.fallbacks
    }
}
