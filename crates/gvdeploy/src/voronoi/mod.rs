//! Guaranteed Voronoi (GV) cells of uncertain rectangles, Section II of the paper.
//!
//! * [`UncertainRect`] — an agent's uncertain rectangle `R_α = {x̄_α} ⊕ R0_α`, (3), with the
//!   farthest- and nearest-point distances (9) and (10);
//! * [`exact_boundary`] — the exact boundary of `H_αβ` as straight and parabolic pieces;
//! * [`guaranteed_cell`] — the safe inner polygonal approximation of `V^g_α` (6);
//! * [`CellBuilder::local_cell_into`] — the same from the agent's [`Neighbourhood`] only: far
//!   agents pruned exactly through a [`PointGrid`], optionally a limited communication range;
//! * [`Heard`] — a broadcast received late or not at all, grown to stay safe (the broadcast
//!   itself: [`Message`](crate::protocol::Message), `docs/protocol.md`).
//!
//! ```
//! use gvdeploy::geometry::{ConvexPolygon, Vec2};
//! use gvdeploy::voronoi::{exact_boundary, guaranteed_cell, CellApproximation, UncertainRect};
//!
//! let w = ConvexPolygon::centered_box(Vec2::zeros(), Vec2::new(5.0, 5.0)).unwrap();
//! let me = UncertainRect::new(Vec2::new(-2.0, -1.0), Vec2::new(0.2, 0.2)).unwrap();
//! let other = UncertainRect::new(Vec2::new(2.0, 1.0), Vec2::new(0.2, 0.3)).unwrap();
//! let paper = guaranteed_cell(&w, &me, &[other], CellApproximation::PaperChords);
//! let fine = guaranteed_cell(&w, &me, &[other], CellApproximation::Tolerance(1e-4));
//! assert!(fine.area() >= paper.area());
//! // every vertex satisfies the exact inequality (6)
//! assert!(fine.vertices().iter().all(|&p| me.gv_slack(&other, p) >= -1e-9));
//! assert!(exact_boundary(&me, &other).unwrap().len() >= 3);
//! ```

mod boundary;
mod cell;
mod coverage;
mod frame;
mod grid;
mod heard;
mod local;
mod locational;
mod obstacles;
mod rect;

pub use boundary::{exact_boundary, BoundaryPiece, Directrix};
pub use cell::{
    guaranteed_cell, guaranteed_cells, CellApproximation, CellBuilder, ToleranceError,
    MIN_RELATIVE_TOLERANCE,
};
pub use coverage::{covering_radius, covering_radius_free, standard_cells};
pub use grid::{closest_pair_distance, PointGrid};
pub use heard::{Heard, Leash};
pub use local::Neighbourhood;
pub use locational::{free_moments, lloyd, locational_cost};
pub use obstacles::{ObstacleError, Obstacles, CLEARANCE, MAX_OBSTACLE_VERTICES};
pub use rect::UncertainRect;

/// Fewer sites (or agents) than this are done on the caller's thread, more in parallel on
/// rayon's current pool; the results are the same to the bit either way.
pub const PARALLEL_FROM: usize = 16;
