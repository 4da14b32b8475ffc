//! [`AgentError`]: why an agent or vehicle process stopped, and the exit code it gives.

use crate::BusError;
use std::path::PathBuf;

/// Why an agent or vehicle process stopped early; [`exit_code`](Self::exit_code) says which
/// exit code its binary gives.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AgentError {
    /// The scenario file is refused (exit code 2).
    #[error("{0}")]
    Scenario(gvdeploy_scenario::ScenarioFileError),
    /// The plan cannot make this agent (exit code 2).
    #[error("{0}")]
    Plan(gvdeploy::sim::ScenarioError),
    /// An option outside what is allowed, or one that needs another (exit code 2).
    #[error("{0}")]
    Options(String),
    /// The fleet's keys cannot be read (exit code 2).
    #[error("{0}")]
    Keys(crate::keys::KeyError),
    /// The session's configuration is refused (exit code 2).
    #[error("{0}")]
    Config(BusError),
    /// The bus could not be opened (exit code 4).
    #[error("{0}")]
    Bus(BusError),
    /// Nothing answered at the endpoints the process connects to (exit code 4).
    #[error("nothing answered at {endpoints} ({why}): is `gvdeploy router` (or the agent it names) running there and reachable (its address and port, and --insecure on both or the fleet's certificates)?")]
    Unreached {
        /// The endpoints, as given.
        endpoints: String,
        /// What happened.
        why: String,
    },
    /// A ROS 2 publisher or subscriber failed (exit code 4).
    #[error("{0}")]
    Ros(crate::ros2::node::RosError),
    /// Zenoh refused the session (exit code 4).
    #[error("{0}")]
    Zenoh(zenoh::Error),
    /// The process's record could not be written (exit code 4).
    #[error("cannot write {path}: {error}")]
    Record {
        /// The file or directory.
        path: PathBuf,
        /// Why.
        error: std::io::Error,
    },
    /// The other end of the process's topics is gone (exit code 4).
    #[error("{0}")]
    Gone(String),
}

impl AgentError {
    /// The binary's exit code: 2 for bad input, 4 when the transport or the record failed.
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Scenario(_)
            | Self::Plan(_)
            | Self::Options(_)
            | Self::Keys(_)
            | Self::Config(_) => 2,
            _ => 4,
        }
    }

    /// A record that could not be written to `path`.
    pub(crate) fn record(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> Self + '_ {
        move |error| Self::Record {
            path: path.to_path_buf(),
            error,
        }
    }

    /// A record line that could not be written as JSON (it holds only numbers and names).
    pub(crate) fn encode(path: &std::path::Path) -> impl FnOnce(serde_json::Error) -> Self + '_ {
        move |e| Self::Record {
            path: path.to_path_buf(),
            error: e.into(),
        }
    }
}
