//! The safety monitor: outside the agents, it sees the real positions and checks the paper's
//! guarantees at every control step.

use crate::agent::StepOutcome;
use crate::geometry::{ConvexPolygon, Vec2};

/// Running safety figures of a simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct SafetyMonitor {
    /// Smallest signed margin of a real position in its agent's GV cell (>= 0: inside).
    pub min_cell_margin: f64,
    /// (time, agent) where the smallest margin was seen.
    pub min_cell_margin_at: (f64, usize),
    /// Smallest distance between two real positions.
    pub min_pair_distance: f64,
    /// Agent-steps that used the fallback.
    pub fallback_steps: usize,
    /// Steps where some real position was outside its cell.
    pub violations: usize,
    /// Control steps observed.
    pub steps: usize,
    /// Largest distance of a flying plant from its held altitude (m); `None` for plants in the
    /// plane.
    pub max_altitude_error: Option<f64>,
}

impl Default for SafetyMonitor {
    fn default() -> Self {
        Self {
            min_cell_margin: f64::INFINITY,
            min_cell_margin_at: (0.0, 0),
            min_pair_distance: f64::INFINITY,
            fallback_steps: 0,
            violations: 0,
            steps: 0,
            max_altitude_error: None,
        }
    }
}

impl SafetyMonitor {
    /// Observes one control step: real positions, each agent's cell and step outcome.
    pub fn observe<'a>(
        &mut self,
        t: f64,
        real: &[Vec2],
        cells: impl Iterator<Item = &'a ConvexPolygon>,
        outcomes: impl Iterator<Item = StepOutcome>,
    ) {
        self.steps += 1;
        let mut violated = false;
        for (i, (cell, x)) in cells.zip(real).enumerate() {
            let m = cell.margin(*x);
            if m < self.min_cell_margin {
                self.min_cell_margin = m;
                self.min_cell_margin_at = (t, i);
            }
            violated |= m < 0.0;
        }
        self.violations += usize::from(violated);
        for i in 0..real.len() {
            for j in i + 1..real.len() {
                self.min_pair_distance = self.min_pair_distance.min((real[i] - real[j]).norm());
            }
        }
        self.fallback_steps += outcomes
            .filter(|o| matches!(o, StepOutcome::Fallback(_)))
            .count();
    }

    /// Observes the plants' altitude errors at the same step.
    pub fn observe_altitudes(&mut self, errors: impl Iterator<Item = Option<f64>>) {
        for e in errors.flatten() {
            self.max_altitude_error = Some(self.max_altitude_error.map_or(e, |m| m.max(e)));
        }
    }
}
