//! # gvdeploy-foxglove
//!
//! A run live in Foxglove: a WebSocket server of the Foxglove SDK (protocol
//! `foxglove.sdk.v1`, formerly `foxglove.websocket.v1`) that advertises the channels of the MCAP recording
//! ([`gvdeploy_ros2::fleet`]: the same topics, `ros2msg` schemas and CDR messages, from the same code)
//! and streams their messages as the run proceeds, log time = simulated time. Bound to
//! loopback unless told otherwise.

#![warn(missing_docs)]

use foxglove::{ChannelBuilder, Context, PartialMetadata, RawChannel, Schema};
use gvdeploy_ros2::fleet::{RecordError, Sink};
use std::net::SocketAddr;
use std::sync::Arc;

/// The default address: Foxglove's default port, on loopback.
pub const DEFAULT_ADDR: &str = "127.0.0.1:8765";

/// The live server's channels, as a [`Sink`].
pub struct FoxgloveSink {
    context: Arc<Context>,
    channels: Vec<Arc<RawChannel>>,
}

impl Sink for FoxgloveSink {
    fn channel(&mut self, topic: &str, schema: &str, text: &str) -> Result<u16, RecordError> {
        let id = u16::try_from(self.channels.len()).map_err(|_| RecordError::TooManyChannels)?;
        let schema = Schema::new(schema, "ros2msg", text.as_bytes().to_vec());
        let channel = ChannelBuilder::new(topic)
            .message_encoding("cdr")
            .schema(schema)
            .context(&self.context)
            .build_raw()
            .map_err(|e| RecordError::Channel {
                topic: topic.to_string(),
                error: Box::new(e),
            })?;
        self.channels.push(channel);
        Ok(id)
    }

    fn write(&mut self, channel: u16, t: u64, data: &[u8]) -> Result<(), RecordError> {
        let ch = self.channels.get(usize::from(channel));
        let ch = ch.ok_or(RecordError::NoChannel(channel))?;
        ch.log_with_meta(data, PartialMetadata { log_time: Some(t) });
        Ok(())
    }
}

/// A live server; its channels are the [`FoxgloveSink`] it was started with.
pub struct LiveView {
    server: foxglove::WebSocketServerHandle,
    addr: SocketAddr,
}

/// Why the server did not start.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LiveError {
    /// The server could not bind or start.
    #[error("the Foxglove server on {0}: {1}")]
    Server(SocketAddr, String),
    /// A channel could not be made.
    #[error(transparent)]
    Channel(#[from] RecordError),
}

impl LiveView {
    /// Starts the server on `addr` (port 0: one the system chooses); the sink its channels are
    /// declared on and its messages written to (alone, or beside a recording in a
    /// [`Tee`](gvdeploy_ros2::fleet::Tee)).
    pub fn start(addr: SocketAddr) -> Result<(Self, FoxgloveSink), LiveError> {
        let context = Context::new();
        let server = foxglove::WebSocketServer::new()
            .name(concat!("gvdeploy ", env!("CARGO_PKG_VERSION")))
            .bind(addr.ip().to_string(), addr.port())
            .context(&context)
            .start_blocking()
            .map_err(|e| LiveError::Server(addr, e.to_string()))?;
        let addr = SocketAddr::new(addr.ip(), server.port());
        let sink = FoxgloveSink {
            context,
            channels: Vec::new(),
        };
        Ok((Self { server, addr }, sink))
    }

    /// Where it listens.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Stops the server, once its clients have been sent what was logged (drop the sink
    /// first).
    pub fn stop(self) {
        self.server.stop().wait_blocking();
    }
}
