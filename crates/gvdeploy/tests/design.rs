//! Tube design on the paper's data and on others: the spec's [derived] figures.

use gvdeploy::design::DesignError as Error;
use gvdeploy::design::{DesignParams, TubeDesign, TubeSettings};
use gvdeploy::geometry::{ConvexPolygon, Vec2};

fn is_box(p: &ConvexPolygon, rx: f64, ry: f64, tol: f64) -> bool {
    let (lo, hi) = p.bounding_box().unwrap();
    p.len() == 4
        && (hi.x - rx).abs() < tol
        && (lo.x + rx).abs() < tol
        && (hi.y - ry).abs() < tol
        && (lo.y + ry).abs() < tol
}

#[test]
fn papers_design_reproduces_the_derived_figures() {
    let d = TubeDesign::paper().unwrap();
    assert!((d.p()[(0, 0)] - 21.5831).abs() < 1e-4 && (d.p()[(1, 1)] - 21.5831).abs() < 1e-4);
    assert!(d.p()[(0, 1)].abs() < 1e-9);
    println!("K = {}", d.k());
    assert!(
        (d.k()[(0, 0)] + 4.6818).abs() < 1e-3 && (d.k()[(1, 1)] + 4.6818).abs() < 1e-3,
        "K = {}",
        d.k()
    );
    assert!(d.k()[(0, 1)].abs() < 1e-3 && d.k()[(1, 0)].abs() < 1e-3);
    assert!(is_box(d.s(), 0.4272, 0.4272, 1e-4), "S = {:?}", d.s());
    assert!(is_box(d.s_sum(), 0.6272, 0.6272, 1e-4));
    assert!(is_box(d.ks(), 2.0, 2.0, 1e-3), "KS = {:?}", d.ks());
    assert!(is_box(d.u_tightened(), 3.0, 3.0, 1e-3));
    assert!(is_box(d.w_tightened(), 4.3728, 4.3728, 1e-4));
    assert_eq!(d.s_tilde(), d.r0());
    assert!(d.rpi().epsilon <= 1e-6);
}

#[test]
fn rho_below_the_bound_is_reported_infeasible() {
    let params = DesignParams {
        settings: TubeSettings {
            gain_rho: 0.56,
            ..TubeSettings::paper()
        },
        ..DesignParams::paper()
    };
    match TubeDesign::new(params) {
        Err(e @ Error::LmiInfeasible { .. }) => {
            let msg = e.to_string();
            assert!(
                msg.contains("0.56") && msg.contains("lambda = 0.1") && msg.contains("0.5657"),
                "{msg}"
            );
        }
        other => panic!("expected infeasible, got {other:?}"),
    }
}

#[test]
fn non_square_rectangles() {
    let base = DesignParams {
        half_extent: Vec2::new(0.1, 0.3),
        ..DesignParams::paper()
    };
    assert!(matches!(
        TubeDesign::new(base.clone()),
        Err(Error::LmiInfeasible { .. })
    ));
    let d = TubeDesign::new(DesignParams {
        settings: TubeSettings {
            gain_rho: 0.64,
            ..base.settings.clone()
        },
        ..base
    })
    .unwrap();
    assert!(
        (d.k()[(0, 0)] + 4.7289).abs() < 1e-3 && (d.k()[(1, 1)] + 4.7289).abs() < 1e-3,
        "K = {}",
        d.k()
    );
    assert!(
        is_box(d.s(), 0.2115, 0.6344, 1e-4),
        "S = {:?}",
        d.s().bounding_box()
    );
}

#[test]
fn tightened_sets_for_a_cell() {
    let d = TubeDesign::paper().unwrap();
    let cell = ConvexPolygon::rectangle(Vec2::new(0.0, 0.0), Vec2::new(5.0, 5.0)).unwrap();
    let sets = d.tightened_sets(&cell, Vec2::new(2.5, 2.5), 0.95);
    assert!(is_box(
        &sets.x.translated(Vec2::new(-2.5, -2.5)),
        2.5 - 0.6272,
        2.5 - 0.6272,
        1e-4
    ));
    let r = 0.95 * 2.5 - 0.6272;
    assert!(is_box(
        &sets.terminal.translated(Vec2::new(-2.5, -2.5)),
        r,
        r,
        1e-4
    ));
}

#[test]
fn a_general_observer_gain_gets_its_invariant_set_by_the_rpi_algorithm() {
    // L = 0.5 I: x̃⁺ = 0.5 x̃ − 0.5 r, so S̃ = Σ 0.5^(i+1) R0 = R0, and W_e = L (S̃ ⊕ R0) = R0
    let params = DesignParams {
        settings: TubeSettings {
            l: nalgebra::Matrix2::identity() * 0.5,
            ..TubeSettings::paper()
        },
        ..DesignParams::paper()
    };
    let d = TubeDesign::new(params).unwrap();
    assert!(d.s_tilde_rpi().is_some());
    assert!(
        is_box(d.s_tilde(), 0.2, 0.2, 1e-5),
        "S~ = {:?}",
        d.s_tilde().bounding_box()
    );
    assert!(is_box(d.w_e(), 0.2, 0.2, 1e-5));
    assert!(d.s_tilde().is_subset_of(d.s_sum(), 1e-12));
}

/// The no-gain refusal against the exact per-axis inequality `2 l h_j < Ts v_max_j` (for
/// `L = l I` the observer's set is `R0`, so `L (S̃ ⊕ R0) = 2 l R0`), on 300 seeded random
/// designs; where it refuses, random feedbacks `K` (diagonal and full, `I + Ts K` Schur) are
/// tried by brute force and each leaves `U ⊖ K S` without an interior, as the proof says.
#[test]
fn no_gain_refusal_matches_the_exact_inequality_and_brute_force() {
    use gvdeploy::rng::SplitMix64;
    use gvdeploy::sets::mrpi;
    use nalgebra::Matrix2;
    let mut rng = SplitMix64::new(21);
    let (mut refused, mut designed) = (0, 0);
    for case in 0..300 {
        let l = rng.range(0.2, 1.0);
        let params = DesignParams {
            settings: TubeSettings {
                ts: rng.range(0.05, 0.5),
                l: Matrix2::identity() * l,
                v_max: Vec2::new(rng.range(0.3, 8.0), rng.range(0.3, 8.0)),
                gain_rho: rng.range(0.3, 1.0),
                ..TubeSettings::paper()
            },
            half_extent: Vec2::new(rng.range(0.05, 1.0), rng.range(0.05, 1.0)),
            ..DesignParams::paper()
        };
        let reach = params.settings.v_max * params.settings.ts;
        let disturbance = params.half_extent * (2.0 * l);
        let beyond = (0..2).any(|j| disturbance[j] >= reach[j]);
        let result = TubeDesign::new(params.clone());
        let said = matches!(result, Err(Error::DisturbanceBeyondInput { .. }));
        assert_eq!(said, beyond, "case {case}: {params:?}: {result:?}");
        if !beyond {
            designed += usize::from(result.is_ok());
            continue;
        }
        refused += 1;
        let r0 = ConvexPolygon::centered_box(Vec2::zeros(), params.half_extent).unwrap();
        let w = r0.minkowski_sum(&r0).linear_image(&params.settings.l);
        let u = ConvexPolygon::centered_box(Vec2::zeros(), params.settings.v_max).unwrap();
        for _ in 0..20 {
            // closed-loop poles of each axis in (-0.9, 0.9), plus a random coupling
            let mut k = Matrix2::from_fn(|i, j| {
                if i == j {
                    (rng.range(-0.9, 0.9) - 1.0) / params.settings.ts
                } else {
                    0.0
                }
            });
            if rng.uniform() < 0.5 {
                k[(0, 1)] = rng.range(-0.3, 0.3) / params.settings.ts;
            }
            let a_e = Matrix2::identity() + k * params.settings.ts;
            let Ok(s) = mrpi(&a_e, &w, 1e-4) else {
                continue;
            };
            let tightened = u.pontryagin_difference(&s.set.linear_image(&k));
            assert!(
                !tightened.is_full_dimensional(),
                "case {case}: K = {k} leaves U ⊖ K S an interior: {tightened:?}"
            );
        }
    }
    assert!(
        refused > 30 && designed > 30,
        "{refused} refused, {designed} designed"
    );
}
