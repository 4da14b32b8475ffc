//! The trajectory's fast formatter against `std`'s, and its rows read back.

use super::{write_rows as trajectory_rows, TrajectoryRow};
use gvdeploy::geometry::Vec2;
use gvdeploy::plant::{Inputs, Plant, Quadrotor, QuadrotorParams, QuadrotorSample, State};
use std::io::Write;

/// The rows as the command line wrote them before the writer thread (`{:.3}` and `{:.6}`).
fn rows_with_std(logs: &[(usize, Vec<QuadrotorSample>)]) -> String {
    let mut w = Vec::new();
    let n = logs.iter().map(|(_, l)| l.len()).min().unwrap_or(0);
    for k in 0..n {
        for (i, log) in logs {
            let s = &log[k];
            write!(w, "{:.3},{}", s.t, i + 1).unwrap();
            for v in s.state.iter().chain(s.duty.iter()) {
                write!(w, ",{v:.6}").unwrap();
            }
            writeln!(w).unwrap();
        }
    }
    String::from_utf8(w).unwrap()
}

/// Both texts parsed, every field compared as an f64 to the last bit, and as bytes.
fn same_values(logs: &[(usize, Vec<QuadrotorSample>)]) {
    let mut fast = Vec::new();
    trajectory_rows(&mut fast, logs);
    let (fast, slow) = (String::from_utf8(fast).unwrap(), rows_with_std(logs));
    assert_eq!(fast.lines().count(), slow.lines().count());
    for (a, b) in fast.lines().zip(slow.lines()) {
        let parse = |l: &str| -> Vec<u64> {
            (l.split(','))
                .map(|v| v.parse::<f64>().unwrap().to_bits())
                .collect()
        };
        assert_eq!(parse(a), parse(b), "{a}\n{b}");
    }
    assert!(fast == slow);
}

#[test]
fn a_flights_samples_are_written_as_std_writes_them() {
    // two quadrotors flying a second of the paper's inner loops, logged at every 1 ms step
    let mut logs = Vec::new();
    for (i, (x, y, vx, vy)) in [(0.0, 0.0, 1.5, -0.7), (2.0, -1.0, -3.0, 2.0)]
        .into_iter()
        .enumerate()
    {
        let mut q = Quadrotor::new(QuadrotorParams::default(), Vec2::new(x, y))
            .unwrap()
            .log_every(1);
        for _ in 0..5 {
            q.advance(Vec2::new(vx, vy), 0.2);
        }
        logs.push((i, q.take_samples()));
    }
    assert_eq!(logs[0].1.len(), 1001);
    same_values(&logs);
}

#[test]
fn awkward_values_are_written_as_std_writes_them() {
    // a seeded campaign: ties at 6 and 3 decimals, huge, tiny, negative zero, non-finite
    let mut rng = gvdeploy::rng::SplitMix64::new(0x7ac3);
    let mut next = || rng.next_u64();
    let mut log = Vec::new();
    for k in 0..20_000 {
        let mut s = QuadrotorSample {
            t: (next() % 1_000_000) as f64 * 5e-4,
            state: State::zeros(),
            duty: Inputs::zeros(),
        };
        for v in s.state.iter_mut().chain(s.duty.iter_mut()) {
            let bits = next();
            *v = match bits % 6 {
                0 => f64::from_bits(next()),
                1 => (next() % 2_000_000) as f64 * 5e-7 - 0.5,
                2 => ((next() >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 1e3,
                3 => [-0.0, f64::NAN, f64::INFINITY, 1e300, -1e-300][k % 5],
                4 => (next() % 100_000) as f64 / 1024.0,
                _ => ((next() % 2_000_001) as f64 - 1e6) * 1e-6,
            };
        }
        log.push(s);
    }
    // NaN has no bits to compare: its text is std's
    let finite: Vec<QuadrotorSample> = log
        .iter()
        .filter(|s| s.state.iter().chain(s.duty.iter()).all(|v| !v.is_nan()))
        .copied()
        .collect();
    same_values(&[(0, finite)]);
    let mut fast = Vec::new();
    trajectory_rows(&mut fast, &[(3, log.clone())]);
    assert!(String::from_utf8(fast).unwrap() == rows_with_std(&[(3, log)]));
}

#[test]
fn rows_read_back_as_written() {
    let mut q = Quadrotor::new(QuadrotorParams::default(), Vec2::new(1.0, -2.0))
        .unwrap()
        .log_every(10);
    q.advance(Vec2::new(0.5, 0.2), 0.2);
    let logs = vec![(4, q.take_samples())];
    let mut out = Vec::new();
    trajectory_rows(&mut out, &logs);
    let text = String::from_utf8(out).unwrap();
    let rows: Vec<TrajectoryRow> = text
        .lines()
        .map(|l| TrajectoryRow::parse(l).unwrap())
        .collect();
    assert_eq!(rows.len(), logs[0].1.len());
    let (s, r) = (&logs[0].1[3], &rows[3]);
    assert_eq!(r.agent, 5);
    assert!((r.t - s.t).abs() <= 5e-4 && (r.values[0] - s.state[0]).abs() <= 5e-7);
    assert!(TrajectoryRow::parse("0.0,1").is_err());
}
