//! The safety monitor: outside the agents, it sees the real positions and checks the paper's
//! guarantees at every control step. A run is *safe* when no real position ever left its cell,
//! every real position stayed finite, and every flying plant stayed within
//! [`SafetyMonitor::ALTITUDE_BOUND`] of its altitude; the first breach is kept.

use super::record::StepRecord;
use crate::agent::StepOutcome;
use crate::geometry::Vec2;

/// What broke a run's guarantee.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(tag = "kind", rename_all = "snake_case"))]
#[non_exhaustive]
pub enum ViolationKind {
    /// The real position left its agent's cell, by `-margin` metres.
    OutsideCell {
        /// Its signed margin in the cell (< 0).
        margin: f64,
    },
    /// The real position is not a finite number (the plant diverged).
    NonFinite,
    /// A flying plant is farther than the bound from its altitude.
    Altitude {
        /// Its altitude error (m).
        error: f64,
    },
}

/// The first breach of a run's guarantee.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Violation {
    /// When (s).
    pub t: f64,
    /// Which agent (0-based).
    pub agent: usize,
    /// What.
    pub kind: ViolationKind,
}

/// Agent-steps by the safe fallback the MPC's step used when its problem had no solution
/// ([`Fallback`](crate::agent::Fallback)).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FallbackCounts {
    /// The previous plan's next input.
    pub plan_tail: usize,
    /// The nominal held.
    pub hold: usize,
    /// The nominal driven back into its tightened cell.
    pub recover: usize,
}

impl FallbackCounts {
    fn count(&mut self, f: crate::agent::Fallback) {
        use crate::agent::Fallback;
        match f {
            Fallback::PlanTail => self.plan_tail += 1,
            Fallback::Hold => self.hold += 1,
            Fallback::Recover => self.recover += 1,
        }
    }
}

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
    /// Those agent-steps by the fallback used.
    pub fallbacks: FallbackCounts,
    /// Steps where some real position was outside its cell or not finite.
    pub violations: usize,
    /// Control steps observed.
    pub steps: usize,
    /// Largest distance of a flying plant from its held altitude (m); `None` for plants in the
    /// plane.
    pub max_altitude_error: Option<f64>,
    /// The first breach of the guarantee, if any.
    pub first_violation: Option<Violation>,
    /// Per agent, the largest distance over one control period between the real position and
    /// the prediction of model (1), `x(k) + Ts v(k)`: how far the plant strayed from what the
    /// tube assumes (0 up to rounding on the point mass).
    pub max_model_deviation: Vec<f64>,
    /// Agent-steps whose cell was empty (the agent then holds its last plan, inside its last
    /// non-empty cell, where the monitor checks its real position instead).
    pub empty_cell_steps: usize,
    /// Per agent, the vertices of its last non-empty cell.
    last_cells: Vec<Vec<Vec2>>,
    /// The step's margins (a buffer kept between steps).
    margins: Vec<(usize, Vec2, f64)>,
}

/// The signed margin of `p` in the convex polygon of `vertices` (none: `-∞`, a breach).
fn last_cell_margin(vertices: &[Vec2], p: Vec2) -> f64 {
    crate::geometry::ConvexPolygon::from_points(vertices).map_or(f64::NEG_INFINITY, |c| c.margin(p))
}

impl ViolationKind {
    /// Its name: `"outside_cell"`, `"non_finite"`, `"altitude"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::OutsideCell { .. } => "outside_cell",
            Self::NonFinite => "non_finite",
            Self::Altitude { .. } => "altitude",
        }
    }
}

impl Default for SafetyMonitor {
    fn default() -> Self {
        Self {
            min_cell_margin: f64::INFINITY,
            min_cell_margin_at: (0.0, 0),
            min_pair_distance: f64::INFINITY,
            fallback_steps: 0,
            fallbacks: FallbackCounts::default(),
            violations: 0,
            steps: 0,
            max_altitude_error: None,
            first_violation: None,
            max_model_deviation: Vec::new(),
            empty_cell_steps: 0,
            last_cells: Vec::new(),
            margins: Vec::new(),
        }
    }
}

impl SafetyMonitor {
    /// The altitude error (m) beyond which a flying plant's run is unsafe: a hundred times what
    /// the paper's quadrotors show (3 mm), far below anything that still tracks a plan.
    pub const ALTITUDE_BOUND: f64 = 0.5;

    /// Whether the run has kept its guarantee so far.
    pub fn safe(&self) -> bool {
        self.first_violation.is_none()
    }

    fn breach(&mut self, t: f64, agent: usize, kind: ViolationKind) {
        if self.first_violation.is_none() {
            self.first_violation = Some(Violation { t, agent, kind });
        }
    }

    /// Observes one control step from its record — each live agent's real position, its signed
    /// margin in its cell ([`AgentRecord::cell_margin`](super::AgentRecord::cell_margin)) and its
    /// step's outcome — with the smallest distance between two real positions
    /// ([`closest_pair_distance`](crate::voronoi::closest_pair_distance)) and the plants'
    /// altitude errors. The one path of the in-process [`Simulation`](super::Simulation) and of
    /// the merge of a distributed run (where an agent's process may be gone: `live`), so that the
    /// two verdicts are equal by construction.
    pub fn observe_step(
        &mut self,
        record: &StepRecord,
        live: impl Fn(usize) -> bool,
        pair_distance: f64,
        altitudes: impl Iterator<Item = Option<f64>>,
    ) {
        let alive = || (record.agents.iter().enumerate()).filter(|(i, _)| live(*i));
        self.last_cells.resize_with(record.agents.len(), Vec::new);
        // an empty cell is no breach by itself: the agent holds its last plan, inside its last
        // non-empty cell, so that is where its real position must be (and a margin is a number)
        let mut margins = std::mem::take(&mut self.margins);
        margins.clear();
        for (i, a) in alive() {
            let margin = if a.cell.is_empty() {
                self.empty_cell_steps += 1;
                last_cell_margin(&self.last_cells[i], a.real)
            } else {
                self.last_cells[i].clear();
                self.last_cells[i].extend_from_slice(&a.cell);
                a.cell_margin
            };
            margins.push((i, a.real, margin));
        }
        self.observe_margins(
            record.t,
            margins.iter().copied(),
            alive().map(|(_, a)| a.outcome),
            pair_distance,
        );
        self.margins = margins;
        self.observe_altitudes(record.t, altitudes);
    }

    /// Each observed agent's index, real position and signed margin in its cell.
    fn observe_margins(
        &mut self,
        t: f64,
        margins: impl Iterator<Item = (usize, Vec2, f64)>,
        outcomes: impl Iterator<Item = StepOutcome>,
        pair_distance: f64,
    ) {
        self.steps += 1;
        let mut violated = false;
        for (i, x, margin) in margins {
            if !(x.x.is_finite() && x.y.is_finite()) {
                violated = true;
                self.min_cell_margin = f64::NEG_INFINITY;
                self.min_cell_margin_at = (t, i);
                self.breach(t, i, ViolationKind::NonFinite);
                continue;
            }
            if margin < self.min_cell_margin {
                self.min_cell_margin = margin;
                self.min_cell_margin_at = (t, i);
            }
            if margin < 0.0 || margin.is_nan() {
                violated = true;
                self.breach(t, i, ViolationKind::OutsideCell { margin });
            }
        }
        self.violations += usize::from(violated);
        // a NaN distance counts as a collision: min would skip it
        self.min_pair_distance = if pair_distance.is_nan() {
            f64::NEG_INFINITY
        } else {
            self.min_pair_distance.min(pair_distance)
        };
        for o in outcomes {
            if let StepOutcome::Fallback(f) = o {
                self.fallback_steps += 1;
                self.fallbacks.count(f);
            }
        }
    }

    /// The plants' altitude errors at the same step.
    fn observe_altitudes(&mut self, t: f64, errors: impl Iterator<Item = Option<f64>>) {
        for (i, e) in errors.enumerate() {
            let Some(e) = e else { continue };
            let e = if e.is_nan() { f64::INFINITY } else { e };
            self.max_altitude_error = Some(self.max_altitude_error.map_or(e, |m| m.max(e)));
            if e > Self::ALTITUDE_BOUND {
                self.breach(t, i, ViolationKind::Altitude { error: e });
            }
        }
    }

    /// Observes how far agent `agent`'s real position `actual` ended one period from the
    /// prediction `predicted` of model (1).
    pub fn observe_model(&mut self, agent: usize, predicted: Vec2, actual: Vec2) {
        if self.max_model_deviation.len() <= agent {
            self.max_model_deviation.resize(agent + 1, 0.0);
        }
        let d = (actual - predicted).norm();
        let d = if d.is_nan() { f64::INFINITY } else { d };
        let slot = &mut self.max_model_deviation[agent];
        *slot = slot.max(d);
    }
}
