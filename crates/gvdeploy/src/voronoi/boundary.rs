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

use super::frame::{Kind, PairFrame, MAX_NODES};
use super::UncertainRect;
use crate::geometry::{HalfPlane, Vec2};

/// The directrix of a parabolic piece: the line through `point` with unit `direction`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Directrix {
    /// A point of the line.
    pub point: Vec2,
    /// Its unit direction.
    pub direction: Vec2,
}

/// One piece of the exact boundary of `H_αβ`, in the plane's coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BoundaryPiece {
    /// Part of the bisector of a vertex of R_α and a vertex of R_β.
    Segment {
        /// Start.
        a: Vec2,
        /// End.
        b: Vec2,
    },
    /// Part of the parabola of points equidistant from `focus` (a vertex of R_α) and `directrix`
    /// (the line of an edge of R_β), from `a` to `b`.
    Parabola {
        /// The focus: a vertex of R_α.
        focus: Vec2,
        /// The directrix: the line of an edge of R_β.
        directrix: Directrix,
        /// Start.
        a: Vec2,
        /// End.
        b: Vec2,
    },
    /// An unbounded bisector ray from `origin` along the unit `direction`.
    Ray {
        /// Where it starts (the outermost node).
        origin: Vec2,
        /// Its unit direction.
        direction: Vec2,
    },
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

/// One piece of the boundary in the frame: an end ray from node `w = from` through `w = to`,
/// or the piece between two consecutive nodes.
#[derive(Debug, Clone, Copy)]
enum FramePiece {
    Ray { from: f64, to: f64 },
    Span { wa: f64, wb: f64, kind: Kind },
}

/// The pieces of the boundary in order of increasing `w`: the left ray, the spans between
/// consecutive nodes, the right ray. Both the exact boundary and the chords walk this.
struct Pieces {
    nodes: [f64; MAX_NODES],
    n: usize,
    ray: f64,
    next: usize,
}

impl Pieces {
    fn new(frame: &PairFrame) -> Self {
        let mut nodes = [0.0; MAX_NODES];
        let n = frame.nodes(&mut nodes);
        let ray = frame.ray_length(&nodes[..n]);
        Self {
            nodes,
            n,
            ray,
            next: 0,
        }
    }

    fn next(&mut self, frame: &PairFrame) -> Option<FramePiece> {
        let (k, n, nodes) = (self.next, self.n, &self.nodes);
        self.next += 1;
        Some(match k {
            0 => FramePiece::Ray {
                from: nodes[0],
                to: nodes[0] - self.ray,
            },
            k if k < n => {
                let (wa, wb) = (nodes[k - 1], nodes[k]);
                FramePiece::Span {
                    wa,
                    wb,
                    kind: frame.kind(0.5 * (wa + wb)),
                }
            }
            k if k == n => FramePiece::Ray {
                from: nodes[n - 1],
                to: nodes[n - 1] + self.ray,
            },
            _ => return None,
        })
    }
}

/// The exact boundary of `H_αβ` as pieces ordered along it, starting and ending with a ray.
/// `None` when the rectangles intersect (then `H_αβ` is empty).
pub fn exact_boundary(alpha: &UncertainRect, beta: &UncertainRect) -> Option<Vec<BoundaryPiece>> {
    let frame = PairFrame::new(alpha, beta)?;
    let mut walk = Pieces::new(&frame);
    let mut pieces = Vec::with_capacity(walk.n + 1);
    while let Some(piece) = walk.next(&frame) {
        pieces.push(match piece {
            FramePiece::Ray { from, to } => {
                let origin = frame.point(from);
                BoundaryPiece::Ray {
                    origin,
                    direction: (frame.point(to) - origin).normalize(),
                }
            }
            FramePiece::Span { wa, wb, kind } => {
                let (a, b) = (frame.point(wa), frame.point(wb));
                match kind {
                    Kind::Straight => BoundaryPiece::Segment { a, b },
                    Kind::Parabola {
                        focus_uw,
                        directrix_along_w,
                        e,
                    } => {
                        // a directrix `u = e` runs along w; a directrix `w = e` runs along u
                        let (point, direction) = if directrix_along_w {
                            (frame.to_xy(e, 0.0), frame.to_xy(0.0, 1.0))
                        } else {
                            (frame.to_xy(0.0, e), frame.to_xy(1.0, 0.0))
                        };
                        BoundaryPiece::Parabola {
                            focus: frame.to_xy(focus_uw.0, focus_uw.1),
                            directrix: Directrix { point, direction },
                            a,
                            b,
                        }
                    }
                }
            }
        });
    }
    Some(pieces)
}

/// Calls `emit` with the half-planes whose intersection is the inner approximation `H̃_αβ`:
/// with `tolerance = None` the paper's (every maximal run of arcs replaced by one chord), with
/// `Some(tol)` every arc split into chords whose gap to the arc is at most `tol` where the arc
/// crosses `window` (the box of the workspace), and replaced by one chord where it does not.
/// Returns `false` (and emits nothing) when the rectangles intersect, i.e. `H_αβ` is empty.
///
/// Why the window: the boundary's nodes can lie millions of metres away (nearly collinear
/// pairs), and a short chord there, whose end points carry rounding errors of the far
/// coordinates, has a slope error that its line carries back into the workspace — far enough
/// to cut away the agent's own centre. A chord is exactly as safe the longer it is (chords of a
/// concave function lie below it), and its slope error shrinks with its length, so outside the
/// window one chord per arc is both safe and accurate; inside it, the arcs are subdivided.
pub(crate) fn inner_halfplanes(
    alpha: &UncertainRect,
    beta: &UncertainRect,
    tolerance: Option<f64>,
    window: (Vec2, Vec2),
    mut emit: impl FnMut(HalfPlane),
) -> bool {
    let Some(frame) = PairFrame::new(alpha, beta) else {
        return false;
    };
    let (lo, hi) = frame.w_range(window.0, window.1);
    let eps = frame.w_tolerance();
    // a chord over `[a.w, b.w]`, unless that interval misses the window: the pieces tile the
    // line, so those that meet the window cover it, and (s concave) the others' lines pass
    // above s over the window, so they are redundant there in exact arithmetic
    let chord = |emit: &mut dyn FnMut(HalfPlane), a: (f64, f64), b: (f64, f64)| {
        if b.0 >= lo - eps && a.0 <= hi + eps {
            emit(frame.halfplane(a, b));
        }
    };
    let mut walk = Pieces::new(&frame);
    // the start of the chord being built: every boundary point up to it has been covered
    let mut prev = (0.0, 0.0);
    let mut run_open = false; // inside a run of arcs whose chord starts at `prev`
    while let Some(piece) = walk.next(&frame) {
        match (piece, tolerance) {
            // the left ray covers (−∞, from], the right one [from, ∞)
            (FramePiece::Ray { from, to }, _) if to < from => {
                prev = frame.at(from);
                if from >= lo - eps {
                    emit(frame.halfplane(frame.at(to), prev));
                }
            }
            (FramePiece::Ray { from, to }, _) => {
                let last = frame.at(from);
                if run_open {
                    chord(&mut emit, prev, last);
                }
                if from <= hi + eps {
                    emit(frame.halfplane(last, frame.at(to)));
                }
            }
            (
                FramePiece::Span {
                    wa,
                    wb,
                    kind: Kind::Straight,
                },
                _,
            ) => {
                if run_open {
                    // close the pending chord at the start of this segment
                    let here = frame.at(wa);
                    chord(&mut emit, prev, here);
                    prev = here;
                    run_open = false;
                }
                let end = frame.at(wb);
                chord(&mut emit, prev, end);
                prev = end;
            }
            (FramePiece::Span { .. }, None) => run_open = true,
            (
                FramePiece::Span {
                    wa,
                    wb,
                    kind:
                        Kind::Parabola {
                            focus_uw,
                            directrix_along_w,
                            e,
                        },
                },
                Some(tol),
            ) => {
                // subdivided over the window, one chord on each side of it
                let (ia, ib) = (wa.max(lo), wb.min(hi));
                let end = frame.at(wb);
                if ib - ia <= eps {
                    chord(&mut emit, frame.at(wa), end);
                } else {
                    let mut start = frame.at(wa);
                    if ia - wa > eps {
                        let entry = frame.at(ia);
                        chord(&mut emit, start, entry);
                        start = entry;
                    }
                    let split_exit = wb - ib > eps;
                    let exit = if split_exit { frame.at(ib) } else { end };
                    frame.arc_chords(start, exit, focus_uw, directrix_along_w, e, tol, &mut emit);
                    if split_exit {
                        chord(&mut emit, exit, end);
                    }
                }
                prev = end;
            }
        }
    }
    true
}
