//! The run's streamed files on a thread of their own, beside the simulation: `steps.jsonl`,
//! `positions.csv` (formatted by the simulation's thread, written here), `trajectory.csv`
//! (its 1 ms samples sent raw and formatted here by [`gvdeploy_scenario::trajectory`]); the MCAP
//! recording has a thread of its own ([`super::recorder`]). A bounded channel
//! gives back-pressure: the simulation waits when the writer is 64 jobs behind, so memory stays
//! bounded however fast it runs.

use anyhow::{Context, Result};
use gvdeploy::plant::QuadrotorSample;
use gvdeploy_scenario::trajectory;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::sync::mpsc::{sync_channel, SyncSender};
use std::sync::Arc;
use std::thread::JoinHandle;

/// One piece of work for the writer.
pub enum Job {
    /// Lines of `steps.jsonl`.
    Steps(Vec<u8>),
    /// Rows of `positions.csv`.
    Positions(Vec<u8>),
    /// New 1 ms samples, per logged agent (0-based) in fleet order, the same count each.
    Samples(Samples),
}

/// New 1 ms samples, per logged agent (0-based) in fleet order, the same count each; shared
/// with the MCAP recorder.
pub type Samples = Arc<Vec<(usize, Vec<QuadrotorSample>)>>;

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
                            let header = format!("{}\n", trajectory::HEADER);
                            trajectory = Some(open(path, &header)?);
                        }
                        rows.clear();
                        trajectory::write_rows(&mut rows, &logs);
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
