//! The integrals against exact ones: the floor's against the polygon's own area and centroid, a
//! mixture's over random convex polygons against a fine midpoint grid, a raster's; bad input
//! named. A feature's against `erf` products: `accuracy_tests`.

use super::*;
use crate::rng::SplitMix64;

#[test]
fn the_floor_is_the_polygons_own_area_and_centroid() {
    let mut rng = SplitMix64::new(37);
    for _ in 0..200 {
        let p = crate::geometry::random_convex(&mut rng, 3.0, 2.0, 7);
        let o = Vec2::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0));
        let m = Density::Uniform.moments(&p, 0.0, o);
        assert!((m.mass - p.area()).abs() <= 1e-12 * (1.0 + p.area()));
        let c = m.centroid(o).unwrap();
        assert!(
            (c - p.centroid().unwrap()).norm() <= 1e-9,
            "{c} {:?}",
            p.centroid()
        );
    }
}

#[test]
fn integrals_over_random_polygons_match_a_fine_grid() {
    let mut rng = SplitMix64::new(39);
    for _ in 0..20 {
        let p = crate::geometry::random_convex(&mut rng, 3.0, 2.0, 6);
        let features = (0..3)
            .map(|_| {
                let (a, b) = (rng.range(0.3, 1.5), rng.range(0.3, 1.5));
                let c = rng.range(-0.8, 0.8) * a * b;
                Gaussian {
                    mean: Vec2::new(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0)),
                    covariance: Matrix2::new(a * a, c, c, b * b),
                    weight: rng.range(0.5, 2.0),
                    velocity: Vec2::new(rng.range(-0.2, 0.2), rng.range(-0.2, 0.2)),
                }
            })
            .collect();
        let d = Density::Gaussians {
            floor: 0.05,
            features,
        };
        let t = rng.range(0.0, 5.0);
        let o = Vec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        let m = d.moments(&p, t, o);
        let (mut mass, mut first, mut second) = (0.0, Vec2::zeros(), 0.0);
        let h = 0.01;
        let (lo, hi) = (Vec2::repeat(-5.0), Vec2::repeat(5.0));
        let n = ((hi.x - lo.x) / h) as usize;
        for i in 0..n {
            for j in 0..n {
                let q = lo + Vec2::new((i as f64 + 0.5) * h, (j as f64 + 0.5) * h);
                if p.contains(q) {
                    let w = d.value(q, t) * h * h;
                    mass += w;
                    first += (q - o) * w;
                    second += (q - o).norm_squared() * w;
                }
            }
        }
        // the grid's own error: its boundary cells, O(h · perimeter)
        let tol = 0.02 * (1.0 + mass);
        assert!((m.mass - mass).abs() < tol, "{} {mass}", m.mass);
        assert!((m.first - first).norm() < 3.0 * tol, "{} {first}", m.first);
        assert!(
            (m.second - second).abs() < 10.0 * tol,
            "{} {second}",
            m.second
        );
    }
}

#[test]
fn bad_densities_are_named() {
    let g = |weight: f64, s: f64| Gaussian {
        mean: Vec2::zeros(),
        covariance: Matrix2::new(s, 0.0, 0.0, s),
        weight,
        velocity: Vec2::zeros(),
    };
    let d = |floor: f64, f: Vec<Gaussian>| Density::Gaussians { floor, features: f }.validate();
    assert_eq!(d(-1.0, vec![]), Err(DensityError::Floor(-1.0)));
    assert_eq!(d(0.0, vec![]), Err(DensityError::Zero));
    assert_eq!(
        d(0.0, vec![g(1.0, 1.0), g(-1.0, 1.0)]),
        Err(DensityError::Weight {
            index: 1,
            weight: -1.0
        })
    );
    assert_eq!(
        d(0.0, vec![g(1.0, 0.0)]),
        Err(DensityError::Covariance { index: 0 })
    );
    assert_eq!(d(0.1, vec![g(1.0, 1.0)]), Ok(()));
}

#[test]
fn a_rasters_integrals_are_exact() {
    let mut rng = SplitMix64::new(40);
    for _ in 0..30 {
        let (cols, rows) = (
            1 + (rng.next_u64() % 9) as usize,
            1 + (rng.next_u64() % 9) as usize,
        );
        let values: Vec<f64> = (0..rows * cols)
            .map(|_| {
                if rng.uniform() < 0.2 {
                    0.0
                } else {
                    rng.range(0.0, 3.0)
                }
            })
            .collect();
        let r = Raster {
            lo: Vec2::new(-4.0, -3.5),
            hi: Vec2::new(4.5, 4.0),
            cols,
            rows,
            values,
        };
        r.validate().unwrap();
        let d = Density::Grid(r.clone());
        let p = crate::geometry::random_convex(&mut rng, 3.0, 2.5, 7);
        let o = Vec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        let m = d.moments(&p, 0.0, o);
        // a fine midpoint grid: exact but for the cells the boundaries cross
        let (mut mass, mut second) = (0.0, 0.0);
        let h = 0.005;
        for i in 0..2000 {
            for j in 0..2000 {
                let q = Vec2::new(-5.0 + (i as f64 + 0.5) * h, -5.0 + (j as f64 + 0.5) * h);
                if p.contains(q) {
                    let w = d.value(q, 0.0) * h * h;
                    mass += w;
                    second += (q - o).norm_squared() * w;
                }
            }
        }
        assert!(
            (m.mass - mass).abs() < 0.01 * (1.0 + mass),
            "{} {mass}",
            m.mass
        );
        assert!(
            (m.second - second).abs() < 0.05 * (1.0 + second),
            "{} {second}",
            m.second
        );
        // one value everywhere: the polygon's own moments times it
        let flat = Density::Grid(Raster {
            values: vec![2.5; rows * cols],
            ..r
        });
        let inside = ConvexPolygon::centered_box(Vec2::zeros(), Vec2::repeat(3.0)).unwrap();
        let (a, b) = (
            flat.moments(&inside, 0.0, o),
            Density::Uniform.moments(&inside, 0.0, o),
        );
        assert!((a.mass - 2.5 * b.mass).abs() < 1e-9 && (a.second - 2.5 * b.second).abs() < 1e-9);
        assert!((a.first - b.first * 2.5).norm() < 1e-9);
    }
}

#[test]
fn bad_rasters_are_named() {
    let r = |values: Vec<f64>, rows: usize, cols: usize| Raster {
        lo: Vec2::zeros(),
        hi: Vec2::repeat(1.0),
        cols,
        rows,
        values,
    };
    assert_eq!(
        r(vec![1.0; 3], 2, 2).validate(),
        Err(RasterError::Shape {
            values: 3,
            rows: 2,
            cols: 2
        })
    );
    assert_eq!(
        r(vec![1.0, -1.0, 1.0, 1.0], 2, 2).validate(),
        Err(RasterError::Value {
            row: 2,
            col: 2,
            value: -1.0
        })
    );
    assert_eq!(r(vec![0.0; 4], 2, 2).validate(), Err(RasterError::Zero));
    let flipped = Raster {
        lo: Vec2::repeat(1.0),
        hi: Vec2::zeros(),
        ..r(vec![1.0], 1, 1)
    };
    assert_eq!(flipped.validate(), Err(RasterError::Extent));
}
