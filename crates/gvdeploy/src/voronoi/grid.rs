//! A uniform grid over points (the broadcast rectangles' centres, or the real positions), rebuilt
//! in O(N) by a counting sort, and visited in rings of grid cells around a query point.
//!
//! Written here rather than taken from a crate: a uniform grid with the cell size of the query
//! radius builds and queries faster than the kd-trees tried (kiddo, rstar; the figures are in
//! docs/benchmarks.md), in about a hundred lines; and the ring order is what the pruning of
//! [`CellBuilder::local_cell_into`](super::CellBuilder::local_cell_into) needs (every point
//! beyond ring `r` is at least `r · size` away).

use crate::geometry::Vec2;

/// The grid: point indices sorted by grid cell.
#[derive(Debug, Clone, Default)]
pub struct PointGrid {
    origin: Vec2,
    size: f64,
    nx: usize,
    ny: usize,
    /// `starts[c]..starts[c + 1]` are the entries of `items` in cell `c` (row-major).
    starts: Vec<u32>,
    items: Vec<u32>,
    /// Cell of each point, kept between the counting passes.
    cell_of: Vec<u32>,
}

/// The most cells the grid takes: four per point, and at most 2^24 (16 M cells, 64 MiB).
const MAX_CELLS: usize = 1 << 24;

impl PointGrid {
    /// An empty grid.
    pub fn new() -> Self {
        Self::default()
    }

    /// Re-sorts `points` into cells of side about `size` (> 0; made larger when the points'
    /// extent would need more than four cells per point). Non-finite points are put in the
    /// first cell (they are never pruned away, only visited). O(N) after the first call.
    pub fn rebuild(&mut self, points: &[Vec2], size: f64) {
        let (mut lo, mut hi) = (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY));
        for p in points.iter().filter(|p| p.x.is_finite() && p.y.is_finite()) {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        if lo.x > hi.x {
            (lo, hi) = (Vec2::zeros(), Vec2::zeros());
        }
        let extent = hi - lo;
        let cap = (4 * points.len()).clamp(1, MAX_CELLS) as f64;
        let mut size = if size.is_finite() && size > 0.0 {
            size
        } else {
            1.0
        };
        // (extent.x / size + 1)(extent.y / size + 1) <= cap
        while (extent.x / size + 1.0) * (extent.y / size + 1.0) > cap {
            size *= 2.0;
        }
        self.origin = lo;
        self.size = size;
        self.nx = (extent.x / size) as usize + 1;
        self.ny = (extent.y / size) as usize + 1;
        let cells = self.nx * self.ny;
        self.starts.clear();
        self.starts.resize(cells + 1, 0);
        self.cell_of.clear();
        for p in points {
            let c = self.cell_index(*p);
            self.cell_of.push(c as u32);
            self.starts[c + 1] += 1;
        }
        for c in 0..cells {
            self.starts[c + 1] += self.starts[c];
        }
        self.items.clear();
        self.items.resize(points.len(), 0);
        let mut fill = self.starts.clone();
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut fill[c as usize];
            self.items[*slot as usize] = i as u32;
            *slot += 1;
        }
    }

    /// The side of the grid's cells.
    pub fn cell_size(&self) -> f64 {
        self.size
    }

    /// The grid coordinates of `p`, clamped to the grid.
    fn coords(&self, p: Vec2) -> (usize, usize) {
        let g = (p - self.origin) / self.size;
        let clamp = |v: f64, n: usize| {
            if v.is_finite() && v > 0.0 {
                (v as usize).min(n - 1)
            } else {
                0
            }
        };
        (clamp(g.x, self.nx), clamp(g.y, self.ny))
    }

    fn cell_index(&self, p: Vec2) -> usize {
        let (x, y) = self.coords(p);
        y * self.nx + x
    }

    /// Before ring `r` is visited: every point not in rings `0..r` is at least this far from
    /// the query point, `(r − 1) · cell_size()` — the bound every ring search stops on.
    pub fn unvisited_distance(&self, r: usize) -> f64 {
        r.saturating_sub(1) as f64 * self.size
    }

    /// The rings needed to visit every cell from `p`'s: beyond it nothing is left.
    pub fn max_ring(&self, p: Vec2) -> usize {
        let (x, y) = self.coords(p);
        let far_x = x.max(self.nx - 1 - x);
        let far_y = y.max(self.ny - 1 - y);
        far_x.max(far_y)
    }

    /// Appends to `out` the indices of the points in ring `r` around `p`'s cell (the cells at
    /// Chebyshev distance exactly `r`). Every point not in rings `0..=r` is at least
    /// `r · cell_size()` from `p` (for `p` inside the grid's extent).
    pub fn ring_into(&self, p: Vec2, r: usize, out: &mut Vec<u32>) {
        if self.items.is_empty() {
            return;
        }
        let (cx, cy) = self.coords(p);
        let (cx, cy, r) = (cx as isize, cy as isize, r as isize);
        let (nx, ny) = (self.nx as isize, self.ny as isize);
        let mut push = |x: isize, y: isize| {
            if (0..nx).contains(&x) && (0..ny).contains(&y) {
                let c = (y * nx + x) as usize;
                let (a, b) = (self.starts[c] as usize, self.starts[c + 1] as usize);
                out.extend_from_slice(&self.items[a..b]);
            }
        };
        if r == 0 {
            push(cx, cy);
            return;
        }
        for x in cx - r..=cx + r {
            push(x, cy - r);
            push(x, cy + r);
        }
        for y in cy - r + 1..cy + r {
            push(cx - r, y);
            push(cx + r, y);
        }
    }
}

/// The smallest distance between two of `points` (∞ for fewer than two; −∞ when one is not
/// finite: a lost position counts as a collision), through `grid` rebuilt with cells of `size`:
/// O(N) for points about `size` apart.
pub fn closest_pair_distance(points: &[Vec2], grid: &mut PointGrid, size: f64) -> f64 {
    if points.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return f64::NEG_INFINITY;
    }
    grid.rebuild(points, size);
    let mut best = f64::INFINITY;
    let mut ring = Vec::new();
    for (i, &p) in points.iter().enumerate() {
        for r in 0..=grid.max_ring(p) {
            if grid.unvisited_distance(r) >= best {
                break;
            }
            ring.clear();
            grid.ring_into(p, r, &mut ring);
            for &j in ring.iter().filter(|&&j| j as usize > i) {
                best = best.min((points[j as usize] - p).norm());
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every point appears in exactly one ring, and a point outside rings `0..=r` is at least
    /// `r · size` away: checked against brute force on random points.
    #[test]
    fn rings_partition_the_points_and_bound_their_distance() {
        let mut rng = crate::rng::SplitMix64::new(12345);
        let mut next = move || rng.uniform();
        let mut grid = PointGrid::new();
        for case in 0..50 {
            let n = 1 + case * 7;
            let points: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(next() * 30.0 - 10.0, next() * 5.0))
                .collect();
            grid.rebuild(&points, 0.3 + next() * 3.0);
            let q = points[case % n];
            let mut seen = vec![0usize; n];
            let mut found = Vec::new();
            for r in 0..=grid.max_ring(q) {
                found.clear();
                grid.ring_into(q, r, &mut found);
                for &i in &found {
                    seen[i as usize] += 1;
                    let d = (points[i as usize] - q).amax();
                    assert!(d >= (r as f64 - 1.0) * grid.cell_size() - 1e-9);
                }
            }
            assert!(seen.iter().all(|&s| s == 1), "case {case}");
            let mut brute = f64::INFINITY;
            for i in 0..n {
                for j in i + 1..n {
                    brute = brute.min((points[i] - points[j]).norm());
                }
            }
            let mut g = PointGrid::new();
            assert_eq!(
                closest_pair_distance(&points, &mut g, 0.7),
                brute,
                "case {case}"
            );
        }
    }
}
