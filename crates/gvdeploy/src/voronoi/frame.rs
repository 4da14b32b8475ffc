//! The separating frame of a pair of rectangles and the boundary function `u = s(w)` of
//! `H_αβ` in it: its nodes, the kind of each piece between them, and the half-planes of chords.
//! See [`boundary`](super::boundary) for the geometry.

use super::UncertainRect;
use crate::geometry::{HalfPlane, Vec2};

/// Most nodes a boundary can have: the three `w` lines and two crossings of each `u` line per
/// interval, with room to spare.
pub(crate) const MAX_NODES: usize = 16;

/// The kind of a boundary piece between two nodes.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Kind {
    Straight,
    /// Focus `(u, w)`; directrix `u = e` (runs along w) or `w = e` (runs along u).
    Parabola {
        focus_uw: (f64, f64),
        directrix_along_w: bool,
        e: f64,
    },
}

/// A pair (α, β) in the separating frame `(u, w)`: `u = σ p[sep_axis]` grows towards β,
/// `w = p[other_axis]`.
pub(crate) struct PairFrame {
    /// The axis of the larger gap between the rectangles (0 = x, 1 = y).
    sep_axis: usize,
    /// The other axis.
    other_axis: usize,
    /// `±1`: the direction from α to β along `sep_axis`.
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

impl PairFrame {
    /// The frame of a pair; `None` when the rectangles intersect (then `H_αβ` is empty).
    pub(crate) fn new(alpha: &UncertainRect, beta: &UncertainRect) -> Option<Self> {
        let (ca, cb, ha, hb) = (
            alpha.center(),
            beta.center(),
            alpha.half_extent(),
            beta.half_extent(),
        );
        let gap = |i: usize| (cb[i] - ca[i]).abs() - ha[i] - hb[i];
        let (gx, gy) = (gap(0), gap(1));
        if gx <= 0.0 && gy <= 0.0 {
            return None;
        }
        let (s, t) = if gx >= gy { (0, 1) } else { (1, 0) };
        let sigma = if cb[s] >= ca[s] { 1.0 } else { -1.0 };
        let scale = [ca, cb, ha, hb]
            .iter()
            .fold(1.0_f64, |m, v| m.max(v.x.abs()).max(v.y.abs()));
        Some(Self {
            sep_axis: s,
            other_axis: t,
            sigma,
            cu: sigma * ca[s],
            cw: ca[t],
            au: ha[s],
            aw: ha[t],
            du: sigma * cb[s],
            dw: cb[t],
            bu: hb[s],
            bw: hb[t],
            scale,
        })
    }

    /// The plane point of frame coordinates `(u, w)`.
    pub(crate) fn to_xy(&self, u: f64, w: f64) -> Vec2 {
        let mut p = Vec2::zeros();
        p[self.sep_axis] = self.sigma * u;
        p[self.other_axis] = w;
        p
    }

    /// The boundary point at `w`, in the plane.
    pub(crate) fn point(&self, w: f64) -> Vec2 {
        self.to_xy(self.boundary_u(w), w)
    }

    /// The range of `w` over the box `lo..hi` of the plane.
    pub(crate) fn w_range(&self, lo: Vec2, hi: Vec2) -> (f64, f64) {
        (lo[self.other_axis], hi[self.other_axis])
    }

    /// Lengths in `w` below this are one point (the nodes' merging tolerance).
    pub(crate) fn w_tolerance(&self) -> f64 {
        1e-12 * self.scale
    }

    /// The boundary point at `w` as `(w, u)`.
    pub(crate) fn at(&self, w: f64) -> (f64, f64) {
        (w, self.boundary_u(w))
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
    pub(crate) fn boundary_u(&self, w: f64) -> f64 {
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
    pub(crate) fn nodes(&self, out: &mut [f64; MAX_NODES]) -> usize {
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
    pub(crate) fn ray_length(&self, nodes: &[f64]) -> f64 {
        (nodes[nodes.len() - 1] - nodes[0]).max(self.scale)
    }

    /// The kind of the piece through `(s(w), w)`, w strictly between two nodes.
    pub(crate) fn kind(&self, w: f64) -> Kind {
        let u = self.boundary_u(w);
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
    pub(crate) fn halfplane(&self, a: (f64, f64), b: (f64, f64)) -> HalfPlane {
        let (dw, du) = (b.0 - a.0, b.1 - a.1);
        // (u - u_a) dw - (w - w_a) du <= 0
        let mut normal = Vec2::zeros();
        normal[self.sep_axis] = self.sigma * dw;
        normal[self.other_axis] = -du;
        let offset = dw * a.1 - du * a.0;
        let len = normal.norm();
        HalfPlane::from_unit(normal / len, offset / len)
    }

    /// Chords of the arc from `a` to `b` (as `(w, u)`) whose gap to the arc is at most `tol`.
    /// The arc is `u = (e+v_u)/2 − (w−v_w)² / (2(e−v_u))` (directrix along w) or
    /// `w = (e+v_w)/2 − (u−v_u)² / (2(e−v_w))`: a chord over a parameter interval Δ is at most
    /// `Δ² / (8|e − v|)` away from the arc, measured along the other axis (an upper bound of the
    /// Euclidean gap).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn arc_chords(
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

#[cfg(test)]
mod tests;
