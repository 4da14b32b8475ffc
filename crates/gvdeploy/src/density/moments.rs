//! The integrals of a density over a convex polygon (see the module above): exact for the floor,
//! a feature's by edge integrals in its whitened frame (`edges`).

use super::edges::{standard_moments, Accuracy, StandardMoments};
use super::{Frame, Gaussian, CUTOFF};
use crate::geometry::Vec2;

/// `∫ φ`, `∫ (q − o) φ` and `∫ ‖q − o‖² φ` over a region, about a point `o`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Moments {
    /// `∫ φ`.
    pub mass: f64,
    /// `∫ (q − o) φ`.
    pub first: Vec2,
    /// `∫ ‖q − o‖² φ`.
    pub second: f64,
}

impl Moments {
    pub(super) fn scaled(self, s: f64) -> Self {
        Self {
            mass: self.mass * s,
            first: self.first * s,
            second: self.second * s,
        }
    }

    /// The centroid, the moments being about `origin`; `None` without mass.
    pub fn centroid(&self, origin: Vec2) -> Option<Vec2> {
        (self.mass > 0.0 && self.mass.is_finite()).then(|| origin + self.first / self.mass)
    }

    /// `∫ ‖q − x‖² φ` for another point `x`, the moments being about `origin`.
    pub fn second_about(&self, origin: Vec2, x: Vec2) -> f64 {
        let d = x - origin;
        self.second - 2.0 * d.dot(&self.first) + d.norm_squared() * self.mass
    }
}

impl std::ops::AddAssign for Moments {
    fn add_assign(&mut self, o: Self) {
        self.mass += o.mass;
        self.first += o.first;
        self.second += o.second;
    }
}

impl std::ops::SubAssign for Moments {
    fn sub_assign(&mut self, o: Self) {
        self.mass -= o.mass;
        self.first -= o.first;
        self.second -= o.second;
    }
}

/// The polygon's own moments (`φ = 1`) about `o`, in closed form: the shoelace sums
/// `A = ½ Σ c_i`, `∫x = ⅙ Σ (x_i + x_{i+1}) c_i`, `∫x² = 1/12 Σ (x_i² + x_i x_{i+1} + x_{i+1}²) c_i`
/// with `c_i = x_i y_{i+1} − x_{i+1} y_i`, the vertices taken relative to `o`.
pub(super) fn uniform(v: &[Vec2], o: Vec2) -> Moments {
    let n = v.len();
    if n < 3 {
        return Moments::default();
    }
    let mut m = Moments::default();
    for i in 0..n {
        let (a, b) = (v[i] - o, v[(i + 1) % n] - o);
        let c = a.x * b.y - b.x * a.y;
        m.mass += c;
        m.first += (a + b) * c;
        m.second += (a.x * a.x + a.x * b.x + b.x * b.x + a.y * a.y + a.y * b.y + b.y * b.y) * c;
    }
    Moments {
        mass: m.mass / 2.0,
        first: m.first / 6.0,
        second: m.second / 12.0,
    }
}

/// How far below the polygon's mass (a lower bound of it) the moments may err: a feature's share
/// below it is dropped, a small share is integrated to its relative part of it.
pub const RELATIVE_TOLERANCE: f64 = 1e-12;

/// The most vertices a polygon's whitened copy holds on the stack.
const STACK_VERTICES: usize = 64;

/// A convex polygon's vertices, bounding box, area and the point moments are taken about.
pub(super) struct Polygon<'a> {
    pub v: &'a [Vec2],
    pub bbox: (Vec2, Vec2),
    pub origin: Vec2,
    pub area: f64,
}

/// The features' moments over `p` at `t`, to a relative error `tolerance` of its mass (the
/// floor's part of it being `floor` times its area).
pub(super) fn gaussians(
    p: &Polygon<'_>,
    floor: f64,
    features: &[Gaussian],
    t: f64,
    tolerance: f64,
) -> Moments {
    let (v, (lo, hi), o, area) = (p.v, p.bbox, p.origin, p.area);
    let mut m = Moments::default();
    if v.len() < 3 {
        return m;
    }
    let mut stack = [Vec2::zeros(); STACK_VERTICES];
    let mut heap = Vec::new();
    let z: &mut [Vec2] = if v.len() <= STACK_VERTICES {
        &mut stack[..v.len()]
    } else {
        heap.resize(v.len(), Vec2::zeros());
        &mut heap
    };
    // a lower bound of the polygon's mass, so that small shares are not computed finely; the
    // features that meet the polygon kept for the second pass
    let mut lower = floor * area;
    let mut kept = [None; KEPT];
    let mut count = 0;
    for g in features {
        if let Some(found) = whiten(g, t, v, (lo, hi), area, z) {
            lower += found.1.lower;
            if let Some(slot) = kept.get_mut(count) {
                *slot = Some(found);
            }
            count += 1;
        }
    }
    let neglected = tolerance * lower / count.max(1) as f64;
    let mut add = |frame: &Frame, share: &Share, z: &[Vec2]| {
        if share.upper > neglected {
            let accuracy = Accuracy::new(tolerance * lower / share.upper);
            m += map_back(standard_moments(z, accuracy), o, frame);
        }
    };
    if count <= KEPT {
        for (frame, share) in kept.iter().flatten() {
            for (z, &q) in z.iter_mut().zip(v) {
                *z = frame.l_inv * (q - frame.mean);
            }
            add(frame, share, z);
        }
    } else {
        for g in features {
            if let Some((frame, share)) = whiten(g, t, v, (lo, hi), area, z) {
                add(&frame, &share, z);
            }
        }
    }
    m
}

/// The most features that meet one polygon kept between the passes (more are found again).
const KEPT: usize = 32;

/// Bounds of a feature's share of a polygon's mass.
#[derive(Clone, Copy)]
struct Share {
    lower: f64,
    upper: f64,
}

/// The polygon `v` in the feature's whitened frame (into `z`), the frame, and bounds of its
/// share: the density there lies between its values at the farthest vertex and the nearest
/// point, and the mass beyond a distance `d` is `e^{−d²/2}`. `None` when the feature is farther
/// than `CUTOFF` deviations from the polygon's box in every direction (σ_max ≤ Gershgorin).
fn whiten(
    g: &Gaussian,
    t: f64,
    v: &[Vec2],
    (lo, hi): (Vec2, Vec2),
    area: f64,
    z: &mut [Vec2],
) -> Option<(Frame, Share)> {
    let c = &g.covariance;
    let sigma_max = (c[(0, 0)].max(c[(1, 1)]) + c[(0, 1)].abs()).sqrt();
    let mean = g.mean + g.velocity * t;
    let gap = (lo - mean).sup(&(mean - hi)).sup(&Vec2::zeros()).norm();
    if gap > CUTOFF * sigma_max {
        return None;
    }
    let frame = g.frame(t)?;
    let mut farthest = 0.0f64;
    for (z, &q) in z.iter_mut().zip(v) {
        *z = frame.l_inv * (q - frame.mean);
        farthest = farthest.max(z.norm_squared());
    }
    let nearest = distance_to_origin(z);
    let whitened_area = area / (frame.l[(0, 0)] * frame.l[(1, 1)]);
    let pdf = |r2: f64| (-0.5 * r2).exp() / std::f64::consts::TAU;
    let share = Share {
        lower: frame.weight * whitened_area * pdf(farthest),
        upper: frame.weight
            * (-0.5 * nearest * nearest).exp()
            * (whitened_area / std::f64::consts::TAU).min(1.0),
    };
    Some((frame, share))
}

/// The distance from the origin to the convex polygon `z` (0 inside).
fn distance_to_origin(z: &[Vec2]) -> f64 {
    let n = z.len();
    let (mut left, mut right, mut nearest) = (true, true, f64::INFINITY);
    for i in 0..n {
        let (a, b) = (z[i], z[(i + 1) % n]);
        let d = b - a;
        let side = a.perp(&b);
        left &= side >= 0.0;
        right &= side <= 0.0;
        let l2 = d.norm_squared();
        let u = if l2 > 0.0 {
            (-a.dot(&d) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        nearest = nearest.min((a + d * u).norm());
    }
    if left || right {
        0.0
    } else {
        nearest
    }
}

fn map_back(s: StandardMoments, o: Vec2, f: &Frame) -> Moments {
    let c = f.mean - o;
    let lm1 = f.l * s.first;
    let gram = f.l.transpose() * f.l;
    let spread: f64 = gram.component_mul(&s.second).sum();
    Moments {
        mass: s.mass,
        first: c * s.mass + lm1,
        second: c.norm_squared() * s.mass + 2.0 * c.dot(&lm1) + spread,
    }
    .scaled(f.weight)
}
