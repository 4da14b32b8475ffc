//! The agent's cells cut to keep the obstacles out ([`Obstacles::cut`]), about its tube at its
//! current nominal.

use super::Agent;
use crate::geometry::{ConvexPolygon, Vec2};
use crate::voronoi::Obstacles;
use std::sync::Arc;

/// The obstacles an agent keeps out of its cells, and the buffers of the cut.
#[derive(Debug, Clone, Default)]
pub(super) struct ObstacleCut {
    obstacles: Option<Arc<Obstacles>>,
    tube: ConvexPolygon,
    scratch: Vec<Vec2>,
}

impl ObstacleCut {
    /// Cuts `cell` about `tube` (about the origin) at nominal `x_bar`; `false` when the tube
    /// meets an obstacle (the cell is then empty).
    pub(super) fn apply(
        &mut self,
        cell: &mut ConvexPolygon,
        tube: &ConvexPolygon,
        x_bar: Vec2,
    ) -> bool {
        let Some(o) = self.obstacles.as_deref().filter(|o| !o.is_empty()) else {
            return true;
        };
        tube.translated_into(x_bar, &mut self.tube);
        o.cut(cell, &self.tube, &mut self.scratch)
    }
}

impl Agent {
    /// The agent with `obstacles` kept out of every cell it uses: each cell is cut by the
    /// supporting line of every obstacle it meets, at the obstacle's point nearest the tube
    /// (`docs/obstacles.md`).
    pub fn with_obstacles(mut self, obstacles: Arc<Obstacles>) -> Self {
        self.obstacle_cut.obstacles = Some(obstacles);
        self
    }

    /// The obstacles its cells keep out, if any.
    pub fn obstacles(&self) -> Option<&Obstacles> {
        self.obstacle_cut.obstacles.as_deref()
    }

    /// The fresh cell and the next cell cut about the tube at the current nominal.
    pub(super) fn cut_obstacles(&mut self) {
        let (tube, x_bar) = (self.design.tube(), self.x_bar);
        self.obstacle_cut.apply(&mut self.cell, tube, x_bar);
        if !self.next.cell.is_empty() {
            self.obstacle_cut.apply(&mut self.next.cell, tube, x_bar);
        }
    }
}
