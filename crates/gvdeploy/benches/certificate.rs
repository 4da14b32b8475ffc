//! The quadrotor certificate of `examples/paper-certified.toml`'s loop (one per distinct tube of
//! a validation), and the validation of that scenario as a whole.

use criterion::{criterion_group, criterion_main, Criterion};
use gvdeploy::plant::{certify_quadrotor, CertificateInput, InnerLoopGains, QuadrotorParams};
use gvdeploy::sim::{Guarantee, Scenario};
use nalgebra::Matrix2;
use std::hint::black_box;

fn bench_certificate(c: &mut Criterion) {
    let p = QuadrotorParams::default();
    let gains = InnerLoopGains::design(&p).unwrap();
    let input = CertificateInput {
        ts: 0.2,
        k: Matrix2::identity() * -0.3672,
        l: Matrix2::identity() * 0.5,
        half_extent: [0.2, 0.2],
        input_change: [0.05, 0.05],
        altitude_bound: 0.5,
    };
    c.bench_function("certify_quadrotor/paper_certified", |b| {
        b.iter(|| black_box(certify_quadrotor(&p, &gains, black_box(&input)).is_ok()))
    });
    let mut s = Scenario::paper();
    s.controller.guarantee = Guarantee::Rectangle;
    s.controller.tube.l = Matrix2::identity() * 0.5;
    s.controller.tube.gain_lambda = 0.99;
    s.controller.agent.mpc.input_change = Some(0.05);
    let mut g = c.benchmark_group("validate");
    g.sample_size(20);
    g.bench_function("paper_certified", |b| {
        b.iter(|| black_box(s.clone().plan().is_ok()))
    });
    g.finish();
}

criterion_group!(benches, bench_certificate);
criterion_main!(benches);
