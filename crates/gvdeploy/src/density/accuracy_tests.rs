//! A feature's integrals against exact ones: over rectangles against products of `erf` (a
//! rotated feature over the rectangle rotated with it), near the mean, far from it (relative to
//! its own share) and in mixtures over a floor; halves that add up to the whole; the fleet's
//! centroid tolerance against the fine integrals.

use super::*;
use crate::rng::SplitMix64;

/// `erfc`, by its power series below 2 and its continued fraction above (to ~1e-14 relative).
fn erfc(x: f64) -> f64 {
    if x < 0.0 {
        return 2.0 - erfc(-x);
    }
    if x < 2.0 {
        let (mut term, mut sum) = (x, x);
        for n in 1..80 {
            term *= -x * x / n as f64;
            sum += term / (2 * n + 1) as f64;
        }
        return 1.0 - sum * 2.0 / std::f64::consts::PI.sqrt();
    }
    let mut f = x;
    for k in (1..400).rev() {
        f = x + (k as f64 / 2.0) / f;
    }
    (-x * x).exp() / (std::f64::consts::PI.sqrt() * f)
}

/// `∫_a^b x^p N(x; μ, σ²) dx` for p = 0, 1, 2.
fn axis(a: f64, b: f64, mu: f64, s: f64) -> [f64; 3] {
    let (al, be) = ((a - mu) / s, (b - mu) / s);
    let pdf = |z: f64| (-0.5 * z * z).exp() / std::f64::consts::TAU.sqrt();
    // the tail on the interval's own side, so that a far interval's difference is of small numbers
    let q = |z: f64| 0.5 * erfc(z / 2f64.sqrt());
    let p = if al >= 0.0 {
        q(al) - q(be)
    } else if be <= 0.0 {
        q(-be) - q(-al)
    } else {
        1.0 - q(be) - q(-al)
    };
    let m1 = mu * p + s * (pdf(al) - pdf(be));
    let m2 = (mu * mu + s * s) * p + s * ((a + mu) * pdf(al) - (b + mu) * pdf(be));
    [p, m1, m2]
}

/// The exact mass, first moment and second moment about `o` of `N(mu, diag(s²))` (weight 1)
/// over the rectangle `[lo, hi]`: products of [`axis`].
fn exact(lo: Vec2, hi: Vec2, mu: Vec2, s: Vec2, o: Vec2) -> (f64, Vec2, f64) {
    let (x, y) = (axis(lo.x, hi.x, mu.x, s.x), axis(lo.y, hi.y, mu.y, s.y));
    let mass = x[0] * y[0];
    let first = Vec2::new(x[1] * y[0], x[0] * y[1]) - o * mass;
    let second =
        x[2] * y[0] + x[0] * y[2] - 2.0 * o.dot(&(first + o * mass)) + o.norm_squared() * mass;
    (mass, first, second)
}

/// The feature `w · N(mu, diag(s²))` rotated by `r` about the origin.
fn rotated(r: &nalgebra::Rotation2<f64>, mu: Vec2, s: Vec2, weight: f64) -> Gaussian {
    let cov = Matrix2::new(s.x * s.x, 0.0, 0.0, s.y * s.y);
    Gaussian {
        mean: r * mu,
        covariance: r.matrix() * cov * r.matrix().transpose(),
        weight,
        velocity: Vec2::zeros(),
    }
}

/// The rectangle `[lo, hi]` rotated by `r` about the origin.
fn rotated_rectangle(r: &nalgebra::Rotation2<f64>, lo: Vec2, hi: Vec2) -> ConvexPolygon {
    let corners = [lo, Vec2::new(hi.x, lo.y), hi, Vec2::new(lo.x, hi.y)].map(|c| r * c);
    ConvexPolygon::from_points(&corners).unwrap()
}

/// A round feature `w · N(mean, s² I)`, still.
fn round(mean: Vec2, s: f64, weight: f64) -> Gaussian {
    Gaussian {
        mean,
        covariance: Matrix2::new(s * s, 0.0, 0.0, s * s),
        weight,
        velocity: Vec2::zeros(),
    }
}

#[test]
fn a_features_integrals_over_rectangles_are_the_erf_products() {
    let mut rng = SplitMix64::new(38);
    let mut worst = 0.0f64;
    for _ in 0..300 {
        let (sx, sy) = (rng.range(0.05, 3.0), rng.range(0.05, 3.0));
        let mu = Vec2::new(rng.range(-4.0, 4.0), rng.range(-4.0, 4.0));
        let lo = Vec2::new(rng.range(-6.0, 2.0), rng.range(-6.0, 2.0));
        let hi = lo + Vec2::new(rng.range(0.1, 8.0), rng.range(0.1, 8.0));
        let o = Vec2::new(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0));
        // the same rectangle and feature, rotated by θ about the origin
        let th = rng.range(0.0, std::f64::consts::TAU);
        let ((mass, first, second), m) = rectangle_case(lo, hi, mu, Vec2::new(sx, sy), o, th);
        let err = [
            (m.mass - mass).abs() / 1.0,
            (m.first - first).norm() / (1.0 + mu.norm()),
            (m.second - second).abs() / (1.0 + second),
        ];
        for e in err {
            worst = worst.max(e);
        }
    }
    eprintln!("worst relative error against erf: {worst:e}");
    assert!(worst < 1e-8, "worst error {worst:e}");
}

/// A rectangle `[lo, hi]` of an axis-aligned feature `N(mu, diag(s²))`, both rotated by `th`
/// about the origin: the exact moments about `o` ([`exact`]), and the computed ones rotated back.
fn rectangle_case(
    lo: Vec2,
    hi: Vec2,
    mu: Vec2,
    s: Vec2,
    o: Vec2,
    th: f64,
) -> ((f64, Vec2, f64), Moments) {
    let r = nalgebra::Rotation2::new(th);
    let d = Density::Gaussians {
        floor: 0.0,
        features: vec![rotated(&r, mu, s, 1.0)],
    };
    let m = d.moments(&rotated_rectangle(&r, lo, hi), 0.0, r * o);
    let computed = Moments {
        first: r.inverse() * m.first,
        ..m
    };
    (exact(lo, hi, mu, s, o), computed)
}

#[test]
fn far_from_a_feature_its_share_is_accurate_relative_to_itself() {
    // rectangles 2 to 8 deviations from the mean, sides 0.05 to 3 deviations: the mass, the
    // centroid and the second moment about the rectangle's corner within 1e-9 of their own
    // size, but for what lies beyond CUTOFF (below 1e-17 of the weight)
    let mut rng = SplitMix64::new(41);
    let (mut worst_mass, mut worst_centroid, mut worst_second) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..2000 {
        let s = Vec2::new(rng.range(0.2, 3.0), rng.range(0.2, 3.0));
        let mu = Vec2::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0));
        let dir = rng.range(0.0, std::f64::consts::TAU);
        let dist = rng.range(2.0, 8.0);
        let near = mu + Vec2::new(dir.cos() * s.x, dir.sin() * s.y) * dist;
        let side = Vec2::new(rng.range(0.05, 3.0) * s.x, rng.range(0.05, 3.0) * s.y);
        // the rectangle's corner nearest the mean at `near`, the rest away from it
        let lo = Vec2::new(
            if dir.cos() >= 0.0 {
                near.x
            } else {
                near.x - side.x
            },
            if dir.sin() >= 0.0 {
                near.y
            } else {
                near.y - side.y
            },
        );
        let hi = lo + side;
        let th = rng.range(0.0, std::f64::consts::TAU);
        let ((mass, first, second), m) = rectangle_case(lo, hi, mu, s, lo, th);
        let size = side.norm();
        // the part beyond CUTOFF that is dropped: at most n e^{−CUTOFF²/2} / 2 of the weight
        let beyond = 1e-17;
        worst_mass = worst_mass.max((m.mass - mass).abs() / (1e-9 * mass + beyond));

        let centroid = (m.first / m.mass - first / mass).norm() / size;
        worst_centroid = worst_centroid.max(centroid / (1e-9 + beyond / mass));
        let second_error = (m.second - second).abs();
        worst_second = worst_second.max(second_error / (1e-9 * second + beyond * size * size));
    }
    eprintln!("error / bound: mass {worst_mass:.3}, centroid {worst_centroid:.3}, second {worst_second:.3}");
    assert!(worst_mass < 1.0 && worst_centroid < 1.0 && worst_second < 1.0);
}

#[test]
fn a_mixture_over_a_floor_is_accurate_relative_to_the_polygons_mass() {
    // features near and far (0 to 12 deviations) over a floor, in one density: what the relative
    // tolerance drops or integrates coarsely stays below it, of the rectangle's whole mass
    let mut rng = SplitMix64::new(43);
    let mut worst = 0.0f64;
    for _ in 0..300 {
        let lo = Vec2::new(rng.range(-3.0, 1.0), rng.range(-3.0, 1.0));
        let hi = lo + Vec2::new(rng.range(0.2, 4.0), rng.range(0.2, 4.0));
        let r = nalgebra::Rotation2::new(rng.range(0.0, std::f64::consts::TAU));
        let floor = [0.0, 1e-3, 0.1][(rng.next_u64() % 3) as usize];
        let size = (hi - lo).norm();
        let poly = rotated_rectangle(&r, lo, hi);
        // about the corner lo, in the rectangle's own axes
        let own = Density::Uniform.moments(&poly, 0.0, r * lo);
        let (mut mass, mut first, mut second) = (
            floor * own.mass,
            r.inverse() * own.first * floor,
            floor * own.second,
        );
        let mut features = Vec::new();
        for _ in 0..8 {
            let s = Vec2::new(rng.range(0.2, 3.0), rng.range(0.2, 3.0));
            let dir = rng.range(0.0, std::f64::consts::TAU);
            let far = rng.range(0.0, 12.0);
            let mu = (lo + hi) / 2.0 + Vec2::new(dir.cos() * s.x, dir.sin() * s.y) * far;
            let w = 10f64.powf(rng.range(-6.0, 0.5));
            let (m, f, s2) = exact(lo, hi, mu, s, lo);
            mass += w * m;
            first += f * w;
            second += w * s2;
            features.push(rotated(&r, mu, s, w));
        }
        if mass < 1e-200 {
            continue;
        }
        let d = Density::Gaussians { floor, features };
        let m = d.moments(&poly, 0.0, r * lo);
        let err = ((m.mass - mass).abs() / mass)
            .max((r.inverse() * m.first - first).norm() / (mass * size))
            .max((m.second - second).abs() / (mass * size * size));
        worst = worst.max(err);
    }
    eprintln!("worst error of a mixture over its mass: {worst:e}");
    assert!(worst < 1e-10, "{worst:e}");
}

#[test]
fn halves_cut_through_and_near_the_mean_add_up_to_the_whole() {
    // a chord exactly through a feature's mean (an edge at distance 0) or 1e-12 to 1 from it,
    // and a vertex on the mean: the two halves' moments sum to the whole polygon's
    use crate::geometry::HalfPlane;
    let mut rng = SplitMix64::new(42);
    let mut worst = 0.0f64;
    for k in 0..400 {
        let p = crate::geometry::random_convex(&mut rng, 2.0, 1.5, 8);
        let mean = p.centroid().unwrap() + Vec2::new(rng.range(-0.5, 0.5), rng.range(-0.5, 0.5));
        let s = rng.range(0.2, 2.0);
        let d = Density::Gaussians {
            floor: 0.0,
            features: vec![round(mean, s, 1.0)],
        };
        let th = rng.range(0.0, std::f64::consts::TAU);
        let n = Vec2::new(th.cos(), th.sin());
        let offset = [0.0, 1e-12, 1e-6, rng.range(-1.0, 1.0)][k % 4];
        let b = n.dot(&mean) + offset;
        let (Ok(lo), Ok(hi)) = (HalfPlane::new(n, b), HalfPlane::new(-n, -b)) else {
            continue;
        };
        let o = mean + Vec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        let whole = d.moments(&p, 0.0, o);
        let mut sum = d.moments(&p.clip(&lo), 0.0, o);
        sum += d.moments(&p.clip(&hi), 0.0, o);
        let err = (whole.mass - sum.mass).abs()
            + (whole.first - sum.first).norm()
            + (whole.second - sum.second).abs();
        worst = worst.max(err);
        // the mean on a vertex: the polygon with the mean added to its boundary's hull
        let fan = ConvexPolygon::from_points(&[p.vertices(), &[mean]].concat()).unwrap();
        let m = d.moments(&fan, 0.0, o);
        assert!(m.mass.is_finite() && m.first.norm().is_finite() && m.second.is_finite());
    }
    eprintln!("worst sum of the halves' errors: {worst:e}");
    assert!(worst < 1e-12, "{worst:e}");
}

#[test]
fn a_centroid_to_its_tolerance_is_the_fine_one_within_it() {
    // CENTROID_TOLERANCE moves the centroid by at most that times the cell's size
    let mut rng = SplitMix64::new(45);
    let mut worst = 0.0f64;
    for _ in 0..300 {
        let p = crate::geometry::random_convex(&mut rng, 3.0, 2.0, 12);
        let features = (0..6)
            .map(|_| {
                let s = rng.range(0.3, 3.0);
                let mean = Vec2::new(rng.range(-15.0, 15.0), rng.range(-15.0, 15.0));
                round(mean, s, 10f64.powf(rng.range(-3.0, 0.5)))
            })
            .collect();
        let d = Density::Gaussians {
            floor: [0.0, 1e-3][(rng.next_u64() % 2) as usize],
            features,
        };
        let o = p.vertices()[0];
        let (Some(a), Some(b)) = (d.centroid(&p, 0.0), d.moments(&p, 0.0, o).centroid(o)) else {
            continue;
        };
        let (lo, hi) = p.bounding_box().unwrap();
        worst = worst.max((a - b).norm() / (hi - lo).norm());
    }
    assert!(worst <= CENTROID_TOLERANCE, "{worst:e}");
}
