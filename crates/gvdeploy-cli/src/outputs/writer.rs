//! The run's streamed files on a thread of their own, beside the simulation: `steps.jsonl`,
//! `positions.csv` (formatted by the simulation's thread, written here) and `trajectory.csv`
//! (its 1 ms samples sent raw and formatted here with [`crate::outputs::fastfmt`]). A bounded channel
//! gives back-pressure: the simulation waits when the writer is 64 jobs behind, so memory stays
//! bounded however fast it runs.

use crate::outputs::fastfmt::Digits;
use anyhow::{Context, Result};
use gvdeploy::plant::QuadrotorSample;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::sync::mpsc::{sync_channel, SyncSender};
use std::thread::JoinHandle;

/// One piece of work for the writer.
pub enum Job {
    /// Lines of `steps.jsonl`.
    Steps(Vec<u8>),
    /// Rows of `positions.csv`.
    Positions(Vec<u8>),
    /// New 1 ms samples, per logged agent (0-based) in fleet order, the same count each.
    Samples(Vec<(usize, Vec<QuadrotorSample>)>),
}

/// The paths of the files the writer may write (in the staging directory).
pub struct Paths {
    pub steps: Option<PathBuf>,
    pub positions: Option<PathBuf>,
    pub trajectory: Option<PathBuf>,
}

/// The writer thread's end of the run.
pub struct Writer {
    tx: Option<SyncSender<Job>>,
    handle: Option<JoinHandle<Result<bool>>>,
}

const BUFFER: usize = 1 << 20;

fn open(path: &PathBuf, header: &str) -> Result<BufWriter<File>> {
    let f = File::create(path).with_context(|| format!("cannot write {}", path.display()))?;
    let mut w = BufWriter::with_capacity(BUFFER, f);
    w.write_all(header.as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(w)
}

/// Rows of `trajectory.csv`: `t` to 3 decimals, the agent from 1, the 12 states and 4 duty
/// cycles to 6 decimals (as `{:.3}` and `{:.6}` print them).
fn trajectory_rows(out: &mut Vec<u8>, logs: &[(usize, Vec<QuadrotorSample>)]) {
    let n = logs.iter().map(|(_, l)| l.len()).min().unwrap_or(0);
    out.reserve(n * logs.len() * 160);
    let mut w = Digits::new(out);
    for k in 0..n {
        for (i, log) in logs {
            let s = &log[k];
            w.fixed::<3>(s.t);
            w.byte(b',');
            w.u64(*i as u64 + 1);
            for &v in s.state.iter().chain(s.duty.iter()) {
                w.byte(b',');
                w.fixed::<6>(v);
            }
            w.byte(b'\n');
        }
    }
}

impl Writer {
    /// Opens the files and starts the thread; `positions` gets its header now, `trajectory`
    /// only if samples come (returned by [`Writer::finish`]).
    pub fn start(paths: Paths) -> Result<Self> {
        let mut steps = paths.steps.as_ref().map(|p| open(p, "")).transpose()?;
        let header = format!("{}\n", gvdeploy_scenario::positions::HEADER);
        let mut positions = paths
            .positions
            .as_ref()
            .map(|p| open(p, &header))
            .transpose()?;
        let (tx, rx) = sync_channel::<Job>(64);
        let thread = std::thread::Builder::new().name("gvdeploy-writer".into());
        let handle = thread.spawn(move || -> Result<bool> {
            let mut trajectory: Option<BufWriter<File>> = None;
            let mut rows = Vec::with_capacity(BUFFER);
            for job in rx {
                match job {
                    Job::Steps(b) => {
                        if let Some(w) = steps.as_mut() {
                            w.write_all(&b).context("cannot write steps.jsonl")?;
                        }
                    }
                    Job::Positions(b) => {
                        if let Some(w) = positions.as_mut() {
                            w.write_all(&b).context("cannot write positions.csv")?;
                        }
                    }
                    Job::Samples(logs) => {
                        let Some(path) = paths.trajectory.as_ref() else {
                            continue;
                        };
                        if trajectory.is_none() {
                            let header =
                                "t,agent,x,y,z,phi,theta,psi,vx,vy,vz,wx,wy,wz,u1,u2,u3,u4\n";
                            trajectory = Some(open(path, header)?);
                        }
                        rows.clear();
                        trajectory_rows(&mut rows, &logs);
                        if let Some(w) = trajectory.as_mut() {
                            w.write_all(&rows).context("cannot write trajectory.csv")?;
                        }
                    }
                }
            }
            for (w, name) in [
                (steps.as_mut(), "steps.jsonl"),
                (positions.as_mut(), "positions.csv"),
                (trajectory.as_mut(), "trajectory.csv"),
            ] {
                if let Some(w) = w {
                    w.flush().with_context(|| format!("cannot write {name}"))?;
                }
            }
            Ok(trajectory.is_some())
        })?;
        Ok(Self {
            tx: Some(tx),
            handle: Some(handle),
        })
    }

    /// Queues a job (waits while the writer is 64 jobs behind). A writer that stopped on an
    /// error reports it at [`Writer::finish`].
    pub fn send(&self, job: Job) {
        if let Some(tx) = &self.tx {
            let _ = tx.send(job);
        }
    }

    /// Waits for the writer; returns whether it wrote `trajectory.csv`.
    pub fn finish(mut self) -> Result<bool> {
        drop(self.tx.take());
        match self.handle.take().map(JoinHandle::join) {
            Some(Ok(result)) => result,
            Some(Err(_)) => anyhow::bail!("the output writer stopped unexpectedly"),
            None => Ok(false),
        }
    }
}

impl Drop for Writer {
    fn drop(&mut self) {
        drop(self.tx.take());
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::trajectory_rows;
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
        let mut rng = gvdeploy::sim::SplitMix64::new(0x7ac3);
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
}
