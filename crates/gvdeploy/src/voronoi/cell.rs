//! The guaranteed Voronoi cell `V^g_α = W ∩ ⋂_{β≠α} H̃_αβ`, (6).

use super::boundary::inner_halfplanes;
use super::UncertainRect;
use crate::geometry::{ConvexPolygon, Vec2};

/// How the parabolic arcs of the cell boundaries are replaced by chords. Both are inner
/// approximations: the cell never contains a point outside the exact GV cell.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum CellApproximation {
    /// The paper's: every maximal run of consecutive parabolic arcs replaced by one chord.
    #[default]
    PaperChords,
    /// Every arc split into chords whose gap to the arc is at most this tolerance (> 0), and at
    /// least [`MIN_RELATIVE_TOLERANCE`] times the workspace's size (a finer one is taken as
    /// that: the cell stays an inner approximation, and its cost stays bounded).
    Tolerance(f64),
}

/// The finest chord tolerance, relative to the diagonal of the workspace's bounding box: 1e-6
/// (10 µm on a 10 m workspace), a few hundred chords per arc at most. Finer chords would add
/// nothing a vehicle can use and cost without bound (`1e-12` made a step take minutes).
pub const MIN_RELATIVE_TOLERANCE: f64 = 1e-6;

/// Why a chord tolerance is refused.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ToleranceError {
    /// Not a finite number > 0.
    #[error("{value} is out of range; allowed: a finite number > 0")]
    NotPositive {
        /// The tolerance given.
        value: f64,
    },
    /// Finer than [`MIN_RELATIVE_TOLERANCE`] times the workspace's size.
    #[error("{value:e} is finer than this workspace allows; allowed: at least {min:.3e} (1e-6 times its size)")]
    TooFine {
        /// The tolerance given.
        value: f64,
        /// The finest allowed ([`CellApproximation::finest`]).
        min: f64,
    },
}

impl CellApproximation {
    /// Chords within `t` of the arcs in `workspace`: the one rule that the command line, the
    /// scenario's validation, the agent and Python apply — `t` finite, > 0 and at least
    /// [`finest`](Self::finest).
    pub fn tolerance(t: f64, workspace: &ConvexPolygon) -> Result<Self, ToleranceError> {
        if !(t.is_finite() && t > 0.0) {
            return Err(ToleranceError::NotPositive { value: t });
        }
        let min = Self::finest(workspace);
        if t < min {
            return Err(ToleranceError::TooFine { value: t, min });
        }
        Ok(Self::Tolerance(t))
    }

    /// The tolerance in effect in a workspace whose bounding box is `window`.
    pub(super) fn effective(self, window: (Vec2, Vec2)) -> Option<f64> {
        match self {
            CellApproximation::PaperChords => None,
            CellApproximation::Tolerance(t) => Some(t.max(finest_in(window))),
        }
    }

    /// The finest tolerance allowed in a workspace (see [`MIN_RELATIVE_TOLERANCE`]).
    pub fn finest(workspace: &ConvexPolygon) -> f64 {
        workspace.bounding_box().map_or(0.0, finest_in)
    }
}

/// [`MIN_RELATIVE_TOLERANCE`] times the diagonal of the bounding box `(lo, hi)`.
fn finest_in((lo, hi): (Vec2, Vec2)) -> f64 {
    MIN_RELATIVE_TOLERANCE * (hi - lo).norm()
}

/// Reusable buffers for computing cells without allocating once warmed up.
#[derive(Debug, Default, Clone)]
pub struct CellBuilder {
    pub(super) scratch: Vec<Vec2>,
    pub(super) local: LocalScratch,
}

/// The buffers of [`CellBuilder::local_cell_into`]'s search.
#[derive(Debug, Clone, Default)]
pub(super) struct LocalScratch {
    pub(super) ring: Vec<u32>,
    pub(super) sorted: Vec<(f64, u32)>,
}

impl CellBuilder {
    /// A builder with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Writes into `out` the GV cell of the agent with rectangle `own`, given the rectangles of
    /// the other agents (what it received in their broadcasts). The cell is empty when `own`
    /// intersects another rectangle; it is `workspace` when there are no others.
    pub fn cell_into(
        &mut self,
        workspace: &ConvexPolygon,
        own: &UncertainRect,
        others: &[UncertainRect],
        approximation: CellApproximation,
        out: &mut ConvexPolygon,
    ) {
        out.vertices.clear();
        out.vertices.extend_from_slice(workspace.vertices());
        let Some(window) = workspace.bounding_box() else {
            return;
        };
        let tol = approximation.effective(window);
        for beta in others {
            if out.is_empty() {
                return;
            }
            let scratch = &mut self.scratch;
            let clip = |h| out.clip_in_place(&h, scratch);
            let nonempty = inner_halfplanes(own, beta, tol, window, clip);
            if !nonempty {
                out.vertices.clear();
                return;
            }
        }
    }
}

/// The GV cell of the agent with rectangle `own` among `others` (see [`CellBuilder::cell_into`]).
pub fn guaranteed_cell(
    workspace: &ConvexPolygon,
    own: &UncertainRect,
    others: &[UncertainRect],
    approximation: CellApproximation,
) -> ConvexPolygon {
    let mut out = ConvexPolygon::empty();
    CellBuilder::new().cell_into(workspace, own, others, approximation, &mut out);
    out
}

/// The GV cells of a whole fleet, in agent order.
pub fn guaranteed_cells(
    workspace: &ConvexPolygon,
    agents: &[UncertainRect],
    approximation: CellApproximation,
) -> Vec<ConvexPolygon> {
    let mut builder = CellBuilder::new();
    let mut others = Vec::with_capacity(agents.len());
    (0..agents.len())
        .map(|i| {
            others.clear();
            others.extend(
                agents
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != i)
                    .map(|(_, r)| *r),
            );
            let mut out = ConvexPolygon::empty();
            builder.cell_into(workspace, &agents[i], &others, approximation, &mut out);
            out
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    /// The one tolerance rule against its statement, on seeded random boxes and tolerances
    /// (the diagonal computed here with `hypot`, not by the code under test).
    #[test]
    fn the_tolerance_rule_is_finite_positive_and_at_least_a_millionth_of_the_diagonal() {
        let mut rng = SplitMix64::new(7);
        for _ in 0..2000 {
            let (w, h) = (rng.range(1e-3, 1e4), rng.range(1e-3, 1e4));
            let ws = ConvexPolygon::rectangle(Vec2::zeros(), Vec2::new(w, h)).unwrap();
            let t = match rng.next_u64() % 8 {
                0 => f64::NAN,
                1 => -rng.uniform(),
                2 => 0.0,
                3 => f64::INFINITY,
                _ => 10f64.powf(rng.range(-12.0, 1.0)),
            };
            let allowed = t.is_finite() && t > 0.0 && t >= 1e-6 * w.hypot(h) * (1.0 + 1e-12);
            let refused = t.is_finite() && t > 0.0 && t < 1e-6 * w.hypot(h) * (1.0 - 1e-12);
            match CellApproximation::tolerance(t, &ws) {
                Ok(a) => assert!(
                    !refused && a == CellApproximation::Tolerance(t),
                    "{t} {w} {h}"
                ),
                Err(ToleranceError::TooFine { min, .. }) => {
                    assert!(!allowed, "{t} {w} {h}");
                    assert!((min - 1e-6 * w.hypot(h)).abs() <= 1e-12 * min);
                }
                Err(ToleranceError::NotPositive { .. }) => assert!(!(t.is_finite() && t > 0.0)),
            }
        }
    }
}
