//! The recording's cost per message kind: one control step of the paper's four
//! agents (poses, command, cell, markers with the tightened cell), and one second of one
//! quadrotor's odometry (1,000 messages), into a file that keeps nothing.

use criterion::{criterion_group, criterion_main, Criterion};
use gvdeploy_mcap::{Compression, Fleet};
use gvdeploy_scenario::steps::StepsLine;
use std::hint::black_box;
use std::io::{Seek, SeekFrom, Write};

/// A file that keeps nothing: the writer's cost without the disk's or a growing buffer's.
#[derive(Default)]
struct Discard {
    at: u64,
    len: u64,
}

impl Write for Discard {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.at += buf.len() as u64;
        self.len = self.len.max(self.at);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Seek for Discard {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        self.at = match pos {
            SeekFrom::Start(p) => p,
            SeekFrom::End(d) => self.len.saturating_add_signed(d),
            SeekFrom::Current(d) => self.at.saturating_add_signed(d),
        };
        Ok(self.at)
    }
}

fn paper() -> (Fleet, StepsLine) {
    let sc = gvdeploy::sim::Scenario::paper();
    let plan = sc.clone().plan().expect("the paper's scenario is valid");
    let tubes = plan.designs().iter().map(|d| d.tube().clone()).collect();
    let mut sim = gvdeploy::sim::Simulation::flown(plan, |_| 0).expect("the paper's fleet");
    let rec = sim.step().clone();
    let every: Vec<usize> = (0..rec.agents.len()).collect();
    (Fleet::of(&sc, tubes), StepsLine::of(&rec, &every))
}

fn recording(c: &mut Criterion) {
    let (fleet, line) = paper();
    let mut rec = gvdeploy_mcap::record(Discard::default(), fleet.clone(), Compression::None)
        .expect("a recording");
    c.bench_function("mcap/paper_step", |b| {
        b.iter(|| rec.step(black_box(&line)).expect("written"))
    });
    let fleet = Fleet {
        odometry: true,
        ..fleet
    };
    let mut rec =
        gvdeploy_mcap::record(Discard::default(), fleet, Compression::None).expect("a recording");
    let state = [
        1.0, 2.0, 5.0, 0.01, -0.02, 0.0, 0.3, 0.2, 0.0, 0.0, 0.0, 0.0,
    ];
    c.bench_function("mcap/odometry_1000", |b| {
        b.iter(|| {
            for k in 0..1000 {
                rec.odometry(0, f64::from(k) * 1e-3, black_box(&state))
                    .expect("written");
            }
        })
    });
}

criterion_group!(benches, recording);
criterion_main!(benches);
