//! The quadrotor model: its linearisation at hover is (22)–(27), the inner-loop gains are the
//! paper's, and the inner loops track a velocity reference.

use gvdeploy::geometry::Vec2;
use gvdeploy::plant::{InnerLoopGains, Inputs, Plant, Quadrotor, QuadrotorParams, State};
use nalgebra::{SMatrix, SVector};

#[test]
fn numerical_linearisation_at_hover_recovers_the_subsystems() {
    let p = QuadrotorParams::default();
    let mut x0 = State::zeros();
    x0[2] = 5.0;
    let u0 = Inputs::repeat(p.hover_duty());
    assert!((p.hover_duty() - 0.2861).abs() < 1e-4);
    assert!(
        p.dynamics(&x0, &u0).amax() < 1e-12,
        "hover is an equilibrium"
    );
    let h = 1e-6;
    let a = SMatrix::<f64, 12, 12>::from_fn(|i, j| {
        let mut e = State::zeros();
        e[j] = h;
        (p.dynamics(&(x0 + e), &u0)[i] - p.dynamics(&(x0 - e), &u0)[i]) / (2.0 * h)
    });
    let b = SMatrix::<f64, 12, 4>::from_fn(|i, j| {
        let mut e = Inputs::zeros();
        e[j] = h;
        (p.dynamics(&x0, &(u0 + e))[i] - p.dynamics(&x0, &(u0 - e))[i]) / (2.0 * h)
    });
    // the linear model assembled from (24)–(27), indices into the 12-state vector
    let mut a_ref = SMatrix::<f64, 12, 12>::zeros();
    let mut b_ref = SMatrix::<f64, 12, 4>::zeros();
    let subsystems = p.subsystems();
    let index: [&[usize]; 4] = [&[6, 4, 10], &[7, 3, 9], &[2, 8], &[5, 11]];
    for ((sa, sb), idx) in subsystems.iter().zip(index) {
        for (r, &i) in idx.iter().enumerate() {
            for (c, &j) in idx.iter().enumerate() {
                a_ref[(i, j)] += sa[(r, c)];
            }
            for k in 0..4 {
                b_ref[(i, k)] += sb[(r, k)];
            }
        }
    }
    // kinematics x' = vx, y' = vy (the position integrators of (22))
    a_ref[(0, 6)] = 1.0;
    a_ref[(1, 7)] = 1.0;
    assert!((a - a_ref).amax() < 1e-6, "A:\n{a}\nvs\n{a_ref}");
    assert!((b - b_ref).amax() < 1e-6, "B:\n{b}\nvs\n{b_ref}");
}

#[test]
fn inner_loop_gains_are_the_papers() {
    let g = InnerLoopGains::design(&QuadrotorParams::default()).unwrap();
    println!("pitch gain:\n{}radius {:?}", g.pitch, g.closed_loop_radius);
    // motors 3 and 4 carry the pitch loop with opposite signs, about (0.222, 0.669, 0.091)
    let row3 = g.pitch.row(2);
    for (k, expected) in [0.222, 0.669, 0.091].iter().enumerate() {
        assert!(
            (row3[k].abs() - expected).abs() < 1e-3,
            "pitch gain {k}: {}",
            row3[k]
        );
        assert!((g.pitch[(3, k)] + row3[k]).abs() < 1e-12);
        assert!(g.pitch[(0, k)].abs() < 1e-12 && g.pitch[(1, k)].abs() < 1e-12);
    }
    assert!(
        (g.closed_loop_radius[0] - 0.9959).abs() < 1e-4,
        "slowest pitch eigenvalue {}",
        g.closed_loop_radius[0]
    );
    assert!(g.closed_loop_radius.iter().all(|&r| r < 1.0));
}

#[test]
fn inner_loops_track_a_velocity_reference_and_hold_altitude() {
    let mut q = Quadrotor::new(QuadrotorParams::default(), Vec2::new(1.0, -1.0)).unwrap();
    for _ in 0..50 {
        q.advance(Vec2::new(0.5, -0.3), 0.2);
    }
    let s = q.state();
    let v = SVector::<f64, 2>::new(s[6], s[7]);
    assert!(
        (v - SVector::<f64, 2>::new(0.5, -0.3)).norm() < 0.01,
        "velocity {v}"
    );
    assert!((s[2] - 5.0).abs() < 0.05, "altitude {}", s[2]);
    assert!(s[5].abs() < 1e-6, "yaw {}", s[5]);
    assert_eq!(q.clamped_steps(), 0);
}
