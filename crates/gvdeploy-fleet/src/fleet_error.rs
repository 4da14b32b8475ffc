//! [`FleetError`]: why a distributed run (the launcher) or the merge of its records stopped, as
//! the one line the command line prints.

use gvdeploy_scenario::ScenarioFileError;

/// Why a distributed run or its merge stopped.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FleetError {
    /// An option outside what is allowed, or one that needs another.
    #[error("{0}")]
    Refused(String),
    /// A file, directory, port or process of the run could not be made, started or watched.
    #[error("{what}: {error}")]
    Io {
        /// What was being done.
        what: String,
        /// Why it failed.
        error: std::io::Error,
    },
    /// A process of the fleet (router, agent, vehicle, the key maker) failed or stalled, or its
    /// binary is missing.
    #[error("{0}")]
    Process(String),
    /// An agent's or vehicle's record is not what its process writes for the run.
    #[error("{0}")]
    Record(String),
    /// A scenario or record refused by its format, after what was being done, if said.
    #[error("{context}{error}")]
    Scenario {
        /// What was being done, with its `: `, or empty.
        context: String,
        /// The refusal.
        error: Box<ScenarioFileError>,
    },
}

impl FleetError {
    /// An I/O error said in what was being done.
    pub(crate) fn io(what: impl Into<String>) -> impl FnOnce(std::io::Error) -> Self {
        let what = what.into();
        move |error| Self::Io { what, error }
    }
}

impl From<ScenarioFileError> for FleetError {
    fn from(error: ScenarioFileError) -> Self {
        Self::Scenario {
            context: String::new(),
            error: Box::new(error),
        }
    }
}

/// The results of the launcher and the merge.
pub type Result<T, E = FleetError> = std::result::Result<T, E>;
