//! [`ScenarioFileError`]: what every public function of this crate returns when it refuses a
//! file — the file, the line and the key where there are ones, the kind, and the one-line
//! message the command line prints.

use crate::keys::KeyError;

/// What kind of refusal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum FileErrorKind {
    /// The file could not be read.
    Read,
    /// Its TOML is malformed, or a key or value has the wrong type or is unknown.
    Toml,
    /// A value breaks a rule of the scenario (a range, a design that cannot be made, an
    /// infeasible start): the library's refusal.
    Invalid,
    /// Another of the crate's formats (a record, a cells input, a TOML form) is refused.
    Format,
}

/// A refusal of one of the crate's files, as one line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScenarioFileError {
    /// The file's name, where the refusal names one.
    pub file: Option<String>,
    /// The line of the key (or its table), where the file has one.
    pub line: Option<usize>,
    /// The dotted key the refusal is about (`agents[2].initial`), agents counted from 1.
    pub key: Option<String>,
    /// What kind of refusal.
    pub kind: FileErrorKind,
    /// What is wrong and what is allowed (after the key, for a refusal of a key).
    pub what: String,
    /// The whole line.
    message: String,
}

impl ScenarioFileError {
    /// The typed form of an internal error: its key, line and file if it names a key, and its
    /// whole chain of messages as one line.
    pub(crate) fn new(e: anyhow::Error, kind: FileErrorKind) -> Self {
        let message = e
            .chain()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(": ");
        match e.chain().find_map(|c| c.downcast_ref::<KeyError>()) {
            Some(k) => Self {
                file: Some(k.file.clone()),
                line: k.line,
                key: Some(k.key.clone()),
                kind,
                what: k.what.clone(),
                message,
            },
            None => Self {
                file: None,
                line: None,
                key: None,
                kind,
                what: message.clone(),
                message,
            },
        }
    }

    /// A refusal of a kind with a message.
    pub(crate) fn of(kind: FileErrorKind) -> impl Fn(anyhow::Error) -> Self {
        move |e| Self::new(e, kind)
    }
}

impl std::fmt::Display for ScenarioFileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ScenarioFileError {}

/// The crate's results.
pub type Result<T, E = ScenarioFileError> = std::result::Result<T, E>;
