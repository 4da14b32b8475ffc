//! Convex polygon algebra: construction, clipping, sums and differences, on random polygons.

use gvdeploy::geometry::GeometryError as Error;
use gvdeploy::geometry::{ConvexPolygon, HalfPlane, Vec2};
use proptest::prelude::*;

fn poly() -> impl Strategy<Value = ConvexPolygon> {
    (
        prop::collection::vec((-3.0..3.0f64, -3.0..3.0f64), 3..20),
        -2.0..2.0f64,
        -2.0..2.0f64,
    )
        .prop_map(|(pts, cx, cy)| {
            let pts: Vec<Vec2> = pts
                .iter()
                .map(|&(x, y)| Vec2::new(x + cx, y + cy))
                .collect();
            ConvexPolygon::from_points(&pts).unwrap()
        })
        .prop_filter("full", |p| p.area() > 0.1)
}

/// CCW, no duplicate and no collinear vertex.
fn well_formed(p: &ConvexPolygon) -> bool {
    let v = p.vertices();
    let n = v.len();
    n < 3
        || (0..n).all(|i| {
            let (a, b, c) = (v[i], v[(i + 1) % n], v[(i + 2) % n]);
            gvdeploy::geometry::cross(b - a, c - b) > 1e-12
        })
}

proptest! {
    #[test]
    fn hull_is_ccw_and_clean(p in poly()) {
        prop_assert!(well_formed(&p));
        prop_assert!(p.area() > 0.0);
    }

    #[test]
    fn minkowski_sum_support_adds(p in poly(), q in poly(), angle in 0.0..6.3f64) {
        let s = p.minkowski_sum(&q);
        prop_assert!(well_formed(&s));
        let d = Vec2::new(angle.cos(), angle.sin());
        prop_assert!((s.support(d) - p.support(d) - q.support(d)).abs() < 1e-9);
        prop_assert!(s.len() <= p.len() + q.len());
    }

    #[test]
    fn pontryagin_undoes_minkowski(p in poly(), q in poly()) {
        let back = p.minkowski_sum(&q).pontryagin_difference(&q);
        prop_assert!((back.area() - p.area()).abs() < 1e-8);
        prop_assert!(p.is_subset_of(&back, 1e-9) && back.is_subset_of(&p, 1e-9));
    }

    #[test]
    fn pontryagin_difference_is_the_set_of_safe_translations(p in poly(), s in 0.05..0.6f64) {
        let q = ConvexPolygon::centered_box(Vec2::new(0.1, -0.05), Vec2::new(s, 0.5 * s)).unwrap();
        let d = p.pontryagin_difference(&q);
        for &x in d.vertices() {
            prop_assert!(q.translated(x).is_subset_of(&p, 1e-9));
        }
    }

    #[test]
    fn clipping_keeps_the_inside(p in poly(), angle in 0.0..6.3f64, off in -2.0..2.0f64) {
        let h = HalfPlane::new(Vec2::new(angle.cos(), angle.sin()), off).unwrap();
        let c = p.clip(&h);
        prop_assert!(well_formed(&c));
        for &v in c.vertices() {
            prop_assert!(h.value(v) <= 1e-12 && p.margin(v) >= -1e-12);
        }
        let other = p.clip(&HalfPlane::new(-h.normal(), -h.offset()).unwrap());
        prop_assert!((c.area() + other.area() - p.area()).abs() < 1e-9);
    }

    #[test]
    fn halfplanes_round_trip(p in poly()) {
        let hps: Vec<HalfPlane> = p.halfplanes().collect();
        let q = ConvexPolygon::from_halfplanes(&hps).unwrap();
        prop_assert!((q.area() - p.area()).abs() < 1e-9);
        prop_assert_eq!(q.len(), p.len());
    }

    #[test]
    fn margin_is_a_signed_distance(p in poly(), x in -6.0..6.0f64, y in -6.0..6.0f64) {
        let pt = Vec2::new(x, y);
        let m = p.margin(pt);
        prop_assert_eq!(m >= 0.0, p.contains(pt) || m.abs() < 1e-12);
        // moving by less than |m| does not change the side
        let nudge = Vec2::new(0.7, 0.7).normalize() * (0.99 * m.abs());
        prop_assert_eq!(p.margin(pt + nudge) >= 0.0, m >= 0.0);
    }

    #[test]
    fn intersection_is_in_both(p in poly(), q in poly()) {
        let i = p.intersection(&q);
        prop_assert!(i.is_subset_of(&p, 1e-9) && i.is_subset_of(&q, 1e-9));
        prop_assert!(i.area() <= p.area().min(q.area()) + 1e-9);
    }
}

#[test]
fn areas_translation_scaling_support() {
    let r = ConvexPolygon::rectangle(Vec2::new(0.0, 0.0), Vec2::new(2.0, 1.0)).unwrap();
    assert_eq!(r.area(), 2.0);
    assert_eq!(r.centroid(), Some(Vec2::new(1.0, 0.5)));
    assert_eq!(
        r.translated(Vec2::new(1.0, 1.0)).centroid(),
        Some(Vec2::new(2.0, 1.5))
    );
    assert!((r.scaled_about(Vec2::zeros(), 0.5).area() - 0.5).abs() < 1e-15);
    assert_eq!(
        r.scaled_about(Vec2::new(1.0, 1.0), 0.0).vertices(),
        &[Vec2::new(1.0, 1.0)]
    );
    assert_eq!(r.support(Vec2::new(1.0, 1.0)), 3.0);
    assert_eq!(r.margin(Vec2::new(1.0, 0.5)), 0.5);
    assert_eq!(r.margin(Vec2::new(5.0, 5.0)), -5.0);
}

#[test]
fn empty_and_degenerate_results_are_values() {
    let r = ConvexPolygon::rectangle(Vec2::new(0.0, 0.0), Vec2::new(1.0, 1.0)).unwrap();
    let gone = r.clip(&HalfPlane::new(Vec2::new(1.0, 0.0), -1.0).unwrap());
    assert!(gone.is_empty() && gone.area() == 0.0 && gone.centroid().is_none());
    let big = ConvexPolygon::centered_box(Vec2::zeros(), Vec2::new(2.0, 2.0)).unwrap();
    assert!(r.pontryagin_difference(&big).is_empty());
    // a point and a segment are polygons too
    let pt = ConvexPolygon::from_points(&[Vec2::new(1.0, 1.0)]).unwrap();
    let seg = ConvexPolygon::from_points(&[
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(0.5, 0.0),
    ])
    .unwrap();
    assert_eq!(seg.len(), 2);
    let sum = r.minkowski_sum(&seg);
    assert!((sum.area() - 2.0).abs() < 1e-12);
    assert_eq!(r.minkowski_sum(&pt).area(), 1.0);
    assert!(r.minkowski_sum(&ConvexPolygon::empty()).is_empty());
    // a zero-size box is a point
    assert_eq!(
        ConvexPolygon::centered_box(Vec2::zeros(), Vec2::zeros())
            .unwrap()
            .len(),
        1
    );
}

#[test]
fn workspace_checks_name_the_problem() {
    let square = [
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(0.0, 1.0),
    ];
    assert!(ConvexPolygon::from_boundary(&square).is_ok());
    let mut dented = square.to_vec();
    dented.push(Vec2::new(0.5, 0.5));
    assert_eq!(
        ConvexPolygon::from_boundary(&dented),
        Err(Error::NonConvex { index: 4 })
    );
    let line = [
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(2.0, 2.0),
    ];
    assert!(matches!(
        ConvexPolygon::from_boundary(&line),
        Err(Error::DegeneratePolygon { .. })
    ));
    let nan = [
        Vec2::new(f64::NAN, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(0.0, 1.0),
    ];
    assert!(matches!(
        ConvexPolygon::from_boundary(&nan),
        Err(Error::NotFinite { .. })
    ));
    let open = [
        HalfPlane::new(Vec2::new(1.0, 0.0), 1.0).unwrap(),
        HalfPlane::new(Vec2::new(0.0, 1.0), 1.0).unwrap(),
    ];
    assert_eq!(ConvexPolygon::from_halfplanes(&open), Err(Error::Unbounded));
}

#[test]
fn nan_negative_and_inverted_inputs_are_errors_not_geometry() {
    use gvdeploy::voronoi::UncertainRect;
    let (o, nan, inf) = (Vec2::zeros(), f64::NAN, f64::INFINITY);
    for bad in [
        Vec2::new(nan, 0.0),
        Vec2::new(0.0, inf),
        Vec2::new(-inf, 1.0),
    ] {
        assert!(matches!(
            ConvexPolygon::centered_box(bad, Vec2::new(1.0, 1.0)),
            Err(Error::NotFinite { .. })
        ));
        assert!(matches!(
            ConvexPolygon::centered_box(o, bad),
            Err(Error::NotFinite { .. })
        ));
        assert!(matches!(
            ConvexPolygon::rectangle(bad, Vec2::new(2.0, 2.0)),
            Err(Error::NotFinite { .. })
        ));
        assert!(matches!(
            UncertainRect::new(bad, Vec2::new(0.1, 0.1)),
            Err(Error::NotFinite { .. })
        ));
        assert!(matches!(
            UncertainRect::new(o, bad.abs()),
            Err(Error::NotFinite { .. })
        ));
        assert!(matches!(
            HalfPlane::new(bad, 1.0),
            Err(Error::NotFinite { .. })
        ));
        assert!(matches!(
            ConvexPolygon::from_points(&[o, bad, Vec2::new(1.0, 1.0)]),
            Err(Error::NotFinite { .. })
        ));
    }
    assert!(matches!(
        HalfPlane::new(Vec2::new(1.0, 0.0), nan),
        Err(Error::NotFinite { .. })
    ));
    assert_eq!(HalfPlane::new(o, 1.0), Err(Error::ZeroNormal));
    for neg in [Vec2::new(-0.1, 0.2), Vec2::new(0.2, -1e-300)] {
        assert!(matches!(
            ConvexPolygon::centered_box(o, neg),
            Err(Error::NegativeHalfExtent { .. })
        ));
        assert!(matches!(
            UncertainRect::new(o, neg),
            Err(Error::NegativeHalfExtent { .. })
        ));
    }
    assert!(matches!(
        ConvexPolygon::rectangle(Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0)),
        Err(Error::InvertedCorners { .. })
    ));
    // the valid data still build, and the fields stay behind getters
    let r = UncertainRect::new(Vec2::new(1.0, 2.0), Vec2::new(0.0, 0.3)).unwrap();
    assert_eq!(
        (r.center(), r.half_extent()),
        (Vec2::new(1.0, 2.0), Vec2::new(0.0, 0.3))
    );
    let h = HalfPlane::new(Vec2::new(3.0, 4.0), 10.0).unwrap();
    assert_eq!((h.normal(), h.offset()), (Vec2::new(0.6, 0.8), 2.0));
}
