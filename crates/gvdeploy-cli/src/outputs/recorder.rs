//! `--mcap` and `--foxglove`: the run's ROS 2 messages, each encoded once and written to both
//! sinks (the recording's file and the live view's server, [`Tee`]) on a thread of its own,
//! beside the writer of the other streamed files: a quadrotor's recording holds a message a
//! millisecond per agent, and on one thread with `trajectory.csv` it doubled the paper's wall
//! time (docs/benchmarks.md). The same back-pressure as the writer's: the simulation waits when
//! it is 64 jobs behind.

use super::live::LiveSink;
use super::writer::Samples;
use anyhow::{Context, Result};
use gvdeploy_mcap::{Compression, Fleet, FleetMessages, McapSink, Recording, Sink, Tee};
use gvdeploy_scenario::steps::StepsLine;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;
use std::sync::mpsc::{sync_channel, SyncSender};
use std::thread::JoinHandle;

type McapFile = McapSink<BufWriter<File>>;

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

/// The recording's file in `path` (buffered: the MCAP writer writes a chunk message by message).
fn mcap_file(path: &Path, compression: McapCompression) -> Result<McapFile> {
    let f = File::create(path).with_context(|| format!("cannot write {}", path.display()))?;
    McapSink::new(BufWriter::with_capacity(1 << 20, f), compression.chunks())
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Opens a recording of `fleet` alone in `path` (the replay's).
pub fn open_mcap(
    path: &Path,
    fleet: Fleet,
    compression: McapCompression,
) -> Result<Recording<BufWriter<File>>> {
    FleetMessages::with_sink(mcap_file(path, compression)?, fleet)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Writes a recording's summary and footer.
pub fn close_mcap(mcap: Recording<BufWriter<File>>) -> Result<()> {
    finish_file(mcap.into_sink())
}

fn finish_file(file: McapFile) -> Result<()> {
    let mut f = file.finish().context("cannot write the MCAP recording")?;
    f.flush().context("cannot write the MCAP recording")
}

/// A quadrotor's samples as odometry.
pub fn record_samples<S: Sink>(messages: &mut FleetMessages<S>, logs: &Samples) -> Result<()> {
    for (i, samples) in logs.iter() {
        (messages.samples(*i, samples)).context("cannot write the run's ROS 2 messages")?;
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
    /// Opens the recording (`mcap`: its file and compression) and takes the live view's sink,
    /// declares `fleet`'s channels on both, and starts the thread that feeds them.
    pub fn start(
        mcap: Option<(&Path, McapCompression)>,
        live: Option<LiveSink>,
        fleet: Fleet,
    ) -> Result<Self> {
        let file = mcap.map(|(p, c)| mcap_file(p, c)).transpose()?;
        let mut messages = FleetMessages::with_sink(Tee::new(file, live), fleet)
            .context("cannot declare the run's ROS 2 channels")?;
        let (tx, rx) = sync_channel::<Job>(64);
        let thread = std::thread::Builder::new().name("gvdeploy-mcap".into());
        let handle = thread.spawn(move || -> Result<()> {
            for job in rx {
                match job {
                    Job::Step(line) => {
                        (messages.step(&line)).context("cannot write the run's ROS 2 messages")?;
                    }
                    Job::Samples(logs) => record_samples(&mut messages, &logs)?,
                }
            }
            // the live view's sink goes with the rest; the file gets its summary and footer
            match messages.into_sink().first {
                Some(file) => finish_file(file),
                None => Ok(()),
            }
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

    /// Waits for every message to be written (the recording complete).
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
