//! Obstacles inside the workspace (buildings, no-fly zones), and the cut of a cell that keeps
//! them out (issue 26; `docs/obstacles.md` has the proof).
//!
//! An agent's real position always lies in its tube `x̄ ⊕ (S̃ ⊕ S)` about its nominal, and the
//! tube in its cell. For each obstacle `O` that meets the cell, the cell is intersected with
//! the half-plane bounded by `O`'s supporting line at its point nearest the tube (moved towards
//! the tube by [`CLEARANCE`]): the half-plane holds the tube, so the cut cell still does, and
//! meets no obstacle; it is a subset of the guaranteed Voronoi cell, so the cells stay
//! disjoint; and it is convex, so the Chebyshev centre and the MPC are unchanged.

use crate::geometry::{ConvexPolygon, Vec2};

/// How far a cut cell stays from an obstacle's boundary (m), at most half the gap to the tube.
pub const CLEARANCE: f64 = 1e-6;

/// The most obstacle vertices a scenario may have, in all.
pub const MAX_OBSTACLE_VERTICES: usize = 1024;

/// Convex obstacles (any orientation; they may touch or overlap), with their bounding boxes
/// for pruning.
#[derive(Debug, Clone, Default)]
pub struct Obstacles {
    polygons: Vec<ConvexPolygon>,
    boxes: Vec<(Vec2, Vec2)>,
}

/// Why obstacles were refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ObstacleError {
    /// An obstacle with no area.
    #[error("obstacle {0} has no area (its vertices are collinear or fewer than 3)")]
    Degenerate(usize),
    /// More vertices than [`MAX_OBSTACLE_VERTICES`].
    #[error("{0} obstacle vertices in all; allowed: at most {MAX_OBSTACLE_VERTICES}")]
    TooManyVertices(usize),
}

impl Obstacles {
    /// The obstacles, each a polygon with area.
    pub fn new(polygons: Vec<ConvexPolygon>) -> Result<Self, ObstacleError> {
        let total: usize = polygons.iter().map(ConvexPolygon::len).sum();
        if total > MAX_OBSTACLE_VERTICES {
            return Err(ObstacleError::TooManyVertices(total));
        }
        let mut boxes = Vec::with_capacity(polygons.len());
        for (i, p) in polygons.iter().enumerate() {
            match p.bounding_box() {
                Some(b) if p.is_full_dimensional() && p.area() > 0.0 => boxes.push(b),
                _ => return Err(ObstacleError::Degenerate(i)),
            }
        }
        Ok(Self { polygons, boxes })
    }

    /// The polygons.
    pub fn polygons(&self) -> &[ConvexPolygon] {
        &self.polygons
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.polygons.is_empty()
    }

    /// The obstacles whose bounding box meets the box `[lo, hi]`.
    fn near(&self, lo: Vec2, hi: Vec2) -> impl Iterator<Item = &ConvexPolygon> + '_ {
        (self.polygons.iter().zip(&self.boxes))
            .filter(move |(_, (a, b))| a.x <= hi.x && lo.x <= b.x && a.y <= hi.y && lo.y <= b.y)
            .map(|(p, _)| p)
    }

    /// Cuts `cell` so that it meets no obstacle while it still holds `tube` (the agent's tube
    /// about its nominal, inside `cell`): for each obstacle that meets the cell as cut so far,
    /// the half-plane of [`ConvexPolygon::separating_halfplane`] between the tube and it.
    /// Returns `false`, with the cell emptied, when the tube itself meets an obstacle (no line
    /// separates them: the agent holds, as with any empty cell).
    pub fn cut(
        &self,
        cell: &mut ConvexPolygon,
        tube: &ConvexPolygon,
        scratch: &mut Vec<Vec2>,
    ) -> bool {
        let Some((lo, hi)) = cell.bounding_box() else {
            return true;
        };
        for o in self.near(lo, hi) {
            if cell.is_disjoint_from(o) {
                continue;
            }
            match tube.separating_halfplane(o, CLEARANCE) {
                Some(h) => cell.clip_in_place(&h, scratch),
                None => {
                    *cell = ConvexPolygon::empty();
                    return false;
                }
            }
        }
        true
    }
}
