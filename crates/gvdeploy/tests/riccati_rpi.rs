//! The Riccati solver against value iteration, and the RPI sets' invariance on random systems.

use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::riccati::{solve_dare, spectral_radius, RiccatiError};
use gvdeploy::sets::{mrpi, RpiError};
use nalgebra::{DMatrix, Matrix2};
use proptest::prelude::*;

/// The Riccati difference equation iterated from P = Q until it stops moving.
fn value_iteration(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> DMatrix<f64> {
    let mut p = q.clone();
    for _ in 0..100_000 {
        let btp = b.transpose() * &p;
        let k = (r + &btp * b).try_inverse().unwrap() * &btp * a;
        let next = a.transpose() * &p * a - a.transpose() * &p * b * k + q;
        let done = (&next - &p).amax() < 1e-14;
        p = next;
        if done {
            break;
        }
    }
    p
}

#[test]
fn double_integrator_matches_value_iteration() {
    let ts = 0.1;
    let a = DMatrix::from_row_slice(2, 2, &[1.0, ts, 0.0, 1.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.5 * ts * ts, ts]);
    let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 0.5]));
    let r = DMatrix::from_element(1, 1, 0.1);
    let dare = solve_dare(&a, &b, &q, &r).unwrap();
    let reference = value_iteration(&a, &b, &q, &r);
    assert!(
        (&dare.p - &reference).amax() < 1e-9,
        "{} vs {}",
        dare.p,
        reference
    );
    assert!(dare.residual < 1e-9 && dare.closed_loop_radius < 1.0);
}

#[test]
fn three_states_four_inputs() {
    let a = DMatrix::from_row_slice(3, 3, &[1.1, 0.2, 0.0, 0.0, 0.9, 0.3, 0.1, 0.0, 1.05]);
    let b = DMatrix::from_row_slice(
        3,
        4,
        &[1.0, 0.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.2, 0.3, 0.0, 0.0, 1.0],
    );
    let q = DMatrix::identity(3, 3);
    let r = DMatrix::identity(4, 4) * 2.0;
    let lqr = solve_dare(&a, &b, &q, &r).unwrap();
    assert_eq!(lqr.gain.shape(), (4, 3));
    assert!((&lqr.p - value_iteration(&a, &b, &q, &r)).amax() < 1e-9);
    assert!(spectral_radius(&(&a - &b * &lqr.gain)) < 1.0);
}

#[test]
fn unstabilisable_systems_are_refused() {
    let a = DMatrix::identity(2, 2) * 2.0;
    let b = DMatrix::zeros(2, 1);
    let e = solve_dare(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1));
    assert!(
        matches!(e, Err(RiccatiError::NoStabilisingSolution { .. })),
        "{e:?}"
    );
    let e = solve_dare(
        &a,
        &DMatrix::zeros(3, 1),
        &DMatrix::identity(2, 2),
        &DMatrix::identity(1, 1),
    );
    assert!(matches!(e, Err(RiccatiError::Dimension(_))));
}

fn disturbance() -> impl Strategy<Value = ConvexPolygon> {
    prop::collection::vec((0.0..6.3f64, 0.05..1.0f64), 3..9).prop_map(|pts| {
        let mut v: Vec<Vec2> = pts
            .iter()
            .map(|&(t, r)| Vec2::new(r * t.cos(), r * t.sin()))
            .collect();
        v.push(Vec2::zeros());
        // the hull of points around the origin plus a small box: 0 in the interior
        ConvexPolygon::from_points(&v).unwrap().minkowski_sum(
            &ConvexPolygon::centered_box(Vec2::zeros(), Vec2::new(0.01, 0.02)).unwrap(),
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    #[test]
    fn rpi_sets_are_robustly_invariant(
        w in disturbance(),
        radius in 0.0..0.9f64,
        angle in 0.0..3.2f64,
        skew in -0.5..0.5f64,
        eps in prop::sample::select(vec![1e-2, 1e-4, 1e-6]),
    ) {
        // a rotation-scaling with a shear: complex eigenvalues of modulus `radius`, non-normal
        let rot = Matrix2::new(angle.cos(), -angle.sin(), angle.sin(), angle.cos()) * radius;
        let shear = Matrix2::new(1.0, skew, 0.0, 1.0);
        let a = shear * rot * shear.try_inverse().unwrap();
        let rpi = mrpi(&a, &w, eps).unwrap();
        prop_assert!(rpi.epsilon <= eps * (1.0 + 1e-12));
        // A S ⊕ W ⊆ S, vertex by vertex
        let image = rpi.set.linear_image(&a).minkowski_sum(&w);
        for &v in image.vertices() {
            prop_assert!(rpi.set.margin(v) >= -1e-9, "vertex {v:?} of A S ⊕ W outside S by {}", -rpi.set.margin(v));
        }
        // and it contains W (the first step from 0)
        prop_assert!(w.is_subset_of(&rpi.set, 1e-9));
    }
}

#[test]
fn rpi_refuses_unstable_matrices_and_caps_iterations() {
    let w = ConvexPolygon::centered_box(Vec2::zeros(), Vec2::new(0.1, 0.1)).unwrap();
    assert!(matches!(
        mrpi(&Matrix2::new(1.0, 0.1, 0.0, 0.5), &w, 1e-3),
        Err(RpiError::NotSchur { .. })
    ));
    assert!(matches!(
        mrpi(&(Matrix2::identity() * 0.9999), &w, 1e-9),
        Err(RpiError::IterationCap { .. })
    ));
    let off = ConvexPolygon::centered_box(Vec2::new(1.0, 1.0), Vec2::new(0.1, 0.1)).unwrap();
    assert!(matches!(
        mrpi(&(Matrix2::identity() * 0.5), &off, 1e-3),
        Err(RpiError::DisturbanceWithoutOrigin)
    ));
    // a segment (a zero half-extent) is padded, not refused
    let seg = ConvexPolygon::centered_box(Vec2::zeros(), Vec2::new(0.1, 0.0)).unwrap();
    let rpi = mrpi(&(Matrix2::identity() * 0.5), &seg, 1e-6).unwrap();
    assert!((rpi.set.bounding_box().unwrap().1.x - 0.2).abs() < 1e-5);
}
