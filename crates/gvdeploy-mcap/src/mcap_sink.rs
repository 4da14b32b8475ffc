//! The MCAP file as a [`Sink`]: profile `ros2`, schemas `ros2msg`, messages `cdr`, chunks
//! compressed as asked ([`Compression`]) and without CRCs.

use crate::{RecordError, Sink};

/// An MCAP writer's failure as the sink's.
fn writer(e: mcap::McapError) -> RecordError {
    RecordError::Writer(Box::new(e))
}
use std::collections::{BTreeMap, HashMap};
use std::io::{Seek, Write};

/// An MCAP file being written.
pub struct McapSink<W: Write + Seek> {
    mcap: mcap::Writer<W>,
    schemas: HashMap<String, u16>,
    sequence: u32,
}

/// How a recording's chunks are compressed (`--mcap-compression`; sizes and costs in
/// docs/benchmarks.md, "MCAP compression").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Compression {
    /// Zstandard (level 3), what Foxglove and rosbag2 write.
    #[default]
    Zstd,
    /// LZ4 frames: faster, larger.
    Lz4,
    /// None: every reader opens it, nothing to decompress.
    None,
}

impl Compression {
    fn mcap(self) -> Option<mcap::Compression> {
        match self {
            Compression::Zstd => Some(mcap::Compression::Zstd),
            Compression::Lz4 => Some(mcap::Compression::Lz4),
            Compression::None => None,
        }
    }
}

impl<W: Write + Seek> McapSink<W> {
    /// Writes the header into `w`; its chunks compressed by `compression`.
    pub fn new(w: W, compression: Compression) -> Result<Self, RecordError> {
        // no CRCs: a recording is read where it was written, and they cost a tenth of its time
        let options = mcap::WriteOptions::new()
            .compression(compression.mcap())
            .calculate_chunk_crcs(false)
            .calculate_data_section_crc(false)
            .profile("ros2")
            .library(concat!("gvdeploy ", env!("CARGO_PKG_VERSION")));
        Ok(Self {
            mcap: options.create(w).map_err(writer)?,
            schemas: HashMap::new(),
            sequence: 0,
        })
    }

    /// Writes the summary and the footer, and gives the writer back (a buffered one still to be
    /// flushed by the caller, who then sees its error).
    pub fn finish(mut self) -> Result<W, RecordError> {
        self.mcap.finish().map_err(writer)?;
        Ok(self.mcap.into_inner())
    }
}

impl<W: Write + Seek> Sink for McapSink<W> {
    fn channel(&mut self, topic: &str, schema: &str, text: &str) -> Result<u16, RecordError> {
        let id = match self.schemas.get(schema) {
            Some(&id) => id,
            None => {
                let id = (self.mcap)
                    .add_schema(schema, "ros2msg", text.as_bytes())
                    .map_err(writer)?;
                self.schemas.insert(schema.to_string(), id);
                id
            }
        };
        (self.mcap)
            .add_channel(id, topic, "cdr", &BTreeMap::new())
            .map_err(writer)
    }

    fn write(&mut self, channel: u16, t: u64, data: &[u8]) -> Result<(), RecordError> {
        self.sequence = self.sequence.wrapping_add(1);
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: self.sequence,
            log_time: t,
            publish_time: t,
        };
        (self.mcap)
            .write_to_known_channel(&header, data)
            .map_err(writer)
    }
}
