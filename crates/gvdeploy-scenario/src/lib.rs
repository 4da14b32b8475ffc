//! # gvdeploy-scenario
//!
//! The TOML scenario format of `gvdeploy`, as a library for every front end (the command line,
//! and the agent processes and Python package to come): every number the paper fixes is a field, with the paper's value as
//! default, so a file holds only what differs. The file is read into the library's
//! [`Scenario`]; the library validates it, and its typed errors are shown with the file, the key
//! and its line.

#![warn(missing_docs)]

pub mod cells_file;
mod convert;
mod density;
mod error;
mod explain;
mod faults;
mod keys;
mod obstacles;
mod overrides;
pub mod palette;
pub mod plan_file;
pub mod positions;
pub mod record;
pub mod run;
mod schema;
pub mod steps;
pub mod summary;
#[cfg(test)]
mod tests;
pub mod text;
mod trace_csv;
pub mod trajectory;
mod write;

use crate::text::printable;
use error::KeyError;
pub use error::{FileErrorKind, ReadError, Result, RowError, ScenarioFileError};
use error::{FileErrorKind as Kind, Refusal};
use gvdeploy::plant::QuadrotorParams;
use gvdeploy::sim::{FleetPlan, Scenario, ScenarioError};
use keys::KeyLines;
pub use overrides::{Overrides, PlantChoice};
use schema::FileToml;
use std::path::{Path, PathBuf};
pub use write::to_toml;

/// A parsed scenario file.
#[derive(Debug, Clone)]
pub struct ScenarioFile {
    /// The scenario.
    pub scenario: Scenario,
    /// The quadrotor parameters the file declares (used when `--plant quadrotor` overrides an
    /// integrator file, too).
    pub quadrotor: QuadrotorParams,
    /// The outputs of a run.
    pub output: OutputSpec,
    /// What `gvdeploy sweep` randomises beyond the seed.
    pub sweep: SweepSpec,
    /// Where each key stands, to place the library's errors.
    keys: KeyLines,
}

/// The `[sweep]` section: ranges drawn anew for every run of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SweepSpec {
    /// Each fault's start time (s), uniform in `[lo, hi]`.
    pub fault_start: Option<(f64, f64)>,
    /// Each fault's size as a fraction of its agent's `R0`, uniform in `[lo, hi]` within
    /// `[0, 1]` (a constant bias also gets a random sign per axis).
    pub fault_magnitude: Option<(f64, f64)>,
    /// Each workspace vertex moved by up to this much per axis (m); the run's workspace is the
    /// hull of the moved vertices.
    pub workspace_jitter: Option<f64>,
}

/// Which outputs a run writes, and where.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputSpec {
    /// The directory.
    pub directory: PathBuf,
    /// `steps.jsonl`.
    pub steps: bool,
    /// `trajectory.csv` (quadrotors).
    pub trajectory: bool,
    /// The figures.
    pub figures: bool,
    /// Every how many 1 ms samples a trajectory row is written.
    pub decimation: usize,
    /// `positions.csv`: every agent's real and nominal position at every step (compact).
    pub positions: bool,
    /// The agents (0-based) whose full record (cells, plans) goes to `steps.jsonl` and whose
    /// paths the figures draw; `None`: every agent of a fleet of up to
    /// [`DETAIL_ALL_UP_TO`] agents, none beyond.
    pub detail_agents: Option<Vec<usize>>,
    /// The agents (0-based) of Fig. 4; `None`: those with faults (at most four), else the first
    /// two detail agents, else the first two agents. The paper's are agents 2 and 4.
    pub fig4_agents: Option<Vec<usize>>,
}

/// Fleets up to this size are recorded in full by default.
pub const DETAIL_ALL_UP_TO: usize = 100;

impl OutputSpec {
    /// The agents recorded in full in a fleet of `n`, sorted.
    pub fn detail(&self, n: usize) -> Vec<usize> {
        match &self.detail_agents {
            Some(list) => {
                let mut v: Vec<usize> = list.iter().copied().filter(|&i| i < n).collect();
                v.sort_unstable();
                v.dedup();
                v
            }
            None if n <= DETAIL_ALL_UP_TO => (0..n).collect(),
            None => Vec::new(),
        }
    }
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            directory: PathBuf::from("out"),
            steps: true,
            trajectory: true,
            figures: true,
            decimation: 1,
            positions: true,
            detail_agents: None,
            fig4_agents: None,
        }
    }
}

impl ScenarioFile {
    /// The paper's scenario, as `gvdeploy run` with no file runs it.
    pub fn paper() -> Self {
        Self {
            scenario: Scenario::paper(),
            quadrotor: QuadrotorParams::default(),
            // the paper's Fig. 4 shows agents 2 and 4
            output: OutputSpec {
                fig4_agents: Some(vec![1, 3]),
                ..OutputSpec::default()
            },
            sweep: SweepSpec::default(),
            keys: KeyLines::default(),
        }
    }

    /// The same file under another name, for the messages of a scenario built without a file
    /// (a front end's): its errors then name the key at fault, `name: key: what`.
    pub fn named(mut self, name: &str) -> Self {
        self.keys = KeyLines::new(name, "");
        self
    }

    /// Plans the scenario in the library ([`Scenario::plan`]); its error as one line naming the
    /// file and key.
    pub fn plan(&self) -> Result<FleetPlan> {
        self.scenario.clone().plan().map_err(|e| self.explain(&e))
    }

    /// A library error about this scenario as a one-line message, on its key and line.
    pub fn explain(&self, e: &ScenarioError) -> ScenarioFileError {
        let e = if self.keys.name().is_empty() {
            Refusal::msg(e)
        } else {
            explain::scenario(e, &self.keys, self.scenario.agents.len())
        };
        ScenarioFileError::new(e, Kind::Invalid)
    }
}

/// The largest scenario file read (a 100,000-agent fleet with every start given is 6 MB).
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// The text of `path`, at most [`MAX_FILE_BYTES`] of it (`/dev/zero` is not read until memory
/// runs out): an error naming the file otherwise.
pub fn read_text(path: &Path) -> std::result::Result<String, ReadError> {
    use std::io::Read;
    let mut text = String::new();
    let read = std::fs::File::open(path)
        .and_then(|f| f.take(MAX_FILE_BYTES + 1).read_to_string(&mut text))
        .map_err(|error| ReadError::Io {
            path: path.display().to_string(),
            error,
        })?;
    if read as u64 > MAX_FILE_BYTES {
        return Err(ReadError::TooLarge {
            path: path.display().to_string(),
            limit_mib: MAX_FILE_BYTES >> 20,
        });
    }
    Ok(text)
}

/// Reads a scenario file.
pub fn load(path: &Path) -> Result<ScenarioFile> {
    let text = read_text(path).map_err(|e| ScenarioFileError::new(Refusal::msg(e), Kind::Read))?;
    let base = path.parent().unwrap_or(Path::new(""));
    parse_in(&text, &path.display().to_string(), Some(base))
}

/// Parses scenario text; `name` is the file name for the messages. The scenario is not yet
/// validated: [`ScenarioFile::plan`] does that.
pub fn parse(text: &str, name: &str) -> Result<ScenarioFile> {
    parse_in(text, name, None)
}

/// The same, with the directory that the files it names (a trace's `file`) are relative to;
/// `None`: the current directory.
pub fn parse_in(text: &str, name: &str, base: Option<&Path>) -> Result<ScenarioFile> {
    let mut keys = KeyLines::new(name, text);
    let raw: FileToml = toml::from_str(text)
        .map_err(|e| ScenarioFileError::new(toml_error(e, &keys, text), Kind::Toml))?;
    let mut file =
        convert::build(raw, base, &mut keys).map_err(ScenarioFileError::of(Kind::Invalid))?;
    file.keys = keys;
    Ok(file)
}

/// `key` with the index of its array of tables (`agents.initial` on the second `[[agents]]` is
/// `agents[2].initial`), counted from the headers up to the error's `line`; as it is otherwise.
fn indexed(key: &str, text: &str, line: Option<usize>) -> String {
    let (head, rest) = key.split_once('.').unwrap_or((key, ""));
    let header = format!("[[{head}]]");
    let n = line.map_or(0, |l| {
        (text.lines().take(l))
            .filter(|t| t.trim_start().starts_with(&header))
            .count()
    });
    match (n, rest) {
        (0, _) => key.to_string(),
        (n, "") => format!("{head}[{n}]"),
        (n, rest) => format!("{head}[{n}].{rest}"),
    }
}

/// serde's names of Rust types in a message in the file's words: "expected i64" is "expected an
/// integer".
fn plain_types(message: &str) -> String {
    let words = [
        ("expected i64", "expected an integer"),
        ("expected u64", "expected a whole number >= 0"),
        ("expected usize", "expected a whole number >= 0"),
        ("expected u32", "expected a whole number >= 0"),
        ("expected f64", "expected a number"),
        ("expected a sequence", "expected an array"),
    ];
    (words.iter()).fold(message.to_string(), |m, (rust, file)| m.replace(rust, file))
}

/// `text` cut to `n` characters, with an ellipsis where it was cut (a 5 MB line is not echoed).
fn clipped(text: &str, n: usize) -> String {
    match text.char_indices().nth(n) {
        Some((at, _)) => format!("{}…", &text[..at]),
        None => text.to_string(),
    }
}

/// A TOML error as one line: the line of its span, the dotted key toml names (with the field
/// of an unknown-field error), its message; a syntax error, which names no key, quotes its line.
fn toml_error(mut e: toml::de::Error, keys: &KeyLines, text: &str) -> Refusal {
    let line = e.span().map(|s| keys.line_of(s.start));
    let message = e.message().replace('\n', " ");
    // without the input, toml's own rendering names the key path on a line `in `a.b``
    e.set_input(None);
    let rendered = e.to_string();
    let table = rendered
        .lines()
        .find_map(|l| l.strip_prefix("in `").and_then(|k| k.strip_suffix('`')));
    let field = message
        .strip_prefix("unknown field `")
        .and_then(|rest| rest.split('`').next());
    let key = match (table, field) {
        (Some(t), Some(f)) => Some(format!("{t}.{f}")),
        (t, f) => t.or(f).map(str::to_string),
    };
    let key = key.map(|k| indexed(&k, text, line));
    let (name, msg) = (
        keys.name(),
        clipped(&printable(&plain_types(&message)), 240),
    );
    match (line, key) {
        (line, Some(k)) => Refusal::from(KeyError {
            file: name.to_string(),
            line,
            key: printable(&k),
            what: msg,
        }),
        (Some(l), None) => {
            let quoted = text.lines().nth(l - 1).unwrap_or("").trim();
            Refusal::msg(format!(
                "{name}:{l}: {msg} (in `{}`)",
                clipped(&printable(quoted), 80)
            ))
        }
        (None, None) => Refusal::msg(format!("{name}: {msg}")),
    }
}
