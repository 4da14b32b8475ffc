//! The locational (coverage) cost of a configuration (Cortés, Martínez, Karataş, Bullo 2004):
//! `H(x, t) = ∫_free min_i ‖q − x_i‖² φ(q, t) dq = Σ_i ∫_{V_i ∩ free} ‖q − x_i‖² φ`, over the
//! standard Voronoi cells `V_i` of the positions clipped to the workspace, the free area being
//! the workspace minus the obstacles; and Lloyd's iteration, the centralised reference that
//! moves every site to the φ-weighted centroid of its cell's free part.
//!
//! A cell's free part may be non-convex: its integrals are the cell's minus the obstacles', by
//! inclusion–exclusion over the obstacles that meet it (each intersection convex), so obstacles
//! that overlap are counted once.

use super::coverage::standard_cells;
use crate::density::{Density, Moments};
use crate::geometry::{ConvexPolygon, Vec2};
use rayon::prelude::*;

/// The moments about `origin` of `φ(·, t)` over `cell` minus the union of `obstacles`.
pub fn free_moments(
    cell: &ConvexPolygon,
    obstacles: &[ConvexPolygon],
    density: &Density,
    t: f64,
    origin: Vec2,
) -> Moments {
    let mut m = density.moments(cell, t, origin);
    if obstacles.is_empty() {
        return m;
    }
    let meeting: Vec<&ConvexPolygon> = (obstacles.iter())
        .filter(|o| !cell.is_disjoint_from(o))
        .collect();
    // Σ over non-empty subsets S of (−1)^{|S|+1} ∫_{cell ∩ ⋂S}, pruned where empty
    let mut stack: Vec<(ConvexPolygon, usize, bool)> = Vec::new();
    for (k, o) in meeting.iter().enumerate() {
        stack.push((cell.intersection(o), k + 1, true));
    }
    while let Some((part, next, odd)) = stack.pop() {
        if part.is_empty() || part.area() <= 0.0 {
            continue;
        }
        let pm = density.moments(&part, t, origin);
        if odd {
            m -= pm;
        } else {
            m += pm;
        }
        for (k, o) in meeting.iter().enumerate().skip(next) {
            stack.push((part.intersection(o), k + 1, !odd));
        }
    }
    m
}

/// `H(sites, t)` over `workspace` minus `obstacles`; `None` without a finite site.
pub fn locational_cost(
    workspace: &ConvexPolygon,
    obstacles: &[ConvexPolygon],
    density: &Density,
    t: f64,
    sites: &[Vec2],
) -> Option<f64> {
    let finite: std::borrow::Cow<[Vec2]> =
        if sites.iter().all(|p| p.x.is_finite() && p.y.is_finite()) {
            std::borrow::Cow::Borrowed(sites)
        } else {
            (sites.iter().copied())
                .filter(|p| p.x.is_finite() && p.y.is_finite())
                .collect()
        };
    if finite.is_empty() || workspace.is_empty() {
        return None;
    }
    let cells = standard_cells(workspace, &finite);
    let second =
        |(c, &p): (&ConvexPolygon, &Vec2)| free_moments(c, obstacles, density, t, p).second;
    // summed in the sites' order whatever the threads, so that the cost is the same to the bit
    let cost = if finite.len() < super::PARALLEL_FROM {
        cells.iter().zip(finite.iter()).map(second).sum()
    } else {
        let parts: Vec<f64> = (cells.par_iter().zip(finite.par_iter()))
            .map(second)
            .collect();
        parts.iter().sum()
    };
    Some(cost)
}

/// Lloyd's iteration from `start` at time `t`: each site to the centroid of its cell's free
/// part (a site whose part holds no mass stays), until no site moves more than `tolerance` or
/// after `iterations`; the sites reached.
pub fn lloyd(
    workspace: &ConvexPolygon,
    obstacles: &[ConvexPolygon],
    density: &Density,
    t: f64,
    start: &[Vec2],
    iterations: usize,
    tolerance: f64,
) -> Vec<Vec2> {
    let mut sites: Vec<Vec2> = start.to_vec();
    for _ in 0..iterations {
        let cells = standard_cells(workspace, &sites);
        let mut moved = 0.0f64;
        for (cell, site) in cells.iter().zip(sites.iter_mut()) {
            let m = free_moments(cell, obstacles, density, t, *site);
            if let Some(c) = m.centroid(*site) {
                moved = moved.max((c - *site).norm());
                *site = c;
            }
        }
        if moved <= tolerance {
            break;
        }
    }
    sites
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::density::Gaussian;
    use crate::rng::SplitMix64;
    use nalgebra::Matrix2;

    fn mixture(rng: &mut SplitMix64, k: usize) -> Density {
        let features = (0..k)
            .map(|_| {
                let s = rng.range(0.5, 2.0);
                Gaussian {
                    mean: Vec2::new(rng.range(-4.0, 4.0), rng.range(-4.0, 4.0)),
                    covariance: Matrix2::new(s * s, 0.0, 0.0, s * s),
                    weight: rng.range(0.5, 2.0),
                    velocity: Vec2::zeros(),
                }
            })
            .collect();
        Density::Gaussians {
            floor: 0.01,
            features,
        }
    }

    /// The cost against a brute force: every point of a fine grid of the free area, its squared
    /// distance to the nearest site, weighted (random mixtures, sites, overlapping obstacles).
    #[test]
    fn the_cost_matches_a_fine_grid_to_one_percent() {
        let mut rng = SplitMix64::new(0xC057);
        let w = ConvexPolygon::centered_box(Vec2::zeros(), Vec2::repeat(5.0)).unwrap();
        for case in 0..12 {
            let d = mixture(&mut rng, 1 + case % 4);
            let obstacles: Vec<ConvexPolygon> = (0..case % 3)
                .map(|_| crate::geometry::random_convex(&mut rng, 3.0, 1.5, 5).intersection(&w))
                .collect();
            let sites: Vec<Vec2> = (0..2 + case % 9)
                .map(|_| Vec2::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0)))
                .collect();
            let cost = locational_cost(&w, &obstacles, &d, 0.0, &sites).unwrap();
            let h = 0.01;
            let mut brute = 0.0;
            for i in 0..1000 {
                for j in 0..1000 {
                    let q = Vec2::new(-5.0 + (i as f64 + 0.5) * h, -5.0 + (j as f64 + 0.5) * h);
                    if obstacles.iter().any(|o| o.contains(q)) {
                        continue;
                    }
                    let near = (sites.iter().map(|s| (s - q).norm_squared()))
                        .fold(f64::INFINITY, f64::min);
                    brute += near * d.value(q, 0.0) * h * h;
                }
            }
            assert!(
                (cost - brute).abs() <= 0.01 * brute,
                "case {case}: {cost} against {brute}"
            );
        }
    }

    #[test]
    fn lloyd_lowers_the_cost_to_a_centroidal_configuration() {
        let mut rng = SplitMix64::new(0x110D);
        let w = ConvexPolygon::centered_box(Vec2::zeros(), Vec2::repeat(5.0)).unwrap();
        for _ in 0..10 {
            let d = mixture(&mut rng, 3);
            let start: Vec<Vec2> = (0..6)
                .map(|_| Vec2::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0)))
                .collect();
            let before = locational_cost(&w, &[], &d, 0.0, &start).unwrap();
            let end = lloyd(&w, &[], &d, 0.0, &start, 500, 1e-7);
            let after = locational_cost(&w, &[], &d, 0.0, &end).unwrap();
            assert!(after <= before + 1e-12, "{after} > {before}");
            // centroidal: each site at its cell's centroid
            for (cell, s) in standard_cells(&w, &end).iter().zip(&end) {
                let c = d.centroid(cell, 0.0).unwrap();
                assert!((c - s).norm() < 1e-5, "{c} {s}");
            }
        }
    }
}
