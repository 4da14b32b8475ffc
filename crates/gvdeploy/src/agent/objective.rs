//! Where the objective point goes: the paper's Chebyshev centre of the cell (20), or for
//! coverage the φ-weighted centroid of the cell (Cortés et al. 2004), projected onto the
//! tightened cell `V ⊖ Z`, shrunk by [`SHRINK`] towards its Chebyshev centre, when it lies
//! outside. Only the objective moves, inside the tightened cell: the tube, the cells and every
//! guarantee are the same whichever is chosen.

use crate::chebyshev::ChebyshevSolver;
use crate::density::Density;
use crate::geometry::{ConvexPolygon, Vec2};
use std::sync::Arc;

/// The point the objective moves towards.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Objective {
    /// The cell's Chebyshev centre (20), the paper's.
    #[default]
    Chebyshev,
    /// The cell's φ-weighted centroid, projected onto the tightened cell.
    Centroid(Arc<Density>),
}

/// How far towards its Chebyshev centre the tightened cell is shrunk before the centroid is
/// projected onto it: a target on its edge has no room for the next step's cell.
const SHRINK: f64 = 0.9;

/// The centroid objective's buffers and clock.
#[derive(Debug, Clone, Default)]
pub(super) struct CentroidTarget {
    /// Steps taken, for the density's time `k Ts`.
    pub steps: u64,
    tightened: ConvexPolygon,
    inner: ConvexPolygon,
    points: Vec<Vec2>,
    solver: ChebyshevSolver,
}

impl CentroidTarget {
    /// The projected centroid of `cell` under `density` at `t`; `None` when the cell holds no
    /// mass or its tightened cell is empty (the Chebyshev centre is aimed at then).
    pub fn target(
        &mut self,
        density: &Density,
        cell: &ConvexPolygon,
        tube: &ConvexPolygon,
        t: f64,
    ) -> Option<Vec2> {
        let c = density.centroid(cell, t)?;
        cell.pontryagin_difference_into(tube, &mut self.tightened, &mut self.points);
        if self.tightened.is_empty() {
            return None;
        }
        let Some(ball) = self.solver.solve(&self.tightened) else {
            return Some(nearest_in(&self.tightened, c));
        };
        (self.tightened).scaled_about_into(ball.center, SHRINK, &mut self.inner);
        Some(nearest_in(&self.inner, c))
    }
}

/// The point of the convex polygon `p` nearest `x` (`x` itself when inside).
pub(crate) fn nearest_in(p: &ConvexPolygon, x: Vec2) -> Vec2 {
    if p.contains(x) {
        return x;
    }
    let v = p.vertices();
    let mut best = (f64::INFINITY, x);
    for i in 0..v.len() {
        let (a, b) = (v[i], v[(i + 1) % v.len()]);
        let d = b - a;
        let l2 = d.norm_squared();
        let u = if l2 > 0.0 {
            ((x - a).dot(&d) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = a + d * u;
        let dist = (q - x).norm_squared();
        if dist < best.0 {
            best = (dist, q);
        }
    }
    best.1
}
