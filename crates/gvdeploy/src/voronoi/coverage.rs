//! How well a fleet covers its workspace: the **covering radius**, the largest distance from a
//! point of the workspace to the nearest agent, `max_{x ∈ W} min_i ‖x − p_i‖`. It is attained in
//! some agent's (standard) Voronoi cell clipped to `W`, at a vertex of that convex polygon, so
//! it is the largest distance from an agent to a vertex of its clipped Voronoi cell. Each cell
//! is clipped by the bisectors of the agents around it, nearest rings of a grid first, until no
//! unvisited agent can cut it (one farther than twice the cell's radius cannot): about O(N).

use super::grid::PointGrid;
use crate::geometry::{segment_crossing, ConvexPolygon, HalfPlane, Vec2};
use rayon::prelude::*;

/// The covering radius of `sites` in `workspace`; `None` without a finite site.
pub fn covering_radius(workspace: &ConvexPolygon, sites: &[Vec2]) -> Option<f64> {
    covering_radius_free(workspace, &[], sites)
}

/// The covering radius of `sites` over the free area, `workspace` minus the interiors of
/// `obstacles` (convex): `max_{x free} min_i ‖x − p_i‖`. In a site's clipped Voronoi cell the
/// distance is convex, so its largest value over the cell's free part is at a corner of that
/// part: a vertex of the cell outside every obstacle, a vertex of an obstacle inside the cell
/// and outside the others, or a crossing of the cell's edges with an obstacle's. Equal to
/// [`covering_radius`] without obstacles.
pub fn covering_radius_free(
    workspace: &ConvexPolygon,
    obstacles: &[ConvexPolygon],
    sites: &[Vec2],
) -> Option<f64> {
    let finite: Vec<Vec2> = sites
        .iter()
        .copied()
        .filter(|p| p.x.is_finite() && p.y.is_finite())
        .collect();
    if finite.is_empty() || workspace.is_empty() {
        return None;
    }
    let cells = standard_cells(workspace, &finite);
    let mut worst = 0.0f64;
    for (cell, &p) in cells.iter().zip(&finite) {
        worst = worst.max(if obstacles.is_empty() {
            farthest_vertex(cell, p)
        } else {
            free_radius(cell, p, obstacles)
        });
    }
    Some(worst)
}

fn farthest_vertex(cell: &ConvexPolygon, p: Vec2) -> f64 {
    (cell.vertices().iter().map(|v| (v - p).norm())).fold(0.0, f64::max)
}

/// The (standard) Voronoi cells of `sites` (finite) clipped to `workspace`, in their order:
/// each clipped by the bisectors of the sites around it, nearest rings of a grid first, until
/// no unvisited site can cut it. A site equal to another gets the cell as if alone with it.
pub fn standard_cells(workspace: &ConvexPolygon, sites: &[Vec2]) -> Vec<ConvexPolygon> {
    if sites.is_empty() {
        return Vec::new();
    }
    let size = (workspace.area() / sites.len() as f64).sqrt().max(1e-9);
    let mut grid = PointGrid::new();
    grid.rebuild(sites, size);
    let cell = |(ring, scratch): &mut (Vec<u32>, Vec<Vec2>), i: usize| {
        standard_cell(workspace, sites, &grid, i, ring, scratch)
    };
    if sites.len() < super::PARALLEL_FROM {
        let mut buffers = (Vec::new(), Vec::new());
        (0..sites.len()).map(|i| cell(&mut buffers, i)).collect()
    } else {
        (0..sites.len())
            .into_par_iter()
            .map_init(|| (Vec::new(), Vec::new()), cell)
            .collect()
    }
}

/// Site `i`'s cell (see [`standard_cells`]).
fn standard_cell(
    workspace: &ConvexPolygon,
    sites: &[Vec2],
    grid: &PointGrid,
    i: usize,
    ring: &mut Vec<u32>,
    scratch: &mut Vec<Vec2>,
) -> ConvexPolygon {
    let p = sites[i];
    let mut cell = workspace.clone();
    let mut rho = farthest_vertex(&cell, p);
    for r in 0..=grid.max_ring(p) {
        if cell.is_empty() || grid.unvisited_distance(r) > 2.0 * rho {
            break;
        }
        ring.clear();
        grid.ring_into(p, r, ring);
        for &j in ring.iter() {
            let q = sites[j as usize];
            if j as usize == i || q == p {
                continue;
            }
            // the half-plane of points nearer p than q
            let normal = q - p;
            let Ok(h) = HalfPlane::new(normal, normal.dot(&((p + q) * 0.5))) else {
                continue;
            };
            cell.clip_in_place(&h, scratch);
        }
        rho = farthest_vertex(&cell, p);
    }
    cell
}

/// Strictly inside a convex polygon (by more than a relative hair).
fn inside(o: &ConvexPolygon, x: Vec2) -> bool {
    o.margin(x) > 1e-12 * (1.0 + x.norm())
}

/// The largest distance from `p` to a free corner of `cell` (see [`covering_radius_free`]).
fn free_radius(cell: &ConvexPolygon, p: Vec2, obstacles: &[ConvexPolygon]) -> f64 {
    let free = |x: Vec2| !obstacles.iter().any(|o| inside(o, x));
    let mut worst = 0.0f64;
    let mut consider = |x: Vec2| {
        if free(x) {
            worst = worst.max((x - p).norm());
        }
    };
    let cv = cell.vertices();
    for &v in cv {
        consider(v);
    }
    for o in obstacles {
        for &v in o.vertices() {
            if cell.margin(v) >= 0.0 {
                consider(v);
            }
        }
        let ov = o.vertices();
        for i in 0..cv.len() {
            let (a, b) = (cv[i], cv[(i + 1) % cv.len()]);
            for j in 0..ov.len() {
                if let Some(x) = segment_crossing(a, b, ov[j], ov[(j + 1) % ov.len()]) {
                    consider(x);
                }
            }
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    /// The free area's radius against a brute force on a fine grid of the free area and of the
    /// boundaries of the workspace and the obstacles (random convex obstacles, overlapping).
    #[test]
    fn the_free_covering_radius_against_a_brute_force() {
        let mut rng = SplitMix64::new(0xF0EE);
        for case in 0..40 {
            let w = ConvexPolygon::centered_box(Vec2::zeros(), Vec2::repeat(4.0)).unwrap();
            let obstacles: Vec<ConvexPolygon> = (0..1 + case % 4)
                .map(|_| crate::geometry::random_convex(&mut rng, 3.0, 1.2, 5).intersection(&w))
                .collect();
            let sites: Vec<Vec2> = (0..1 + (rng.next_u64() % 12) as usize)
                .map(|_| Vec2::new(rng.range(-4.0, 4.0), rng.range(-4.0, 4.0)))
                .collect();
            let exact = covering_radius_free(&w, &obstacles, &sites).unwrap();
            let nearest =
                |x: Vec2| (sites.iter().map(|s| (s - x).norm())).fold(f64::INFINITY, f64::min);
            let free = |x: Vec2| obstacles.iter().all(|o| o.margin(x) <= 0.0);
            let h = 0.02;
            let mut brute = 0.0f64;
            let mut edge = |v: &[Vec2]| {
                for (k, &a) in v.iter().enumerate() {
                    let b = v[(k + 1) % v.len()];
                    let m = ((b - a).norm() / h).ceil() as usize + 1;
                    for t in 0..=m {
                        let x = a + (b - a) * (t as f64 / m as f64);
                        if w.margin(x) >= -1e-12 && free(x) {
                            brute = brute.max(nearest(x));
                        }
                    }
                }
            };
            edge(w.vertices());
            for o in &obstacles {
                edge(o.vertices());
            }
            let n = (8.0 / h) as usize;
            for a in 0..=n {
                for b in 0..=n {
                    let x = Vec2::new(-4.0 + a as f64 * h, -4.0 + b as f64 * h);
                    if free(x) {
                        brute = brute.max(nearest(x));
                    }
                }
            }
            assert!(exact >= brute - 1e-9, "case {case}: {exact} < {brute}");
            assert!(exact <= brute + h, "case {case}: {exact} > {brute} + {h}");
            let plain = covering_radius(&w, &sites).unwrap();
            assert!(exact <= plain + 1e-12);
        }
    }

    /// Against a brute force on a fine grid of the workspace and its boundary: the exact radius
    /// is at least the brute force's (its samples are points of W) and within the resolution.
    #[test]
    fn the_covering_radius_against_a_brute_force_on_random_fleets() {
        let mut rng = SplitMix64::new(0xC0BE);
        for case in 0..60 {
            let pts: Vec<Vec2> = (0..7)
                .map(|_| Vec2::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0)))
                .collect();
            let w = ConvexPolygon::from_points(&pts).unwrap();
            let n = 1 + (rng.next_u64() % 40) as usize;
            let sites: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(rng.range(-6.0, 6.0), rng.range(-6.0, 6.0)))
                .collect();
            let exact = covering_radius(&w, &sites).unwrap();
            let (lo, hi) = w.bounding_box().unwrap();
            let h = 0.02;
            let nearest = |x: Vec2| {
                sites
                    .iter()
                    .map(|s| (s - x).norm())
                    .fold(f64::INFINITY, f64::min)
            };
            // the boundary sampled too, so that every point of W is within h of a sample
            let v = w.vertices();
            let mut brute = 0.0f64;
            for (k, &a) in v.iter().enumerate() {
                let b = v[(k + 1) % v.len()];
                let m = ((b - a).norm() / h).ceil() as usize + 1;
                for t in 0..=m {
                    brute = brute.max(nearest(a + (b - a) * (t as f64 / m as f64)));
                }
            }
            let (nx, ny) = (
                ((hi.x - lo.x) / h) as usize + 1,
                ((hi.y - lo.y) / h) as usize + 1,
            );
            for a in 0..=nx {
                for b in 0..=ny {
                    let x = Vec2::new(lo.x + a as f64 * h, lo.y + b as f64 * h);
                    if w.margin(x) < 0.0 {
                        continue;
                    }
                    brute = brute.max(nearest(x));
                }
            }
            assert!(exact >= brute - 1e-9, "case {case}: {exact} < {brute}");
            assert!(exact <= brute + h, "case {case}: {exact} > {brute} + {h}");
        }
    }
}
