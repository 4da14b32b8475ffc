//! The GV cell from the agent's neighbourhood only: far agents pruned exactly, and optionally a
//! limited communication range.
//!
//! **Pruning.** Let `C` be the current cell of agent `i` (it only shrinks as half-planes are
//! clipped) and `ρ = max_{v ∈ C} |v − c_i|`, so `C` lies in the disc of radius `ρ` about the
//! centre `c_i` of `R_i`; `‖h‖` is a rectangle's half-diagonal. If
//! `|c_j − c_i| ≥ 2ρ + ‖h_i‖ + ‖h_j‖`, then for every `q ∈ C`:
//!
//! ```text
//! max dist(q, R_i) ≤ |q − c_i| + ‖h_i‖ ≤ ρ + ‖h_i‖ ≤ |c_j − c_i| − ρ − ‖h_j‖
//!                  ≤ |c_j − q| − ‖h_j‖ ≤ min dist(q, R_j),
//! ```
//!
//! so `C ⊆ H_ij` (6): agent `j` cannot cut the exact cell, and is skipped. The result is inside
//! the exact GV cell (every skipped half-plane contains it; every clipped one is the usual inner
//! approximation) and contains the all-pairs cell (fewer clips). The test holds in any order;
//! candidates come ring by ring from a [`PointGrid`], nearest rings first so that `ρ` falls
//! fast, and the search stops once every unvisited centre is farther than
//! `2ρ + ‖h_i‖ + h_max`.
//!
//! **Limited range** (the limited-range Voronoi partitions of Cortés, Martínez and Bullo,
//! "Spatially-distributed coverage optimization and control with limited-range interactions",
//! ESAIM: COCV 11 (2005), carried to guaranteed cells). An agent that hears only the broadcasts
//! within `R` of its centre intersects its cell with the disc of radius
//! `r = (R − ‖h_i‖ − h_max)/2` about `c_i` (an inscribed polygon: inside the disc), with `h_max` a
//! fleet-wide bound on half-diagonals. Then `ρ ≤ r`, and an agent beyond range has
//! `|c_j − c_i| > R = 2r + ‖h_i‖ + h_max ≥ 2ρ + ‖h_i‖ + ‖h_j‖`: by the test above it cannot cut,
//! so the cell is still inside the exact cell and the cells stay pairwise disjoint.

use super::boundary::inner_halfplanes;
use super::cell::CellApproximation;
use super::grid::PointGrid;
use super::{CellBuilder, UncertainRect};
use crate::geometry::{ConvexPolygon, HalfPlane, Vec2};

/// Sides of the polygon inscribed in the range disc.
const DISC_SIDES: usize = 16;

/// What an agent's local cell is built from: every broadcast (in fleet order), a grid over their
/// centres, the fleet-wide bound `h_max` on half-diagonals and the communication range.
#[derive(Debug, Clone, Copy)]
pub struct Neighbourhood<'a> {
    /// The broadcasts, in fleet order (the agent's own among them).
    pub rects: &'a [UncertainRect],
    /// A grid over the broadcasts' centres ([`PointGrid::rebuild`] with them).
    pub grid: &'a PointGrid,
    /// A bound on every half-diagonal `‖h_j‖` (the largest among `rects` at least).
    pub h_max: f64,
    /// Communication range: only broadcasts whose centre is within it are used. `None`:
    /// unlimited.
    pub range: Option<f64>,
}

impl Neighbourhood<'_> {
    /// The largest half-diagonal among `rects`.
    pub fn largest_half_diagonal(rects: &[UncertainRect]) -> f64 {
        rects
            .iter()
            .map(|r| r.half_extent().norm())
            .fold(0.0, f64::max)
    }
}

/// `max_{v ∈ C} |v − c|`.
fn radius_about(cell: &ConvexPolygon, c: Vec2) -> f64 {
    let far = cell.vertices().iter().map(|v| (v - c).norm_squared());
    far.fold(0.0, f64::max).sqrt()
}

/// Whether `j` at distance `d` provably cannot cut a cell of radius `rho` (see the module): with
/// a relative margin, so that rounding never prunes one that could.
fn cannot_cut(d: f64, rho: f64, h_i: f64, h_j: f64) -> bool {
    d >= (2.0 * rho + h_i + h_j) * (1.0 + 1e-12) + 1e-12
}

impl CellBuilder {
    /// Writes into `out` the GV cell of agent `me` of the neighbourhood, pruned exactly and,
    /// with a range, limited to it (see the module). Inside the exact GV cell (6); without a
    /// range, it contains the all-pairs cell of [`cell_into`](Self::cell_into).
    pub fn local_cell_into(
        &mut self,
        workspace: &ConvexPolygon,
        me: usize,
        hood: &Neighbourhood<'_>,
        approximation: CellApproximation,
        out: &mut ConvexPolygon,
    ) {
        out.vertices.clear();
        out.vertices.extend_from_slice(workspace.vertices());
        let (Some(window), Some(own)) = (workspace.bounding_box(), hood.rects.get(me)) else {
            out.vertices.clear();
            return;
        };
        let (c, h_i) = (own.center(), own.half_extent().norm());
        if let Some(range) = hood.range {
            let r = 0.5 * (range - h_i - hood.h_max);
            if r.is_nan() || r <= 0.0 {
                out.vertices.clear();
                return;
            }
            self.clip_to_disc(c, r, out);
        }
        let tol = approximation.effective(window);
        let mut rho = radius_about(out, c);
        let mut scratch = std::mem::take(&mut self.local);
        for ring in 0..=hood.grid.max_ring(c) {
            let unvisited = hood.grid.unvisited_distance(ring);
            if out.is_empty() || cannot_cut(unvisited, rho, h_i, hood.h_max) {
                break;
            }
            scratch.ring.clear();
            hood.grid.ring_into(c, ring, &mut scratch.ring);
            scratch.sorted.clear();
            let dist = |j: u32| (hood.rects[j as usize].center() - c).norm();
            let candidates = scratch.ring.iter().filter(|&&j| j as usize != me);
            scratch.sorted.extend(candidates.map(|&j| (dist(j), j)));
            scratch
                .sorted
                .sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            for &(d, j) in &scratch.sorted {
                if hood.range.is_some_and(|range| d.is_nan() || d > range) {
                    continue; // not heard
                }
                let beta = &hood.rects[j as usize];
                if cannot_cut(d, rho, h_i, beta.half_extent().norm()) {
                    continue;
                }
                let buf = &mut self.scratch;
                let clip = |h| out.clip_in_place(&h, buf);
                if !inner_halfplanes(own, beta, tol, window, clip) || out.is_empty() {
                    out.vertices.clear();
                    self.local = scratch;
                    return;
                }
                rho = radius_about(out, c);
            }
        }
        self.local = scratch;
    }

    /// Clips `out` to the regular polygon inscribed in the disc of radius `r` about `c`.
    fn clip_to_disc(&mut self, c: Vec2, r: f64, out: &mut ConvexPolygon) {
        let step = std::f64::consts::TAU / DISC_SIDES as f64;
        // the inscribed polygon's edges are at distance r cos(step / 2), normals mid-way
        let apothem = r * (0.5 * step).cos();
        for k in 0..DISC_SIDES {
            let a = (k as f64 + 0.5) * step;
            let n = Vec2::new(a.cos(), a.sin());
            let h = HalfPlane::from_unit(n, n.dot(&c) + apothem);
            out.clip_in_place(&h, &mut self.scratch);
        }
    }
}
