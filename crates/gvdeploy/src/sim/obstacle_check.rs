//! The obstacles' rules ([`Scenario::plan`]): each a polygon with area inside the workspace, at
//! most [`MAX_OBSTACLE_VERTICES`](crate::voronoi::MAX_OBSTACLE_VERTICES) vertices in all, a fleet whose tubes fit in the free area, and
//! no given initial position whose tube could meet one.

use super::error::{Invalid, ScenarioError};
use super::param::Param;
use super::scenario::Scenario;
use crate::design::TubeDesign;
use crate::geometry::{union_area, ConvexPolygon, Vec2};
use crate::voronoi::{ObstacleError, Obstacles};
use std::sync::Arc;

/// The box around `p` that holds every tube about a first measurement in `p ⊕ R0`: where an
/// agent starting at `p` can be before its first step, and its tube at it.
pub(super) fn start_reach(p: Vec2, design: &TubeDesign) -> Option<ConvexPolygon> {
    let (lo, hi) = design.tube().bounding_box()?;
    let r0 = design.params().half_extent;
    ConvexPolygon::rectangle(p + lo - r0, p + hi + r0).ok()
}

impl Scenario {
    /// The obstacles as the agents use them (`None`: there are none).
    pub(super) fn check_obstacles(
        &self,
        designs: &[Arc<TubeDesign>],
    ) -> Result<Option<Arc<Obstacles>>, ScenarioError> {
        if self.obstacles.is_empty() {
            return Ok(None);
        }
        let bad = |obstacle: usize, reason: Invalid| {
            ScenarioError::invalid(Param::Obstacle { obstacle }, reason)
        };
        // the rectangles are not placed yet: the starts keep their tubes clear (below)
        let obstacles = Obstacles::in_workspace(self.obstacles.clone(), &self.workspace, &[])
            .map_err(|e| match e {
                ObstacleError::TooManyVertices(_) => {
                    bad(self.obstacles.len() - 1, Invalid::Obstacles(e))
                }
                ObstacleError::OutsideWorkspace(i) => bad(i, Invalid::ObstacleOutsideWorkspace),
                ObstacleError::Degenerate(i) => {
                    bad(i, Invalid::Obstacles(ObstacleError::Degenerate(i + 1)))
                }
                e => bad(0, Invalid::Obstacles(e)),
            })?;
        // the cells are disjoint, each holds its tube and none meets an obstacle
        let needed: f64 = designs.iter().map(|d| d.tube().area()).sum();
        let free = self.workspace.area() - union_area(&self.obstacles);
        if needed > free {
            let agents = designs.len();
            return Err(ScenarioError::FleetDoesNotFitAmongObstacles {
                agents,
                needed,
                free,
            });
        }
        for (agent, (a, d)) in self.agents.iter().zip(designs).enumerate() {
            let Some(reach) = a.initial.and_then(|p| start_reach(p, d)) else {
                continue;
            };
            if let Some(j) = (self.obstacles.iter()).position(|o| !reach.is_disjoint_from(o)) {
                let reason = Invalid::InitialNearObstacle { obstacle: j + 1 };
                return Err(ScenarioError::invalid(Param::Initial { agent }, reason));
            }
        }
        Ok(Some(Arc::new(obstacles)))
    }
}
