//! The exact boundary of `H_αβ` and its safe polygonal inner approximations.
//!
//! Two disjoint axis-aligned rectangles are separated along an axis `s` (the one with the larger
//! gap). In a frame `(u, w)` with `u = σ p_s` growing towards β and `w = p_t`, the function
//! `f = max‖p−y‖² − min‖p−z‖²` of (9)–(10) has `∂f/∂u = 2 (z*_u − y*_u) >= gap > 0`, so the
//! boundary `f = 0` is the graph `u = s(w)` of a concave function (H_αβ is convex) and
//! `H_αβ = { u <= s(w) }`. The farthest vertex of R_α changes where p crosses the lines through
//! c_α, the nearest feature of R_β where p crosses its edge lines; between those *nodes* the
//! boundary is one bisector segment or one parabolic arc, each in closed form. Nodes are the three
//! `w` lines and the `w` where `s(w)` crosses the three `u` lines (closed form again). Beyond the
//! outermost nodes the nearest feature of R_β is a vertex, so both ends are straight rays.
//!
//! Chords between points of the graph of a concave function lie below it, so every polygonal
//! boundary built here from exact boundary points is inside H_αβ: the cells are guaranteed.

use super::UncertainRect;
use crate::geometry::{HalfPlane, Vec2};

/// The directrix of a parabolic piece: the line through `point` with unit `direction`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Directrix {
    pub point: Vec2,
    pub direction: Vec2,
}

/// One piece of the exact boundary of `H_αβ`, in the plane's coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BoundaryPiece {
    /// Part of the bisector of a vertex of R_α and a vertex of R_β.
    Segment { a: Vec2, b: Vec2 },
    /// Part of the parabola of points equidistant from `focus` (a vertex of R_α) and `directrix`
    /// (the line of an edge of R_β), from `a` to `b`.
    Parabola {
        focus: Vec2,
        directrix: Directrix,
        a: Vec2,
        b: Vec2,
    },
    /// An unbounded bisector ray from `origin` along the unit `direction`.
    Ray { origin: Vec2, direction: Vec2 },
}

impl BoundaryPiece {
    /// Points along the piece, at most `step` apart along the directrix for arcs, `length` long
    /// for rays: for drawing.
    pub fn sample(&self, step: f64, length: f64) -> Vec<Vec2> {
        match *self {
            BoundaryPiece::Segment { a, b } => vec![a, b],
            BoundaryPiece::Ray { origin, direction } => vec![origin, origin + direction * length],
            BoundaryPiece::Parabola {
                focus,
                directrix,
                a,
                b,
            } => {
                let t = directrix.direction;
                let foot = directrix.point + t * (focus - directrix.point).dot(&t);
                let nvec = focus - foot;
                let h = nvec.norm();
                let n = nvec / h;
                let (xa, xb) = ((a - foot).dot(&t), (b - foot).dot(&t));
                let k = (((xb - xa).abs() / step.max(1e-9)).ceil() as usize).clamp(1, 10_000);
                (0..=k)
                    .map(|i| {
                        let xi = xa + (xb - xa) * i as f64 / k as f64;
                        foot + t * xi + n * ((xi * xi + h * h) / (2.0 * h))
                    })
                    .collect()
            }
        }
    }
}

/// The exact boundary of `H_αβ` as pieces ordered along it, starting and ending with a ray.
/// `None` when the rectangles intersect (then `H_αβ` is empty).
pub fn exact_boundary(alpha: &UncertainRect, beta: &UncertainRect) -> Option<Vec<BoundaryPiece>> {
    let pair = Pair::new(alpha, beta)?;
    let mut nodes = [0.0; MAX_NODES];
    let n = pair.nodes(&mut nodes);
    let nodes = &nodes[..n];
    let mut pieces = Vec::with_capacity(n + 1);
    let d = pair.ray_length(nodes);
    let first = pair.point(nodes[0]);
    let before = pair.point(nodes[0] - d);
    pieces.push(BoundaryPiece::Ray {
        origin: first,
        direction: (before - first).normalize(),
    });
    for k in 0..n - 1 {
        let (wa, wb) = (nodes[k], nodes[k + 1]);
        let (a, b) = (pair.point(wa), pair.point(wb));
        pieces.push(match pair.kind(0.5 * (wa + wb)) {
            Kind::Straight => BoundaryPiece::Segment { a, b },
            Kind::Parabola {
                focus_uw,
                directrix_along_w,
                e,
            } => {
                let focus = pair.to_xy(focus_uw.0, focus_uw.1);
                // a directrix `u = e` runs along w; a directrix `w = e` runs along u
                let (point, direction) = if directrix_along_w {
                    (pair.to_xy(e, 0.0), pair.to_xy(0.0, 1.0))
                } else {
                    (pair.to_xy(0.0, e), pair.to_xy(1.0, 0.0))
                };
                BoundaryPiece::Parabola {
                    focus,
                    directrix: Directrix { point, direction },
                    a,
                    b,
                }
            }
        });
    }
    let last = pair.point(nodes[n - 1]);
    let after = pair.point(nodes[n - 1] + d);
    pieces.push(BoundaryPiece::Ray {
        origin: last,
        direction: (after - last).normalize(),
    });
    Some(pieces)
}

/// Calls `emit` with the half-planes whose intersection is the inner approximation `H̃_αβ`:
/// with `tolerance = None` the paper's (every maximal run of arcs replaced by one chord), with
/// `Some(tol)` every arc split into chords whose gap to the arc is at most `tol`. Returns `false`
/// (and emits nothing) when the rectangles intersect, i.e. `H_αβ` is empty.
pub(crate) fn inner_halfplanes(
    alpha: &UncertainRect,
    beta: &UncertainRect,
    tolerance: Option<f64>,
    mut emit: impl FnMut(HalfPlane),
) -> bool {
    let Some(pair) = Pair::new(alpha, beta) else {
        return false;
    };
    let mut nodes = [0.0; MAX_NODES];
    let n = pair.nodes(&mut nodes);
    let nodes = &nodes[..n];
    let d = pair.ray_length(nodes);
    // the left ray
    let mut prev = (nodes[0], pair.s(nodes[0]));
    let start = (nodes[0] - d, pair.s(nodes[0] - d));
    emit(pair.halfplane(start, prev));
    let mut run_open = false; // inside a run of arcs whose chord starts at `prev`
    for k in 0..n - 1 {
        let (wa, wb) = (nodes[k], nodes[k + 1]);
        let kind = pair.kind(0.5 * (wa + wb));
        let end = (wb, pair.s(wb));
        match (kind, tolerance) {
            (Kind::Straight, _) => {
                if run_open {
                    // close the pending chord at the start of this segment
                    let here = (wa, pair.s(wa));
                    emit(pair.halfplane(prev, here));
                    prev = here;
                    run_open = false;
                }
                emit(pair.halfplane(prev, end));
                prev = end;
            }
            (Kind::Parabola { .. }, None) => run_open = true,
            (
                Kind::Parabola {
                    focus_uw,
                    directrix_along_w,
                    e,
                },
                Some(tol),
            ) => {
                let start_pt = (wa, pair.s(wa));
                pair.arc_chords(
                    start_pt,
                    end,
                    focus_uw,
                    directrix_along_w,
                    e,
                    tol,
                    &mut emit,
                );
                prev = end;
            }
        }
    }
    let last = (nodes[n - 1], pair.s(nodes[n - 1]));
    if run_open {
        emit(pair.halfplane(prev, last));
    }
    emit(pair.halfplane(last, (nodes[n - 1] + d, pair.s(nodes[n - 1] + d))));
    true
}

const MAX_NODES: usize = 16;

#[derive(Debug, Clone, Copy)]
enum Kind {
    Straight,
    /// Focus `(u, w)`; directrix `u = e` (runs along w) or `w = e` (runs along u).
    Parabola {
        focus_uw: (f64, f64),
        directrix_along_w: bool,
        e: f64,
    },
}

/// A pair (α, β) in the separating frame `(u, w)`.
struct Pair {
    s: usize,
    t: usize,
    sigma: f64,
    /// α: centre and half-extents in the frame.
    cu: f64,
    cw: f64,
    au: f64,
    aw: f64,
    /// β: centre and half-extents in the frame.
    du: f64,
    dw: f64,
    bu: f64,
    bw: f64,
    scale: f64,
}

impl Pair {
    fn new(alpha: &UncertainRect, beta: &UncertainRect) -> Option<Self> {
        let gap = |i: usize| {
            (beta.center[i] - alpha.center[i]).abs() - alpha.half_extent[i] - beta.half_extent[i]
        };
        let (gx, gy) = (gap(0), gap(1));
        if gx <= 0.0 && gy <= 0.0 {
            return None;
        }
        let (s, t) = if gx >= gy { (0, 1) } else { (1, 0) };
        let sigma = if beta.center[s] >= alpha.center[s] {
            1.0
        } else {
            -1.0
        };
        let scale = [
            alpha.center,
            beta.center,
            alpha.half_extent,
            beta.half_extent,
        ]
        .iter()
        .fold(1.0_f64, |m, v| m.max(v.x.abs()).max(v.y.abs()));
        Some(Self {
            s,
            t,
            sigma,
            cu: sigma * alpha.center[s],
            cw: alpha.center[t],
            au: alpha.half_extent[s],
            aw: alpha.half_extent[t],
            du: sigma * beta.center[s],
            dw: beta.center[t],
            bu: beta.half_extent[s],
            bw: beta.half_extent[t],
            scale,
        })
    }

    fn to_xy(&self, u: f64, w: f64) -> Vec2 {
        let mut p = Vec2::zeros();
        p[self.s] = self.sigma * u;
        p[self.t] = w;
        p
    }

    fn point(&self, w: f64) -> Vec2 {
        self.to_xy(self.s(w), w)
    }

    /// The far and near squared distances' contributions along w: `far_w² − near_w²`.
    #[inline]
    fn k_w(&self, w: f64) -> f64 {
        let far = (w - self.cw).abs() + self.aw;
        let near = ((w - self.dw).abs() - self.bw).max(0.0);
        far * far - near * near
    }

    /// The same along u.
    #[inline]
    fn k_u(&self, u: f64) -> f64 {
        let far = (u - self.cu).abs() + self.au;
        let near = ((u - self.du).abs() - self.bu).max(0.0);
        far * far - near * near
    }

    /// The boundary `u = s(w)`: the root of the increasing `u -> f(u, w)`, in closed form on the
    /// interval between the `u` lines where it lies.
    #[inline]
    fn s(&self, w: f64) -> f64 {
        let k = self.k_w(w);
        let (elo, ehi) = (self.du - self.bu, self.du + self.bu);
        if self.k_u(self.cu) + k >= 0.0 {
            linear_root(self.cu + self.au, elo, k)
        } else if self.k_u(elo) + k >= 0.0 {
            linear_root(self.cu - self.au, elo, k)
        } else if self.k_u(ehi) + k >= 0.0 {
            (self.cu - self.au) + (-k).max(0.0).sqrt()
        } else {
            linear_root(self.cu - self.au, ehi, k)
        }
    }

    /// The nodes of the boundary, sorted and deduplicated, into `out`; returns their count (>= 1).
    fn nodes(&self, out: &mut [f64; MAX_NODES]) -> usize {
        let grid = sorted3(self.cw, self.dw - self.bw, self.dw + self.bw);
        let mut n = 0;
        for g in grid {
            out[n] = g;
            n += 1;
        }
        // where s(w) crosses each u line: roots of k_u(c) + k_w(w) = 0, piecewise in w
        for c in [self.cu, self.du - self.bu, self.du + self.bu] {
            let ku = self.k_u(c);
            for j in 0..4 {
                let lo = if j == 0 {
                    f64::NEG_INFINITY
                } else {
                    grid[j - 1]
                };
                let hi = if j == 3 { f64::INFINITY } else { grid[j] };
                let rep = match j {
                    0 => grid[0] - 1.0,
                    3 => grid[2] + 1.0,
                    _ => 0.5 * (lo + hi),
                };
                let v = if rep >= self.cw {
                    self.cw - self.aw
                } else {
                    self.cw + self.aw
                };
                let near_edge = if rep < self.dw - self.bw {
                    Some(self.dw - self.bw)
                } else if rep > self.dw + self.bw {
                    Some(self.dw + self.bw)
                } else {
                    None
                };
                let mut push = |w: f64| {
                    let slack = 1e-12 * self.scale;
                    if w.is_finite() && w >= lo - slack && w <= hi + slack && n < MAX_NODES {
                        out[n] = w;
                        n += 1;
                    }
                };
                match near_edge {
                    Some(e) if (e - v).abs() > 1e-15 * self.scale => push(linear_root(v, e, ku)),
                    Some(_) => {}
                    None if ku <= 0.0 => {
                        let r = (-ku).sqrt();
                        push(v - r);
                        push(v + r);
                    }
                    None => {}
                }
            }
        }
        let nodes = &mut out[..n];
        nodes.sort_by(f64::total_cmp);
        let tol = 1e-12 * self.scale;
        let mut m = 1;
        for i in 1..n {
            if nodes[i] - nodes[m - 1] > tol {
                nodes[m] = nodes[i];
                m += 1;
            }
        }
        m
    }

    /// A length for the end rays: beyond every node, the boundary is straight.
    fn ray_length(&self, nodes: &[f64]) -> f64 {
        (nodes[nodes.len() - 1] - nodes[0]).max(self.scale)
    }

    /// The kind of the piece through `(s(w), w)`, w strictly between two nodes.
    fn kind(&self, w: f64) -> Kind {
        let u = self.s(w);
        let (elo, ehi) = (self.du - self.bu, self.du + self.bu);
        let near_u = if u < elo {
            Some(elo)
        } else if u > ehi {
            Some(ehi)
        } else {
            None
        };
        let near_w = if w < self.dw - self.bw {
            Some(self.dw - self.bw)
        } else if w > self.dw + self.bw {
            Some(self.dw + self.bw)
        } else {
            None
        };
        let vu = if u >= self.cu {
            self.cu - self.au
        } else {
            self.cu + self.au
        };
        let vw = if w >= self.cw {
            self.cw - self.aw
        } else {
            self.cw + self.aw
        };
        match (near_u, near_w) {
            (Some(e), None) => Kind::Parabola {
                focus_uw: (vu, vw),
                directrix_along_w: true,
                e,
            },
            (None, Some(e)) => Kind::Parabola {
                focus_uw: (vu, vw),
                directrix_along_w: false,
                e,
            },
            _ => Kind::Straight,
        }
    }

    /// `{ u <= line through a and b }` with `a.w < b.w`, points given as `(w, u)`, in xy.
    fn halfplane(&self, a: (f64, f64), b: (f64, f64)) -> HalfPlane {
        let (dw, du) = (b.0 - a.0, b.1 - a.1);
        // (u - u_a) dw - (w - w_a) du <= 0
        let mut normal = Vec2::zeros();
        normal[self.s] = self.sigma * dw;
        normal[self.t] = -du;
        let offset = dw * a.1 - du * a.0;
        let len = normal.norm();
        HalfPlane {
            normal: normal / len,
            offset: offset / len,
        }
    }

    /// Chords of the arc from `a` to `b` (as `(w, u)`) whose gap to the arc is at most `tol`.
    /// The arc is `u = (e+v_u)/2 − (w−v_w)² / (2(e−v_u))` (directrix along w) or
    /// `w = (e+v_w)/2 − (u−v_u)² / (2(e−v_w))`: a chord over a parameter interval Δ is at most
    /// `Δ² / (8|e − v|)` away from the arc, measured along the other axis (an upper bound of the
    /// Euclidean gap).
    #[allow(clippy::too_many_arguments)]
    fn arc_chords(
        &self,
        a: (f64, f64),
        b: (f64, f64),
        focus: (f64, f64),
        directrix_along_w: bool,
        e: f64,
        tol: f64,
        emit: &mut impl FnMut(HalfPlane),
    ) {
        let (vu, vw) = focus;
        let (p0, p1, h) = if directrix_along_w {
            (a.0, b.0, e - vu)
        } else {
            (a.1, b.1, e - vw)
        };
        let pieces = ((p1 - p0).abs() / (8.0 * h.abs() * tol).sqrt()).ceil();
        let pieces = if pieces.is_finite() {
            (pieces as usize).clamp(1, 1 << 16)
        } else {
            1
        };
        let mut prev = a;
        for i in 1..=pieces {
            let next = if i == pieces {
                b
            } else {
                let p = p0 + (p1 - p0) * i as f64 / pieces as f64;
                if directrix_along_w {
                    (p, 0.5 * (e + vu) - (p - vw) * (p - vw) / (2.0 * h))
                } else {
                    (0.5 * (e + vw) - (p - vu) * (p - vu) / (2.0 * h), p)
                }
            };
            emit(self.halfplane(prev, next));
            prev = next;
        }
    }
}

/// The root of `(x − v)² − (x − e)² + k = 0`, i.e. `x = (e + v)/2 − k / (2(e − v))`.
#[inline]
fn linear_root(v: f64, e: f64, k: f64) -> f64 {
    0.5 * (e + v) - k / (2.0 * (e - v))
}

fn sorted3(a: f64, b: f64, c: f64) -> [f64; 3] {
    let mut v = [a, b, c];
    v.sort_by(f64::total_cmp);
    v
}
