//! The Chebyshev centre (LP (20)) against an independent brute force on random polygons.

use gvdeploy::chebyshev::chebyshev_center;
use gvdeploy::geometry::{ConvexPolygon, HalfPlane, Vec2};
use proptest::prelude::*;

/// Brute force: the LP optimum is attained where three constraints are tight; try all triples.
fn brute_force_radius(p: &ConvexPolygon) -> f64 {
    let h: Vec<HalfPlane> = p.halfplanes().collect();
    let mut best: f64 = 0.0;
    for i in 0..h.len() {
        for j in i + 1..h.len() {
            for k in j + 1..h.len() {
                let m = nalgebra::Matrix3::new(
                    h[i].normal().x,
                    h[i].normal().y,
                    1.0,
                    h[j].normal().x,
                    h[j].normal().y,
                    1.0,
                    h[k].normal().x,
                    h[k].normal().y,
                    1.0,
                );
                let Some(inv) = m.try_inverse() else { continue };
                let s = inv * nalgebra::Vector3::new(h[i].offset(), h[j].offset(), h[k].offset());
                let c = Vec2::new(s.x, s.y);
                if h.iter().all(|hp| hp.value(c) + s.z <= 1e-9) {
                    best = best.max(s.z);
                }
            }
        }
    }
    best
}

proptest! {
    #[test]
    fn matches_brute_force(pts in prop::collection::vec((-3.0..3.0f64, -3.0..3.0f64), 3..25)) {
        let pts: Vec<Vec2> = pts.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        let p = ConvexPolygon::from_points(&pts).unwrap();
        prop_assume!(p.area() > 1e-3);
        let ball = chebyshev_center(&p).unwrap();
        prop_assert!((ball.radius - brute_force_radius(&p)).abs() < 1e-9);
        prop_assert!((p.margin(ball.center) - ball.radius).abs() < 1e-9);
    }
}

#[test]
fn rectangles_take_the_middle_of_the_segment_of_centres() {
    let r = ConvexPolygon::rectangle(Vec2::new(-1.0, 0.0), Vec2::new(5.0, 2.0)).unwrap();
    let ball = chebyshev_center(&r).unwrap();
    assert!((ball.radius - 1.0).abs() < 1e-12);
    assert!((ball.center - Vec2::new(2.0, 1.0)).norm() < 1e-12);
    let tall = ConvexPolygon::rectangle(Vec2::new(0.0, -4.0), Vec2::new(1.0, 4.0)).unwrap();
    let ball = chebyshev_center(&tall).unwrap();
    assert!((ball.center - Vec2::new(0.5, 0.0)).norm() < 1e-12);
    // a strip closed by a slanted edge: the centre moves continuously with the slant
    let trap = ConvexPolygon::from_points(&[
        Vec2::new(0.0, 0.0),
        Vec2::new(6.0, 0.0),
        Vec2::new(6.0, 2.0),
        Vec2::new(0.0, 2.0),
        Vec2::new(-0.5, 1.0),
    ])
    .unwrap();
    assert!((chebyshev_center(&trap).unwrap().radius - 1.0).abs() < 1e-12);
}

#[test]
fn triangle_gives_the_incircle_and_degenerate_cases_are_handled() {
    let t = ConvexPolygon::from_points(&[
        Vec2::new(0.0, 0.0),
        Vec2::new(3.0, 0.0),
        Vec2::new(0.0, 4.0),
    ])
    .unwrap();
    let ball = chebyshev_center(&t).unwrap();
    assert!(
        (ball.radius - 1.0).abs() < 1e-12 && (ball.center - Vec2::new(1.0, 1.0)).norm() < 1e-12
    );
    assert!(chebyshev_center(&ConvexPolygon::empty()).is_none());
    let seg = ConvexPolygon::from_points(&[Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0)]).unwrap();
    assert_eq!(chebyshev_center(&seg).unwrap().center, Vec2::new(1.0, 0.0));
}
