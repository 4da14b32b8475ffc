//! The paper's scenario end to end on four nonlinear quadrotors (Section IV).

use gvdeploy::plant::{InnerLoopGains, Quadrotor, QuadrotorParams};
use gvdeploy::sim::{Scenario, Simulation};

#[test]
fn papers_claims_hold_on_the_quadrotor_fleet() {
    let params = QuadrotorParams::default();
    let gains = InnerLoopGains::design(&params).unwrap();
    let mut sim = Simulation::new(Scenario::paper(), |x| {
        Quadrotor::with_gains(params.clone(), gains.clone(), x)
    })
    .unwrap();
    let mut last = None;
    while !sim.finished() {
        last = Some(sim.step().clone());
    }
    let m = sim.monitor();
    let alt_err = m.max_altitude_error.unwrap();
    println!(
        "min margin {} at {:?}, min pair {}, fallbacks {}, max altitude error {alt_err}",
        m.min_cell_margin, m.min_cell_margin_at, m.min_pair_distance, m.fallback_steps
    );
    assert!(m.min_cell_margin >= 0.0);
    assert_eq!(m.fallback_steps, 0);
    assert!(alt_err < 0.05);
    let last = last.unwrap();
    for a in &last.agents {
        let d_nc = (a.nominal - a.chebyshev.unwrap()).norm();
        let d_rn = (a.real - a.nominal).norm();
        println!(
            "agent {}: |nominal - chebyshev| = {d_nc:.2e}, |real - nominal| = {d_rn:.4}",
            a.id + 1
        );
        assert!(d_nc < 2e-2);
        if a.id == 3 {
            assert!((d_rn - 0.2828).abs() < 2e-2, "agent 4: {d_rn}");
        } else {
            assert!(d_rn < 2e-2, "agent {}: {d_rn}", a.id + 1);
        }
    }
    assert_eq!(
        sim.plants()
            .iter()
            .map(|p| p.clamped_steps())
            .sum::<usize>(),
        0
    );
}
