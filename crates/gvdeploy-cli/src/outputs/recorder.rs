//! `--mcap`: the MCAP recording ([`gvdeploy_mcap`]) on a thread of its own, beside the writer of
//! the other streamed files: a quadrotor's recording holds a message a millisecond per agent,
//! and on one thread with `trajectory.csv` it doubled the paper's wall time (docs/benchmarks.md).
//! The same back-pressure as the writer's: the simulation waits when it is 64 jobs behind.

use super::writer::Samples;
use anyhow::{Context, Result};
use gvdeploy_mcap::{Compression, Fleet, Recording};
use gvdeploy_scenario::steps::StepsLine;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;
use std::sync::mpsc::{sync_channel, SyncSender};
use std::thread::JoinHandle;

type McapFile = Recording<BufWriter<File>>;

/// `--mcap-compression`: how the recording's chunks are compressed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum McapCompression {
    /// Zstandard: the smallest (what Foxglove and rosbag2 write).
    #[default]
    Zstd,
    /// LZ4: faster to write, larger.
    Lz4,
    /// Uncompressed.
    None,
}

impl McapCompression {
    pub fn chunks(self) -> Compression {
        match self {
            McapCompression::Zstd => Compression::Zstd,
            McapCompression::Lz4 => Compression::Lz4,
            McapCompression::None => Compression::None,
        }
    }
}

/// Opens a recording in `path` (buffered: the MCAP writer writes a chunk message by message).
pub fn open_mcap(path: &Path, fleet: Fleet, compression: McapCompression) -> Result<McapFile> {
    let f = File::create(path).with_context(|| format!("cannot write {}", path.display()))?;
    Recording::new(
        BufWriter::with_capacity(1 << 20, f),
        fleet,
        compression.chunks(),
    )
    .with_context(|| format!("cannot write {}", path.display()))
}

/// Writes the summary and footer.
pub fn close_mcap(mcap: McapFile) -> Result<()> {
    let mut f = mcap.finish().context("cannot write the MCAP recording")?;
    f.flush().context("cannot write the MCAP recording")
}

/// A quadrotor's samples as odometry in the recording.
pub fn record_samples(mcap: &mut McapFile, logs: &Samples) -> Result<()> {
    for (i, samples) in logs.iter() {
        (mcap.samples(*i, samples)).context("cannot write the MCAP recording")?;
    }
    Ok(())
}

enum Job {
    Step(Box<StepsLine>),
    Samples(Samples),
}

/// The recorder thread's end of the run.
pub struct Recorder {
    tx: Option<SyncSender<Job>>,
    handle: Option<JoinHandle<Result<()>>>,
}

impl Recorder {
    /// Opens the recording in `path` and starts its thread.
    pub fn start(path: &Path, fleet: Fleet, compression: McapCompression) -> Result<Self> {
        let mut mcap = open_mcap(path, fleet, compression)?;
        let (tx, rx) = sync_channel::<Job>(64);
        let thread = std::thread::Builder::new().name("gvdeploy-mcap".into());
        let handle = thread.spawn(move || -> Result<()> {
            for job in rx {
                match job {
                    Job::Step(line) => {
                        (mcap.step(&line)).context("cannot write the MCAP recording")?;
                    }
                    Job::Samples(logs) => record_samples(&mut mcap, &logs)?,
                }
            }
            close_mcap(mcap)
        })?;
        Ok(Self {
            tx: Some(tx),
            handle: Some(handle),
        })
    }

    fn send(&self, job: Job) {
        if let Some(tx) = &self.tx {
            let _ = tx.send(job);
        }
    }

    /// Queues a control step.
    pub fn step(&self, line: StepsLine) {
        self.send(Job::Step(Box::new(line)));
    }

    /// Queues samples.
    pub fn samples(&self, logs: Samples) {
        self.send(Job::Samples(logs));
    }

    /// Waits for the recording to be complete.
    pub fn finish(mut self) -> Result<()> {
        drop(self.tx.take());
        match self.handle.take().map(JoinHandle::join) {
            Some(Ok(result)) => result,
            Some(Err(_)) => anyhow::bail!("the MCAP recorder stopped unexpectedly"),
            None => Ok(()),
        }
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        drop(self.tx.take());
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}
