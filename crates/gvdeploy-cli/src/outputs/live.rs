//! `--foxglove [ADDR]`: the run live in Foxglove ([`gvdeploy_foxglove`]): its server, whose sink
//! the recorder feeds beside the recording (each message encoded once); `--realtime` paces the
//! run at simulated time so that a viewer can follow it.

use anyhow::Result;
use std::net::SocketAddr;
use std::time::{Duration, Instant};

/// The live view's channels, one of the recorder's sinks.
#[cfg(feature = "foxglove")]
pub type LiveSink = gvdeploy_foxglove::FoxgloveSink;

/// This build has no live view: a sink there never is.
#[cfg(not(feature = "foxglove"))]
pub enum LiveSink {}

#[cfg(not(feature = "foxglove"))]
impl gvdeploy_mcap::Sink for LiveSink {
    fn channel(&mut self, _: &str, _: &str, _: &str) -> Result<u16, gvdeploy_mcap::RecordError> {
        match *self {}
    }

    fn write(&mut self, _: u16, _: u64, _: &[u8]) -> Result<(), gvdeploy_mcap::RecordError> {
        match *self {}
    }
}

/// The live view of a run.
pub struct Live {
    #[cfg(feature = "foxglove")]
    view: gvdeploy_foxglove::LiveView,
    started: Instant,
    pace: bool,
}

impl Live {
    /// Starts the server on `addr` and says where on standard error; its sink.
    #[cfg(feature = "foxglove")]
    pub fn start(addr: SocketAddr, pace: bool) -> Result<(Self, LiveSink)> {
        let (view, sink) = gvdeploy_foxglove::LiveView::start(addr)?;
        eprintln!(
            "foxglove: serving ws://{} (in Foxglove: Open connection → Foxglove WebSocket)",
            view.addr()
        );
        let live = Self {
            view,
            started: Instant::now(),
            pace,
        };
        Ok((live, sink))
    }

    /// This build has no server.
    #[cfg(not(feature = "foxglove"))]
    pub fn start(_addr: SocketAddr, _pace: bool) -> Result<(Self, LiveSink)> {
        anyhow::bail!(
            "--foxglove: this gvdeploy was built without its `foxglove` feature; allowed: --mcap FILE"
        )
    }

    /// Waits for simulated time `t` when paced.
    pub fn pace(&self, t: f64) {
        if self.pace {
            let due = self.started + Duration::from_secs_f64(t.max(0.0));
            std::thread::sleep(due.saturating_duration_since(Instant::now()));
        }
    }

    /// Stops the server once its clients have what was sent (after the recorder's finish).
    pub fn stop(self) {
        #[cfg(feature = "foxglove")]
        self.view.stop();
    }
}
