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

impl CellApproximation {
    /// The tolerance in effect in a workspace whose bounding box is `window`.
    pub(super) fn tolerance(self, window: (Vec2, Vec2)) -> Option<f64> {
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
        let tol = approximation.tolerance(window);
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
