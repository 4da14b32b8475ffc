use super::*;
use crate::plant::quadrotor::Inputs;
use crate::rng::SplitMix64;

fn input(l: f64, k: f64, delta: f64) -> CertificateInput {
    CertificateInput {
        ts: 0.2,
        k: Matrix2::identity() * k,
        l: Matrix2::identity() * l,
        half_extent: [0.2, 0.2],
        input_change: [delta, delta],
        altitude_bound: 0.5,
    }
}

fn paper() -> (QuadrotorParams, InnerLoopGains) {
    let p = QuadrotorParams::default();
    let g = InnerLoopGains::design(&p).unwrap();
    (p, g)
}

/// The linear gains against the independent figures of issue 19 (linearised hover cascade, one
/// axis, 1 ms resolution, worst over the phase): `r → |x − x̄|` and `Δv̄ → |x − x̄|`.
#[test]
fn the_linear_gains_match_an_independent_computation() {
    let (p, g) = paper();
    for (l, k, r_gain, change_gain) in [
        (1.0, -4.6818, 5.68, 3.55),
        (0.5, -4.6818, 2.23, 2.11),
        (1.0, -1.0, 1.06, 1.97),
    ] {
        let planar = PlanarLoop::new(
            &p,
            &g,
            0.2,
            &(Matrix2::identity() * k),
            &(Matrix2::identity() * l),
        );
        let periods = settle_periods(planar.spectral_radius(), planar.steps()).unwrap();
        let pg = planar.gains(periods, [0.2, 0.2], [0.1, 0.1]);
        for i in 0..2 {
            assert!(
                (pg.error_gain[i][i] - r_gain).abs() < 0.01,
                "{l} {k}: {:?}",
                pg.error_gain
            );
            assert!(
                (pg.change_gain[i][i] - change_gain).abs() < 0.01,
                "{l} {k}: {:?}",
                pg.change_gain
            );
            // the axes do not couple at hover with diagonal gains
            assert!(pg.error_gain[i][1 - i] < 1e-9 && pg.change_gain[i][1 - i] < 1e-9);
        }
    }
}

#[test]
fn the_papers_tuning_is_not_certified_for_its_rectangle() {
    let (p, g) = paper();
    let c = certify_quadrotor(&p, &g, &input(1.0, -4.6818, 0.526));
    assert!(
        matches!(c, Err(CertificateFailure::EnvelopeOpen { .. })),
        "{c:?}"
    );
}

#[test]
fn a_slow_tube_with_a_small_input_change_is_certified() {
    let (p, g) = paper();
    let c = certify_quadrotor(&p, &g, &input(0.5, -0.367, 0.05)).unwrap();
    for i in 0..2 {
        let parts = c.from_errors[i] + c.from_input_change[i] + c.from_residual[i];
        assert!((c.deviation[i] - parts).abs() < 1e-12);
        // the first estimate's error alone is a full rectangle
        assert!(c.from_errors[i] >= 0.2 && c.deviation[i] < 0.6, "{c:?}");
    }
    assert!(c.duty < c.headroom && c.altitude_error < 0.5, "{c:?}");
    assert!(c.envelope.pitch < 0.2 && c.envelope.roll < 0.2, "{c:?}");
}

/// The closed-form residual bounds against the residual itself, `f(X, U) − (A X + B u)`, at
/// random states and duties inside random envelopes (seeded), and at the envelope's corners.
#[test]
fn the_residual_bounds_hold_at_random_states_inside_their_envelope() {
    let mut rng = SplitMix64::new(0x5eed);
    for case in 0..2000 {
        let mut p = QuadrotorParams::default();
        if case % 2 == 1 {
            p.inertia = [
                rng.range(0.01, 0.1),
                rng.range(0.01, 0.1),
                rng.range(0.01, 0.1),
            ];
            p.mass = rng.range(0.5, 3.0);
        }
        let env = Envelope {
            roll: rng.range(0.0, 0.9),
            pitch: rng.range(0.0, 0.9),
            yaw: rng.range(0.0, 0.9),
            rates: [
                rng.range(0.0, 5.0),
                rng.range(0.0, 5.0),
                rng.range(0.0, 5.0),
            ],
            thrust_sum: rng.range(0.0, 0.4),
            duty: rng.range(0.0, 0.2),
        };
        let bound = residual_bounds(&p, &env);
        for draw in 0..50 {
            let pick = |rng: &mut SplitMix64, b: f64| {
                if draw < 8 {
                    if rng.range(0.0, 1.0) < 0.5 {
                        -b
                    } else {
                        b
                    }
                } else {
                    rng.range(-b, b)
                }
            };
            let mut x = crate::plant::State::zeros();
            x[3] = pick(&mut rng, env.roll);
            x[4] = pick(&mut rng, env.pitch);
            x[5] = pick(&mut rng, env.yaw);
            for i in 0..3 {
                x[9 + i] = pick(&mut rng, env.rates[i]);
            }
            let mut u = Inputs::from_fn(|_, _| pick(&mut rng, env.duty));
            let sum = u.sum();
            if sum.abs() > env.thrust_sum {
                u.add_scalar_mut((sum.clamp(-env.thrust_sum, env.thrust_sum) - sum) / 4.0);
            }
            if u.iter().any(|v| v.abs() > env.duty) {
                continue;
            }
            let mg = p.mass * p.gravity;
            let comp = mg * (1.0 - x[4].cos() * x[3].cos()) / (4.0 * p.motor_gain);
            let duty = u.add_scalar(p.hover_duty() + comp);
            let f = p.dynamics(&x, &duty);
            let (k, arm, c, m) = (p.motor_gain, p.arm, p.moment_coeff, p.mass);
            let [ix, iy, iz] = p.inertia;
            let d = [
                f[6] - p.gravity * x[4],
                f[7] + p.gravity * x[3],
                f[8] - k / m * u.sum(),
                f[3] - x[9],
                f[4] - x[10],
                f[5] - x[11],
                f[9] - k * arm * (u[0] - u[1]) / ix,
                f[10] - k * arm * (u[2] - u[3]) / iy,
                f[11] - k * c * (-u[0] - u[1] + u[2] + u[3]) / iz,
            ];
            let b = [
                bound.vx,
                bound.vy,
                bound.vz,
                bound.roll,
                bound.pitch,
                bound.yaw,
                bound.rate[0],
                bound.rate[1],
                bound.rate[2],
            ];
            for (i, (di, bi)) in d.iter().zip(b).enumerate() {
                assert!(
                    di.abs() <= bi * (1.0 + 1e-12) + 1e-12,
                    "case {case} channel {i}: {di} > {bi} at {x:?} {u:?}"
                );
            }
        }
    }
}
