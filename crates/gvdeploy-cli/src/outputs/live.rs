//! `--foxglove [ADDR]`: the run live in Foxglove ([`gvdeploy_foxglove`]), the recording's
//! channels streamed as the steps come; `--realtime` paces the run at simulated time so that a
//! viewer can follow it.

use super::writer::Samples;
use anyhow::Result;
use gvdeploy_mcap::Fleet;
use gvdeploy_scenario::steps::StepsLine;
use std::net::SocketAddr;
use std::time::{Duration, Instant};

/// The live view of a run.
pub struct Live {
    #[cfg(feature = "foxglove")]
    view: gvdeploy_foxglove::LiveView,
    started: Instant,
    pace: bool,
}

impl Live {
    /// Starts the server on `addr` and says where on standard error.
    #[cfg(feature = "foxglove")]
    pub fn start(addr: SocketAddr, fleet: Fleet, pace: bool) -> Result<Self> {
        let view = gvdeploy_foxglove::LiveView::start(addr, fleet)?;
        eprintln!(
            "foxglove: serving ws://{} (in Foxglove: Open connection → Foxglove WebSocket)",
            view.addr()
        );
        Ok(Self {
            view,
            started: Instant::now(),
            pace,
        })
    }

    /// This build has no server.
    #[cfg(not(feature = "foxglove"))]
    pub fn start(_addr: SocketAddr, _fleet: Fleet, _pace: bool) -> Result<Self> {
        anyhow::bail!(
            "--foxglove: this gvdeploy was built without its `foxglove` feature; allowed: --mcap FILE"
        )
    }

    /// A control step, at its simulated time when paced.
    pub fn step(&mut self, line: &StepsLine) -> Result<()> {
        if self.pace {
            let due = self.started + Duration::from_secs_f64(line.t.max(0.0));
            std::thread::sleep(due.saturating_duration_since(Instant::now()));
        }
        #[cfg(feature = "foxglove")]
        self.view.messages.step(line)?;
        Ok(())
    }

    /// A quadrotor's samples as odometry.
    pub fn samples(&mut self, logs: &Samples) -> Result<()> {
        #[cfg(feature = "foxglove")]
        for (i, samples) in logs.iter() {
            self.view.messages.samples(*i, samples)?;
        }
        #[cfg(not(feature = "foxglove"))]
        let _ = logs;
        Ok(())
    }

    /// Stops the server once its clients have what was sent.
    pub fn stop(self) {
        #[cfg(feature = "foxglove")]
        self.view.stop();
    }
}
