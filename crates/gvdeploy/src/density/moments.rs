//! The integrals of a density over a convex polygon (see the module above): exact for the floor,
//! an adaptive Gauss–Legendre cubature in a feature's whitened frame.

use super::{Frame, CUTOFF, PIECE};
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

/// Gauss–Legendre's 8 nodes and weights on `[−1, 1]` (the positive half).
const GL_NODES: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
const GL_WEIGHTS: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

/// The 8 nodes and weights on `[0, 1]`.
fn unit_rule() -> [(f64, f64); 8] {
    let mut r = [(0.0, 0.0); 8];
    for k in 0..4 {
        r[2 * k] = ((1.0 - GL_NODES[k]) / 2.0, GL_WEIGHTS[k] / 2.0);
        r[2 * k + 1] = ((1.0 + GL_NODES[k]) / 2.0, GL_WEIGHTS[k] / 2.0);
    }
    r
}

/// A feature's moments over the polygon `v` about `o`.
pub(super) fn gaussian(v: &[Vec2], o: Vec2, f: &Frame) -> Moments {
    let mut m = Moments::default();
    if v.len() < 3 {
        return m;
    }
    let rule = unit_rule();
    let z = |q: Vec2| f.l_inv * (q - f.mean);
    let z0 = z(v[0]);
    for i in 1..v.len() - 1 {
        piece([z0, z(v[i]), z(v[i + 1])], f, o, &rule, 0, &mut m);
    }
    m.scaled(f.weight)
}

/// The distance from the origin to the triangle `t` (0 inside).
fn distance_to_origin(t: &[Vec2; 3]) -> f64 {
    let cross = |a: Vec2, b: Vec2| a.x * b.y - a.y * b.x;
    let side = |a: Vec2, b: Vec2| cross(b - a, -a);
    let s = [side(t[0], t[1]), side(t[1], t[2]), side(t[2], t[0])];
    if s.iter().all(|&x| x >= 0.0) || s.iter().all(|&x| x <= 0.0) {
        return 0.0;
    }
    let seg = |a: Vec2, b: Vec2| {
        let d = b - a;
        let l2 = d.norm_squared();
        let u = if l2 > 0.0 {
            (-a.dot(&d) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (a + d * u).norm()
    };
    seg(t[0], t[1]).min(seg(t[1], t[2])).min(seg(t[2], t[0]))
}

/// Adds the standard normal's moments over the whitened triangle `t` (the moments of
/// `q = μ + L z` about `o`), split until at most [`PIECE`] across.
fn piece(t: [Vec2; 3], f: &Frame, o: Vec2, rule: &[(f64, f64); 8], depth: u32, m: &mut Moments) {
    if distance_to_origin(&t) > CUTOFF {
        return;
    }
    let diameter = (t[0] - t[1])
        .norm()
        .max((t[1] - t[2]).norm())
        .max((t[2] - t[0]).norm());
    if diameter > PIECE && depth < 24 {
        let mid = |a: Vec2, b: Vec2| (a + b) * 0.5;
        let (a, b, c) = (mid(t[0], t[1]), mid(t[1], t[2]), mid(t[2], t[0]));
        for s in [[t[0], a, c], [a, t[1], b], [c, b, t[2]], [a, b, c]] {
            piece(s, f, o, rule, depth + 1, m);
        }
        return;
    }
    // the collapsed square: z = t0 + u (t1 − t0) + u w (t2 − t1), dz = 2A u du dw
    let twice_area = ((t[1] - t[0]).x * (t[2] - t[0]).y - (t[1] - t[0]).y * (t[2] - t[0]).x).abs();
    let norm = twice_area / std::f64::consts::TAU;
    for &(u, wu) in rule {
        for &(w, ww) in rule {
            let z = t[0] + (t[1] - t[0]) * u + (t[2] - t[1]) * (u * w);
            let weight = wu * ww * u * norm * (-0.5 * z.norm_squared()).exp();
            let d = f.mean + f.l * z - o;
            m.mass += weight;
            m.first += d * weight;
            m.second += d.norm_squared() * weight;
        }
    }
}
