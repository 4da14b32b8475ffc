//! The Chebyshev centre of a convex polygon: the centre of its largest inscribed disc, LP (20).
//!
//! `max ρ s.t. n_iᵀ x + ρ <= θ_i` (unit normals) is solved exactly, not iteratively: the disc
//! centre is the last point of the polygon's straight skeleton. All edges move inwards at unit
//! speed; an edge vanishes when the offset lines of it and its two neighbours meet (a 3×3 linear
//! system); removing vanished edges one by one until three remain leaves the lines whose common
//! point is the optimum. O(n²) for n edges with no allocation once the buffers have grown, which
//! beats a general LP solver by far on cells of a few dozen edges.
//!
//! The optimum is not unique when two parallel edges bind (any rectangle-like cell has a segment of
//! optimal centres): the *midpoint* of that segment is returned, a deterministic choice that moves
//! continuously with the cell, so agents do not jitter between ends of the segment.
//!
//! ```
//! use gvdeploy::chebyshev::chebyshev_center;
//! use gvdeploy::geometry::{ConvexPolygon, Vec2};
//!
//! let strip = ConvexPolygon::rectangle(Vec2::new(0.0, 0.0), Vec2::new(6.0, 2.0)).unwrap();
//! let ball = chebyshev_center(&strip).unwrap();
//! assert_eq!(ball.radius, 1.0);
//! assert!((ball.center - Vec2::new(3.0, 1.0)).norm() < 1e-12); // the middle of the segment of centres
//! ```

use crate::geometry::{ConvexPolygon, HalfPlane, Vec2};

/// Centre and radius of the largest disc inside a polygon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChebyshevBall {
    /// The Chebyshev centre.
    pub center: Vec2,
    /// The radius of the largest inscribed disc.
    pub radius: f64,
}

/// Reusable buffers for [`chebyshev_center`].
#[derive(Debug, Default, Clone)]
pub struct ChebyshevSolver {
    lines: Vec<HalfPlane>,
    time: Vec<f64>,
    prev: Vec<usize>,
    next: Vec<usize>,
}

/// The Chebyshev centre and radius of `poly`; `None` for the empty polygon. For a point or a
/// segment the radius is 0 and the centre the point or the segment's midpoint.
pub fn chebyshev_center(poly: &ConvexPolygon) -> Option<ChebyshevBall> {
    ChebyshevSolver::default().solve(poly)
}

impl ChebyshevSolver {
    /// See [`chebyshev_center`].
    pub fn solve(&mut self, poly: &ConvexPolygon) -> Option<ChebyshevBall> {
        let v = poly.vertices();
        match v.len() {
            0 => return None,
            1 => {
                return Some(ChebyshevBall {
                    center: v[0],
                    radius: 0.0,
                })
            }
            2 => {
                return Some(ChebyshevBall {
                    center: 0.5 * (v[0] + v[1]),
                    radius: 0.0,
                })
            }
            _ => {}
        }
        self.lines.clear();
        self.lines.extend(poly.halfplanes());
        let n = self.lines.len();
        self.prev.clear();
        self.next.clear();
        self.prev.extend((0..n).map(|i| (i + n - 1) % n));
        self.next.extend((0..n).map(|i| (i + 1) % n));
        self.time.clear();
        for i in 0..n {
            let t = self.collapse(self.prev[i], i, self.next[i]).2;
            self.time.push(t);
        }
        let mut alive = n;
        let mut head = 0;
        while alive > 3 {
            // the edge that vanishes first; removing it leaves the skeleton of the rest
            let mut i = head;
            let mut best = head;
            for _ in 0..alive {
                if self.time[i] < self.time[best] {
                    best = i;
                }
                i = self.next[i];
            }
            let (p, q) = (self.prev[best], self.next[best]);
            self.next[p] = q;
            self.prev[q] = p;
            self.time[best] = f64::INFINITY;
            head = q;
            alive -= 1;
            self.time[p] = self.collapse(self.prev[p], p, q).2;
            self.time[q] = self.collapse(p, q, self.next[q]).2;
        }
        let (a, b, c) = (head, self.next[head], self.next[self.next[head]]);
        let (x, y, r) = self.collapse(a, b, c);
        let center = self.midpoint_of_optimal_segment(Vec2::new(x, y), r, poly);
        Some(ChebyshevBall {
            center,
            radius: r.max(0.0),
        })
    }

    /// Solves `n_jᵀ x + t = θ_j` for the three lines (Cramer's rule).
    fn collapse(&self, a: usize, b: usize, c: usize) -> (f64, f64, f64) {
        let (la, lb, lc) = (&self.lines[a], &self.lines[b], &self.lines[c]);
        let m = [
            [la.normal().x, la.normal().y, 1.0],
            [lb.normal().x, lb.normal().y, 1.0],
            [lc.normal().x, lc.normal().y, 1.0],
        ];
        let rhs = [la.offset(), lb.offset(), lc.offset()];
        let det3 = |m: &[[f64; 3]; 3]| {
            m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
        };
        let d = det3(&m);
        if d.abs() < 1e-300 {
            return (f64::NAN, f64::NAN, f64::INFINITY);
        }
        let mut sol = [0.0; 3];
        for (k, s) in sol.iter_mut().enumerate() {
            let mut mk = m;
            for r in 0..3 {
                mk[r][k] = rhs[r];
            }
            *s = det3(&mk) / d;
        }
        (sol[0], sol[1], sol[2])
    }

    /// Where two antiparallel edges bind, the optimal centres form a segment perpendicular to
    /// them: move to its midpoint.
    fn midpoint_of_optimal_segment(&self, c: Vec2, r: f64, poly: &ConvexPolygon) -> Vec2 {
        let tol = 1e-9 * poly.scale();
        let slack = |h: &HalfPlane| h.offset() - r - h.normal().dot(&c);
        let tight = |h: &HalfPlane| slack(h) <= tol;
        let mut dir = None;
        'outer: for (i, hi) in self.lines.iter().enumerate() {
            if !tight(hi) {
                continue;
            }
            for hj in &self.lines[i + 1..] {
                if tight(hj) && hi.normal().dot(&hj.normal()) < -1.0 + 1e-12 {
                    dir = Some(Vec2::new(-hi.normal().y, hi.normal().x));
                    break 'outer;
                }
            }
        }
        let Some(d) = dir else { return c };
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for h in &self.lines {
            let nd = h.normal().dot(&d);
            let s = slack(h).max(0.0);
            if nd > 1e-12 {
                hi = hi.min(s / nd);
            } else if nd < -1e-12 {
                lo = lo.max(s / nd);
            }
        }
        if lo.is_finite() && hi.is_finite() && hi >= lo {
            c + d * (0.5 * (lo + hi))
        } else {
            c
        }
    }
}
