//! The Goldfarb–Idnani solver against Clarabel on thousands of random instances of the MPC's QP.

use gvdeploy::design::TubeDesign;
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::mpc::{MpcConfig, TubeMpc};
use gvdeploy::qp::{solve_with_clarabel, GoldfarbIdnani, QpSettings, QpStatus};

use gvdeploy::rng::SplitMix64 as Rng;

#[test]
fn active_set_agrees_with_clarabel_on_random_mpc_qps() {
    let design = TubeDesign::paper().unwrap();
    let mut mpc = TubeMpc::new(&design, &MpcConfig::paper()).unwrap();
    // the same with a limit on the change of v̄ per period (a quadrotor's)
    let delta = 0.4;
    let limited_config = MpcConfig {
        input_change: Some(delta),
        ..MpcConfig::paper()
    };
    let mut limited = TubeMpc::new(&design, &limited_config).unwrap();
    let mut gi: Option<GoldfarbIdnani> = None;
    let mut rng = Rng::new(7);
    let (mut optimal, mut infeasible, mut trivial, mut limited_optimal) = (0, 0, 0, 0);
    for case in 0..12_000 {
        // a random convex cell of 3 to 12 vertices around a random centre, 1 to 5 m across
        let c = Vec2::new(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0));
        let size = rng.range(1.5, 12.0);
        let k = 3 + (rng.uniform() * 10.0) as usize;
        let pts: Vec<Vec2> = (0..k)
            .map(|_| {
                let t = rng.range(0.0, std::f64::consts::TAU);
                c + Vec2::new(t.cos(), t.sin()) * size * rng.range(0.5, 1.0)
            })
            .collect();
        let cell = ConvexPolygon::from_points(&pts).unwrap();
        let obj = c + Vec2::new(rng.range(-0.5, 0.5), rng.range(-0.5, 0.5));
        let lambda = if rng.uniform() < 0.5 {
            rng.range(0.01, 0.15)
        } else {
            rng.range(0.15, 0.95)
        };
        let sets = design.tightened_sets(&cell, obj, lambda);
        if sets.x.is_empty() {
            trivial += 1;
            continue;
        }
        // start at a random point of X (a random convex combination of its vertices), or
        // anywhere near the cell (then often trivially infeasible)
        let x0 = if rng.uniform() < 0.9 {
            let w: Vec<f64> = sets
                .x
                .vertices()
                .iter()
                .map(|_| rng.uniform().powi(3))
                .collect();
            let total: f64 = w.iter().sum();
            sets.x
                .vertices()
                .iter()
                .zip(&w)
                .map(|(v, wi)| v * (wi / total))
                .sum()
        } else {
            c + Vec2::new(rng.range(-1.2, 1.2), rng.range(-1.2, 1.2)) * size
        };
        let with_limit = rng.uniform() < 0.4;
        let v_prev = Vec2::new(rng.range(-3.0, 3.0), rng.range(-3.0, 3.0));
        let target = if with_limit { &mut limited } else { &mut mpc };
        let Some(qp) = target.build(x0, v_prev, obj, &sets.x, &sets.terminal) else {
            trivial += 1;
            continue;
        };
        let solver = gi.get_or_insert_with(|| {
            GoldfarbIdnani::new(qp.n(), qp.h(), QpSettings::default()).unwrap()
        });
        let mut za = vec![0.0; qp.n()];
        let mut zc = vec![0.0; qp.n()];
        let sa = solver.solve(&qp, &mut za).unwrap().status;
        let sc = solve_with_clarabel(&qp, &mut zc).unwrap().status;
        assert_eq!(sa, sc, "case {case}: verdicts differ");
        match sa {
            QpStatus::Optimal => {
                optimal += 1;
                let diff = za
                    .iter()
                    .zip(&zc)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                let obj = |z: &[f64]| {
                    let mut v = 0.0;
                    for i in 0..qp.n() {
                        v += qp.f()[i] * z[i];
                        for j in 0..qp.n() {
                            v += 0.5 * z[i] * qp.h()[i * qp.n() + j] * z[j];
                        }
                    }
                    v
                };
                let viol = |z: &[f64]| {
                    (0..qp.m())
                        .map(|r| {
                            (0..qp.n())
                                .map(|c| qp.g()[r * qp.n() + c] * z[c])
                                .sum::<f64>()
                                - qp.b()[r]
                        })
                        .fold(f64::NEG_INFINITY, f64::max)
                };
                assert!(
                    diff < 1e-6,
                    "case {case}: inputs differ by {diff}; objective {} vs {}, violation {} vs {}",
                    obj(&za),
                    obj(&zc),
                    viol(&za),
                    viol(&zc)
                );
                if with_limit {
                    // the limit read off the input, not off the rows that encode it
                    let change = (za[0] - v_prev.x).abs().max((za[1] - v_prev.y).abs());
                    assert!(change <= delta + 1e-7, "case {case}: change {change}");
                    limited_optimal += 1;
                }
            }
            QpStatus::Infeasible => infeasible += 1,
            other => panic!("case {case}: {other:?}"),
        }
    }
    println!(
        "optimal {optimal} ({limited_optimal} with a change limit), infeasible {infeasible}, \
         trivially infeasible {trivial}"
    );
    assert!(
        optimal > 3000 && infeasible > 250 && limited_optimal > 1000,
        "optimal {optimal}, infeasible {infeasible}"
    );
}

#[test]
fn mismatched_dimensions_are_errors_for_both_solvers() {
    use gvdeploy::qp::{DenseQp, QpError};
    let h = [2.0, 0.0, 0.0, 2.0];
    let (f, g, b) = ([1.0, -1.0], [1.0, 1.0, -1.0, 0.0], [1.0, 0.0]);
    for (n, m, hh, ff, gg, bb, what) in [
        (2, 2, &h[..3], &f[..], &g[..], &b[..], "H"),
        (2, 2, &h[..], &f[..1], &g[..], &b[..], "f"),
        (2, 2, &h[..], &f[..], &g[..3], &b[..], "G"),
        (2, 3, &h[..], &f[..], &g[..], &b[..], "G"),
        (2, 2, &h[..], &f[..], &g[..], &b[..1], "b"),
    ] {
        match DenseQp::new(n, m, hh, ff, gg, bb) {
            Err(QpError::Dimension { what: w, .. }) => assert_eq!(w, what),
            other => panic!("{what}: {other:?}"),
        }
    }
    assert_eq!(
        DenseQp::new(0, 0, &[], &[], &[], &[]).unwrap_err(),
        QpError::NoVariables
    );
    let qp = DenseQp::new(2, 2, &h, &f, &g, &b).unwrap();
    let mut wrong = [0.0; 3];
    assert!(matches!(
        solve_with_clarabel(&qp, &mut wrong),
        Err(QpError::Dimension { what: "z", .. })
    ));
    let mut solver = GoldfarbIdnani::new(2, &h, QpSettings::default()).unwrap();
    assert!(solver.solve(&qp, &mut wrong).is_err());
    let mut three = GoldfarbIdnani::new(
        3,
        &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        QpSettings::default(),
    )
    .unwrap();
    assert!(three.solve(&qp, &mut [0.0; 3]).is_err());
    // the right sizes solve
    let mut z = [0.0; 2];
    let sol = solver.solve(&qp, &mut z).unwrap();
    assert_eq!(sol.status, QpStatus::Optimal);
    assert!(sol.iterations >= 1);
}
