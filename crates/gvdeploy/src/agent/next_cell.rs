//! The cell an agent plans in when its plans brake (every change of `v̄` at most `δ`, each plan
//! ending at rest, [`MpcConfig::braking`](crate::mpc::MpcConfig::braking)): the guaranteed
//! Voronoi cell of every rectangle — its own included — grown by `m = Ts Np δ` per axis, the
//! most any such nominal moves in one period (a braking plan's inputs are at most `Np δ`).
//!
//! Why: `H_αβ` shrinks as either rectangle grows ((6): the farthest point of `R_α` is farther,
//! the nearest of `R_β` nearer), and at the next step every rectangle lies inside its grown
//! one, so this cell lies inside the agent's *next* cell whatever the agents do. A nominal that
//! ends its period in this cell tightened by the tube therefore starts the next period inside
//! its new tightened cell: the cells can no longer move past it (what the campaign found: 5 of
//! 47,031 point-mass flights, before). It also lies inside the current cell, so the nominal's
//! whole period stays in the current tightened cell and the real position in the current cell.

use crate::geometry::{ConvexPolygon, Vec2};
use crate::voronoi::{CellApproximation, CellBuilder, Neighbourhood, UncertainRect};

/// The grown rectangles (reused) and the cell built from them.
#[derive(Debug, Clone, Default)]
pub(super) struct NextCell {
    grown: Vec<UncertainRect>,
    pub(super) cell: ConvexPolygon,
    clip: Vec<Vec2>,
}

fn grow(r: &UncertainRect, m: f64) -> UncertainRect {
    UncertainRect::new_unchecked(r.center(), r.half_extent() + Vec2::repeat(m))
}

impl NextCell {
    /// From the agent's own broadcast and the others'.
    pub(super) fn build(
        &mut self,
        builder: &mut CellBuilder,
        workspace: &ConvexPolygon,
        own: &UncertainRect,
        others: &[UncertainRect],
        m: f64,
        approximation: CellApproximation,
    ) {
        self.grown.clear();
        self.grown.extend(others.iter().map(|r| grow(r, m)));
        let own = grow(own, m);
        builder.cell_into(workspace, &own, &self.grown, approximation, &mut self.cell);
    }

    /// From a neighbourhood (the same grid: the centres do not move).
    pub(super) fn build_local(
        &mut self,
        builder: &mut CellBuilder,
        workspace: &ConvexPolygon,
        me: usize,
        hood: &Neighbourhood<'_>,
        m: f64,
        approximation: CellApproximation,
    ) {
        self.grown.clear();
        self.grown.extend(hood.rects.iter().map(|r| grow(r, m)));
        let grown = Neighbourhood {
            rects: &self.grown,
            grid: hood.grid,
            h_max: hood.h_max + std::f64::consts::SQRT_2 * m,
            range: hood.range,
        };
        builder.local_cell_into(workspace, me, &grown, approximation, &mut self.cell);
    }
}

impl NextCell {
    /// Under loss, from `reach`: every rectangle of the neighbourhood replaced by one that holds
    /// all its owner's rectangles of the next step (the caller's, from what it heard of each; the
    /// agent's own, `own`, from its own bounds), on the same grid (same centres), intersected
    /// with the agent's cell of this step, `current` (beside the workspace).
    pub(super) fn build_reach(
        &mut self,
        builder: &mut CellBuilder,
        (workspace, current): (&ConvexPolygon, &ConvexPolygon),
        me: usize,
        reach: &Neighbourhood<'_>,
        own: UncertainRect,
        approximation: CellApproximation,
    ) {
        self.grown.clear();
        self.grown.extend_from_slice(reach.rects);
        if let Some(slot) = self.grown.get_mut(me) {
            *slot = own;
        }
        let hood = Neighbourhood {
            rects: &self.grown,
            grid: reach.grid,
            h_max: reach.h_max.max(own.half_extent().norm()),
            range: reach.range,
        };
        builder.local_cell_into(workspace, me, &hood, approximation, &mut self.cell);
        self.cell.intersect_in_place(current, &mut self.clip);
    }
}
