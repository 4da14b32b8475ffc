//! [`ScenarioFileError`]: what every public function of this crate returns when it refuses a
//! file — the file, the line and the key where there are ones, the kind, and the one-line
//! message the command line prints.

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
    /// The typed form of an internal refusal: its key, line and file if it names a key, and its
    /// whole message as one line.
    pub(crate) fn new(r: Refusal, kind: FileErrorKind) -> Self {
        let Refusal { key, message } = r;
        match key {
            Some(k) => Self {
                file: Some(k.file),
                line: k.line,
                key: Some(k.key),
                kind,
                what: k.what,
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
    pub(crate) fn of(kind: FileErrorKind) -> impl Fn(Refusal) -> Self {
        move |r| Self::new(r, kind)
    }
}

impl std::fmt::Display for ScenarioFileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ScenarioFileError {}

/// A line of one of the crate's text formats (a row of `positions.csv`, `trajectory.csv` or a
/// trace) that is not one: what it lacks.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{what}")]
pub struct RowError {
    /// What is wrong with the line.
    pub what: String,
}

impl From<String> for RowError {
    fn from(what: String) -> Self {
        Self { what }
    }
}

/// A text file that [`read_text`](crate::read_text) refuses.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// It could not be opened or read (or is not UTF-8).
    #[error("cannot read {path}: {error}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        error: std::io::Error,
    },
    /// It is larger than [`MAX_FILE_BYTES`](crate::MAX_FILE_BYTES).
    #[error(
        "{path} is larger than {limit_mib} MiB; a scenario or trace is a text file of at most that"
    )]
    TooLarge {
        /// The file.
        path: String,
        /// The limit, in MiB.
        limit_mib: u64,
    },
}

/// The crate's results.
pub type Result<T, E = ScenarioFileError> = std::result::Result<T, E>;

/// A refusal inside the crate, before a public function gives it its [`FileErrorKind`]: the
/// one-line message (what led to it first, `context: cause`) and the key it is about, if any.
#[derive(Debug)]
pub(crate) struct Refusal {
    key: Option<KeyError>,
    message: String,
}

impl Refusal {
    /// A refusal that names no key.
    pub(crate) fn msg(message: impl std::fmt::Display) -> Self {
        Self {
            key: None,
            message: message.to_string(),
        }
    }

    /// The same refusal, said in `context` (`context: message`); its key is kept.
    pub(crate) fn context(mut self, context: impl std::fmt::Display) -> Self {
        self.message = format!("{context}: {}", self.message);
        self
    }
}

impl std::fmt::Display for Refusal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

/// Any error of another crate (or of this one) becomes a refusal, its chain of sources in one
/// line, keeping the key a [`KeyError`] names.
impl<E: std::error::Error + 'static> From<E> for Refusal {
    fn from(e: E) -> Self {
        let mut message = e.to_string();
        let mut source = e.source();
        while let Some(s) = source {
            message = format!("{message}: {s}");
            source = s.source();
        }
        let key = (&e as &dyn std::any::Any)
            .downcast_ref::<KeyError>()
            .cloned();
        Self { key, message }
    }
}

/// The results of the crate's internals.
pub(crate) type Refused<T, E = Refusal> = std::result::Result<T, E>;

/// `context` for the results of the crate's internals, as [`Refusal::context`] says it.
pub(crate) trait Context<T> {
    /// The error, if any, said in `context`.
    fn context(self, context: impl std::fmt::Display) -> Refused<T>;
    /// The same, with the context made only on an error.
    fn with_context<C: std::fmt::Display>(self, context: impl FnOnce() -> C) -> Refused<T>;
}

impl<T, E: Into<Refusal>> Context<T> for std::result::Result<T, E> {
    fn context(self, context: impl std::fmt::Display) -> Refused<T> {
        self.map_err(|e| e.into().context(context))
    }
    fn with_context<C: std::fmt::Display>(self, context: impl FnOnce() -> C) -> Refused<T> {
        self.map_err(|e| e.into().context(context()))
    }
}

/// Returns a [`Refusal`] made as `format!` makes a string.
macro_rules! refuse {
    ($($arg:tt)*) => {
        return Err($crate::error::Refusal::msg(format!($($arg)*)))
    };
}
pub(crate) use refuse;

/// An error about one key of a scenario file, inside the crate's refusals until a public
/// function returns it as a [`ScenarioFileError`](crate::ScenarioFileError).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KeyError {
    /// The file's name.
    pub file: String,
    /// The key's line (or its table's), if the file has it.
    pub line: Option<usize>,
    /// The dotted key, agents and faults counted from 1 (`agents[2].initial`).
    pub key: String,
    /// What is wrong and what is allowed.
    pub what: String,
}

impl std::fmt::Display for KeyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{l}: {}: {}", self.file, self.key, self.what),
            None => write!(f, "{}: {}: {}", self.file, self.key, self.what),
        }
    }
}

impl std::error::Error for KeyError {}
