//! The standard normal `φ(z) = e^{−‖z‖²/2} / 2π` over a convex polygon, by the divergence
//! theorem: every integral over the polygon becomes a sum of one-dimensional integrals along its
//! edges, so the work grows with the perimeter, not the area.
//!
//! On an edge at signed distance `h` from the origin (outward normal `n`, tangent `t`, points
//! `z = h n + s t` for `s ∈ [s_a, s_b]`):
//! - the first moment: `∇φ = −z φ`, so `∫_P z φ = −Σ_e n_e ∫_e φ ds`;
//! - the second: `∂_j(z_i φ) = δ_ij φ − z_i z_j φ`, so
//!   `∫_P z zᵀ φ = M I − Σ_e (h ∫_e φ ds · n nᵀ + ∫_e s φ ds · t nᵀ)`;
//! - the mass: `∇·(z (1 − e^{−r²/2}) / 2π r²) = φ`, whose flux through an edge is
//!   `(Δ atan(s/h) − K_e) / 2π` with `K_e = ∫_e h e^{−(h²+s²)/2} / (h² + s²) ds` (Owen's T
//!   integrand); the angles sum to `2π` when the origin is inside and to 0 otherwise, so
//!   `M = [0 ∈ P] − Σ_e K_e / 2π`, with no difference of large numbers for a polygon far from
//!   the origin. An edge that passes within [`NEAR`] of the origin has a sharply peaked `K_e`
//!   integrand; there `K_e = Δ atan − ∫_e h (1 − e^{−u/2}) / u ds` (`u = h² + s²`), whose
//!   integrand is smooth.
//!
//! The edge integrals are 8- or 16-point Gauss–Legendre on pieces short enough, for the relative
//! error asked, for the integrands' slope and nearest complex singularity ([`Accuracy`]); a polygon
//! farther than [`CUTOFF`](super::CUTOFF) from the origin, and the parts of its edges whose
//! integrands are below `e^{−RELATIVE²/2}` of their largest value, are dropped.

use super::CUTOFF;
use crate::geometry::Vec2;
use nalgebra::Matrix2;

/// The distance from the origin below which an edge's mass integrand is taken in its smooth form.
const NEAR: f64 = 2.0;

/// `∫ φ`, `∫ z φ` and `∫ z zᵀ φ` of the standard normal over a polygon.
#[derive(Debug, Clone, Copy)]
pub(super) struct StandardMoments {
    pub mass: f64,
    pub first: Vec2,
    pub second: Matrix2<f64>,
}

/// Gauss–Legendre's 4 nodes and weights on `[−1, 1]` (the positive half).
const GL4: [(f64, f64); 2] = [
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];
/// Gauss–Legendre's 8 nodes and weights on `[−1, 1]` (the positive half).
const GL8: [(f64, f64); 4] = [
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
];
/// Gauss–Legendre's 16 nodes and weights on `[−1, 1]` (the positive half).
const GL16: [(f64, f64); 8] = [
    (0.095_012_509_837_637_44, 0.189_450_610_455_068_5),
    (0.281_603_550_779_258_9, 0.182_603_415_044_923_6),
    (0.458_016_777_657_227_4, 0.169_156_519_395_002_5),
    (0.617_876_244_402_643_7, 0.149_595_988_816_576_7),
    (0.755_404_408_355_003, 0.124_628_971_255_533_9),
    (0.865_631_202_387_831_7, 0.095_158_511_682_492_78),
    (0.944_575_023_073_232_6, 0.062_253_523_938_647_89),
    (0.989_400_934_991_649_9, 0.027_152_459_411_754_09),
];

/// One edge's integrals: `∫ φ ds`, `∫ s φ ds` and `K_e`.
#[derive(Default)]
struct EdgeIntegrals {
    along: f64,
    along_s: f64,
    k: f64,
}

/// How an edge is cut for a relative error `tol`: one piece of the first rule whose longest
/// piece holds the edge, else pieces of the last. A rule's longest piece is
/// `min(cap, slope / |s|max)` for the slope of `e^{−s²/2}`, and at most `poles · ρ` in the
/// direct form for the poles `s = ±i h` of its `1/(h² + s²)` factor. The figures are the
/// longest pieces whose Gauss–Legendre error on `e^{−s²/2}` (pieces at 0–10 from its centre)
/// and on the direct form's integrand (poles 2–4 away) stays below the band's tolerance,
/// measured against 30-digit quadrature: 1e-15 in the fine band, 1e-11 and 1e-7 in the others.
#[derive(Debug, Clone, Copy)]
pub(super) struct Accuracy {
    rules: &'static [Rule],
}

/// One Gauss–Legendre rule (its positive nodes and weights) and its longest piece.
#[derive(Debug)]
struct Rule {
    nodes: &'static [(f64, f64)],
    cap: f64,
    slope: f64,
    poles: f64,
}

impl Rule {
    fn length(&self, rho: f64, s_max: f64, direct: bool) -> f64 {
        let l = self.cap.min(self.slope / s_max.max(1.0));
        if direct {
            l.min(self.poles * rho)
        } else {
            l
        }
    }
}

const fn rule(nodes: &'static [(f64, f64)], cap: f64, slope: f64, poles: f64) -> Rule {
    Rule {
        nodes,
        cap,
        slope,
        poles,
    }
}

/// Below 1e-15.
const FINE: [Rule; 2] = [rule(&GL8, 1.0, 2.5, 0.45), rule(&GL16, 5.0, 20.0, 1.25)];
/// Below 1e-11.
const COARSE: [Rule; 3] = [
    rule(&GL4, 0.3, 0.5, 0.125),
    rule(&GL8, 2.0, 4.5, 0.7),
    rule(&GL16, 6.0, 30.0, 2.0),
];
/// Below 1e-7.
const ROUGH: [Rule; 3] = [
    rule(&GL4, 1.0, 1.5, 0.3),
    rule(&GL8, 3.0, 10.0, 1.0),
    rule(&GL16, 6.0, 30.0, 2.0),
];

impl Accuracy {
    /// The rules for a relative error `tol`.
    pub fn new(tol: f64) -> Self {
        let rules: &'static [Rule] = if tol < 1e-11 {
            &FINE
        } else if tol < 1e-7 {
            &COARSE
        } else {
            &ROUGH
        };
        Self { rules }
    }
}

/// `1 − e^{−u/2}` over `u`, accurate near 0 (its limit 1/2 at 0).
fn smooth_kernel(u: f64, e: f64) -> f64 {
    if u > 0.5 {
        (1.0 - e) / u
    } else if u > 0.0 {
        -(-u / 2.0).exp_m1() / u
    } else {
        0.5
    }
}

/// The integrals along the part `[lo, hi]` of an edge at signed distance `h`.
fn edge_integrals(h: f64, lo: f64, hi: f64, rho: f64, accuracy: Accuracy) -> EdgeIntegrals {
    let direct = rho >= NEAR;
    let s_max = lo.abs().max(hi.abs());
    let mut out = EdgeIntegrals::default();
    let mut smooth = 0.0;
    let mut add = |s: f64, w: f64| {
        let u = h * h + s * s;
        let e = (-u / 2.0).exp();
        out.along += w * e;
        out.along_s += w * s * e;
        if direct {
            out.k += w * e * h / u;
        } else {
            smooth += w * h * smooth_kernel(u, e);
        }
    };
    let (last, first) = accuracy.rules.split_last().unwrap_or((&FINE[1], &[]));
    let whole = first
        .iter()
        .find(|r| hi - lo <= r.length(rho, s_max, direct));
    let (rule, pieces) = match whole {
        Some(r) => (r, 1.0),
        None => (last, ((hi - lo) / last.length(rho, s_max, direct)).ceil()),
    };
    let half = (hi - lo) / pieces / 2.0;
    for p in 0..pieces as usize {
        let mid = lo + half * (2 * p + 1) as f64;
        for &(x, w) in rule.nodes {
            add(mid - x * half, w * half);
            add(mid + x * half, w * half);
        }
    }
    if !direct {
        // h = ±0 as the limit from its side (the inside test reads the same sign)
        let h = if h == 0.0 {
            f64::MIN_POSITIVE.copysign(h)
        } else {
            h
        };
        out.k = (hi / h).atan() - (lo / h).atan() - smooth;
    }
    let norm = std::f64::consts::TAU;
    out.along /= norm;
    out.along_s /= norm;
    out
}

/// One edge `a → b` in the frame of the origin: tangent, outward normal, signed distance `h`,
/// the tangent coordinates of its ends and its distance from the origin.
#[derive(Debug, Clone, Copy, Default)]
struct Edge {
    t: Vec2,
    normal: Vec2,
    h: f64,
    s_a: f64,
    s_b: f64,
    rho: f64,
}

impl Edge {
    fn new(a: Vec2, b: Vec2, orientation: f64) -> Option<Edge> {
        let length = (b - a).norm();
        if length == 0.0 || !length.is_finite() {
            return None;
        }
        let t = (b - a) / length;
        let normal = Vec2::new(t.y, -t.x) * orientation;
        let (h, s_a) = (a.dot(&normal), a.dot(&t));
        let s_b = s_a + length;
        let nearest = if s_a > 0.0 { s_a } else { s_b.min(0.0) };
        let rho = (h * h + nearest * nearest).sqrt();
        Some(Edge {
            t,
            normal,
            h,
            s_a,
            s_b,
            rho,
        })
    }
}

/// How far beyond its nearest point an edge's integrands are followed: `e^{−RELATIVE²/2}`
/// (1e-20) of their largest value, so that the flux of every moment is cut the same way.
const RELATIVE: f64 = 9.6;

/// The standard normal's moments over the convex polygon `z` (either orientation). Edges farther
/// than [`CUTOFF`] from the origin, and parts of edges more than [`RELATIVE`] deviations beyond
/// the polygon's nearest point, are dropped.
/// The most edges kept on the stack; a polygon with more computes them twice.
const STACK_EDGES: usize = 64;

pub(super) fn standard_moments(z: &[Vec2], accuracy: Accuracy) -> StandardMoments {
    let n = z.len();
    if n < 3 {
        return ZERO;
    }
    let twice_area: f64 = (0..n).map(|i| z[i].perp(&z[(i + 1) % n])).sum::<f64>();
    if twice_area == 0.0 || !twice_area.is_finite() {
        return ZERO;
    }
    let orientation = twice_area.signum();
    let edges = (0..n).filter_map(|i| Edge::new(z[i], z[(i + 1) % n], orientation));
    if n <= STACK_EDGES {
        let mut stack = [Edge::default(); STACK_EDGES];
        let mut count = 0;
        for (slot, e) in stack.iter_mut().zip(edges) {
            *slot = e;
            count += 1;
        }
        from_edges(&stack[..count], accuracy)
    } else {
        from_edges(&edges.collect::<Vec<_>>(), accuracy)
    }
}

const ZERO: StandardMoments = StandardMoments {
    mass: 0.0,
    first: Vec2::new(0.0, 0.0),
    second: Matrix2::new(0.0, 0.0, 0.0, 0.0),
};

fn from_edges(edges: &[Edge], accuracy: Accuracy) -> StandardMoments {
    let nearest = edges.iter().map(|e| e.rho).fold(f64::INFINITY, f64::min);
    if nearest >= CUTOFF {
        return ZERO;
    }
    let reach2 = nearest * nearest + RELATIVE * RELATIVE;
    let (mut inside, mut k_sum) = (true, 0.0);
    let (mut first, mut boundary) = (Vec2::zeros(), Matrix2::zeros());
    for e in edges {
        inside &= !e.h.is_sign_negative();
        if e.rho * e.rho >= reach2 {
            continue;
        }
        let reach = (reach2 - e.h * e.h).sqrt();
        let (lo, hi) = (e.s_a.max(-reach), e.s_b.min(reach));
        if lo >= hi {
            continue;
        }
        let i = edge_integrals(e.h, lo, hi, e.rho, accuracy);
        k_sum += i.k;
        first -= e.normal * i.along;
        boundary += (e.normal * e.normal.transpose()) * (e.h * i.along)
            + (e.t * e.normal.transpose()) * i.along_s;
    }
    let mass = f64::from(u8::from(inside)) - k_sum / std::f64::consts::TAU;
    let second = Matrix2::identity() * mass - boundary;
    StandardMoments {
        mass,
        first,
        second: (second + second.transpose()) * 0.5,
    }
}
