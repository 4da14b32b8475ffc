//! Guaranteed Voronoi (GV) cells of uncertain rectangles, Section II of the paper.
//!
//! * [`UncertainRect`] — an agent's uncertain rectangle `R_α = {x̄_α} ⊕ R0_α`, (3), with the
//!   farthest- and nearest-point distances (9) and (10);
//! * [`exact_boundary`] — the exact boundary of `H_αβ` as straight and parabolic pieces;
//! * [`guaranteed_cell`] — the safe inner polygonal approximation of `V^g_α` (6).

mod boundary;
mod cell;
mod rect;

pub use boundary::{exact_boundary, BoundaryPiece, Directrix};
pub use cell::{guaranteed_cell, guaranteed_cells, CellApproximation, CellBuilder};
pub use rect::UncertainRect;
