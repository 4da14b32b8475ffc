//! Obstacles inside the workspace (buildings, no-fly zones), and the cut of a cell that keeps
//! them out (issue 26; `docs/obstacles.md` has the proof).
//!
//! An agent's real position always lies in its tube `x̄ ⊕ (S̃ ⊕ S)` about its nominal, and the
//! tube in its cell. For each obstacle `O` that meets the cell, the cell is intersected with
//! the half-plane bounded by `O`'s supporting line at its point nearest the tube (moved towards
//! the tube by [`CLEARANCE`]): the half-plane holds the tube, so the cut cell still does, and
//! meets no obstacle; it is a subset of the guaranteed Voronoi cell, so the cells stay
//! disjoint; and it is convex, so the Chebyshev centre and the MPC are unchanged.

use super::UncertainRect;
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
    /// An obstacle (from 0) not inside the workspace.
    #[error("obstacle {0} is not inside the workspace; allowed: a convex polygon within it")]
    OutsideWorkspace(usize),
    /// An obstacle (from 0) that meets an agent's rectangle (from 0).
    #[error("obstacle {obstacle} meets agent {agent}'s rectangle; allowed: obstacles clear of every rectangle")]
    MeetsRectangle {
        /// The obstacle.
        obstacle: usize,
        /// The agent.
        agent: usize,
    },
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

    /// The obstacles of a fleet in `workspace`: at most [`MAX_OBSTACLE_VERTICES`] vertices in
    /// all, each with area, inside the workspace and clear of every rectangle of `rects` (the
    /// first obstacle that breaks one is the error): the rules every front end checks, here
    /// once.
    pub fn in_workspace(
        polygons: Vec<ConvexPolygon>,
        workspace: &ConvexPolygon,
        rects: &[UncertainRect],
    ) -> Result<Self, ObstacleError> {
        let total: usize = polygons.iter().map(ConvexPolygon::len).sum();
        if total > MAX_OBSTACLE_VERTICES {
            return Err(ObstacleError::TooManyVertices(total));
        }
        for (obstacle, p) in polygons.iter().enumerate() {
            if !p.is_full_dimensional() || p.area() <= 0.0 {
                return Err(ObstacleError::Degenerate(obstacle));
            }
            if !p.is_subset_of(workspace, 1e-9) {
                return Err(ObstacleError::OutsideWorkspace(obstacle));
            }
            let meets = |r: &UncertainRect| !r.polygon().is_disjoint_from(p);
            if let Some(agent) = rects.iter().position(meets) {
                return Err(ObstacleError::MeetsRectangle { obstacle, agent });
            }
        }
        Self::new(polygons)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    /// `[lo, hi]` boxes: inside and disjoint by their intervals, not by the polygon code.
    fn inside(o: (Vec2, Vec2), w: (Vec2, Vec2)) -> bool {
        o.0.x >= w.0.x && o.0.y >= w.0.y && o.1.x <= w.1.x && o.1.y <= w.1.y
    }

    fn apart(a: (Vec2, Vec2), b: (Vec2, Vec2)) -> bool {
        a.1.x < b.0.x || b.1.x < a.0.x || a.1.y < b.0.y || b.1.y < a.0.y
    }

    #[test]
    fn obstacles_are_refused_exactly_when_outside_or_on_a_rectangle_first_one_named() {
        let mut rng = SplitMix64::new(0x0b57);
        let w = (Vec2::new(-10.0, -10.0), Vec2::new(10.0, 10.0));
        let workspace = ConvexPolygon::rectangle(w.0, w.1).unwrap();
        let boxed = |rng: &mut SplitMix64, size: f64| {
            let c = Vec2::new(rng.range(-9.5, 9.5), rng.range(-9.5, 9.5));
            let h = Vec2::new(rng.range(0.05, size), rng.range(0.05, size));
            (c - h, c + h)
        };
        let (mut accepted, mut outside, mut meets) = (0, 0, 0);
        for _ in 0..2_000 {
            let obstacles: Vec<_> = (0..1 + rng.next_u64() % 4)
                .map(|_| boxed(&mut rng, 2.0))
                .collect();
            let rects: Vec<_> = (0..rng.next_u64() % 9)
                .map(|_| boxed(&mut rng, 1.0))
                .collect();
            let expected = obstacles.iter().enumerate().find_map(|(k, &o)| {
                if !inside(o, w) {
                    return Some(ObstacleError::OutsideWorkspace(k));
                }
                let agent = rects.iter().position(|&r| !apart(o, r))?;
                Some(ObstacleError::MeetsRectangle { obstacle: k, agent })
            });
            let polygons = (obstacles.iter())
                .map(|&(lo, hi)| ConvexPolygon::rectangle(lo, hi).unwrap())
                .collect();
            let rects: Vec<_> = (rects.iter())
                .map(|&(lo, hi)| UncertainRect::new((lo + hi) * 0.5, (hi - lo) * 0.5).unwrap())
                .collect();
            let got = Obstacles::in_workspace(polygons, &workspace, &rects).err();
            assert_eq!(
                got, expected,
                "obstacles {obstacles:?}, rectangles {rects:?}"
            );
            match expected {
                None => accepted += 1,
                Some(ObstacleError::OutsideWorkspace(_)) => outside += 1,
                Some(_) => meets += 1,
            }
        }
        // every verdict is drawn often
        assert!(
            accepted > 100 && outside > 100 && meets > 100,
            "{accepted} {outside} {meets}"
        );
    }
}
