//! # gvdeploy-mcap
//!
//! A run as an MCAP file of ROS 2 messages, the recording format of rosbag2 (its default
//! storage) and Foxglove: message encoding `cdr`, schemas `ros2msg` with the definition text
//! rosbag2 stores, profile `ros2`, log time = simulated time. The file is one sink
//! ([`McapSink`]) of the fleet's topic map ([`gvdeploy_ros2::fleet`]: the messages, their
//! topics under the namespace `/gvdeploy`, each encoded once), so that `gvdeploy run --mcap` (on
//! its writer thread, with the Foxglove live view as another sink) and `gvdeploy replay --mcap`
//! (from a run's files) write the same file.

#![warn(missing_docs)]

pub use gvdeploy_ros2::fleet::{Fleet, FleetMessages, RecordError, Sink, Tee};
use std::io::{Seek, Write};

/// An MCAP recording being written.
pub type Recording<W> = FleetMessages<McapSink<W>>;

mod mcap_sink;
pub use mcap_sink::{Compression, McapSink};

/// Starts a recording of `fleet` into `w`: the header, the schemas and every channel; its
/// chunks compressed by `compression`.
pub fn record<W: Write + Seek>(
    w: W,
    fleet: Fleet,
    compression: Compression,
) -> Result<Recording<W>, RecordError> {
    FleetMessages::with_sink(McapSink::new(w, compression)?, fleet)
}

/// Writes the recording's summary and footer, and gives the writer back (a buffered one still
/// to be flushed by the caller, who then sees its error).
pub fn finish<W: Write + Seek>(recording: Recording<W>) -> Result<W, RecordError> {
    recording.into_sink().finish()
}
