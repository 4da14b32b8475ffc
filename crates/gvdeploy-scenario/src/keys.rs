//! Where each key of a scenario file stands, and the table from the library's parameter
//! identifiers ([`Param`]) to file keys: what turns the library's typed errors into one line
//! naming the file, the key and its line.

use crate::error::{KeyError, Refusal};
use gvdeploy::sim::Param;
use std::ops::Range;
use toml::Spanned;

/// The file's name and the lines of the keys it sets.
#[derive(Debug, Clone, Default)]
pub struct KeyLines {
    name: String,
    text: String,
    lines: Vec<(String, usize)>,
}

impl KeyLines {
    /// For the file `name` with contents `text`.
    pub fn new(name: &str, text: &str) -> Self {
        Self {
            name: name.to_string(),
            text: text.to_string(),
            lines: Vec::new(),
        }
    }

    /// The file's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// 1-based line of a byte offset.
    pub fn line_of(&self, offset: usize) -> usize {
        let end = offset.min(self.text.len());
        self.text.as_bytes()[..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1
    }

    /// Notes that `key` is set at `span`.
    pub fn note(&mut self, key: &str, span: Range<usize>) {
        let line = self.line_of(span.start);
        self.lines.push((key.to_string(), line));
    }

    /// Notes a spanned value's key and returns the value.
    pub fn take<T>(&mut self, key: &str, value: Spanned<T>) -> T {
        self.note(key, value.span());
        value.into_inner()
    }

    /// The line where `key` is set, if the file sets it.
    pub fn line(&self, key: &str) -> Option<usize> {
        self.lines.iter().find(|(k, _)| k == key).map(|&(_, l)| l)
    }

    /// The first of `candidates` that the file sets, else `default`.
    pub fn written_or(&self, candidates: &[&str], default: &str) -> String {
        candidates
            .iter()
            .find(|k| self.line(k).is_some())
            .map_or(default, |k| k)
            .to_string()
    }

    /// The line of `key`, or else of the nearest table above it that the file has (where the
    /// key would go).
    fn line_or_table(&self, key: &str) -> Option<usize> {
        let mut k = key;
        loop {
            if let Some(l) = self.line(k) {
                return Some(l);
            }
            k = &k[..k.rfind('.')?];
        }
    }

    /// An error about `key`: `file:line: key: what`, at the key's line or its table's, or
    /// `file: key: what` when the file has neither (a default).
    pub fn err(&self, key: &str, what: impl std::fmt::Display) -> Refusal {
        Refusal::from(KeyError {
            file: self.name.clone(),
            line: self.line_or_table(key),
            key: key.to_string(),
            what: what.to_string(),
        })
    }

    /// The file key of a library parameter (indices shown 1-based, as the file counts).
    pub fn key_of(&self, param: Param) -> String {
        let agent_key = |agent: usize, leaf: &str| format!("agents[{}].{leaf}", agent + 1);
        let fault_key = |fault: usize, leaf: &str| format!("faults[{}].{leaf}", fault + 1);
        match param {
            Param::Duration => "duration".into(),
            Param::Workspace => "workspace.vertices".into(),
            Param::Ts => "controller.Ts".into(),
            Param::Horizon => "controller.horizon".into(),
            Param::Q => "controller.Q".into(),
            Param::R => "controller.R".into(),
            Param::L => "controller.L".into(),
            Param::TerminalLambda => "controller.terminal_lambda".into(),
            Param::VMax => "controller.v_max".into(),
            Param::ObjectiveRate => "controller.objective_rate".into(),
            Param::InputChange => "controller.input_change".into(),
            Param::CommRange => "controller.comm_range".into(),
            Param::HMax => "controller.h_max".into(),
            Param::GainLambda => "controller.gain_lambda".into(),
            Param::GainRho => "controller.gain_rho".into(),
            Param::RpiEpsilon => "controller.rpi_epsilon".into(),
            Param::ChordTolerance => "controller.chord_tolerance".into(),
            // an agent not listed takes the fleet's rectangle
            Param::HalfExtent { agent } => {
                let own = agent_key(agent, "half_extent");
                if self.line(&own).is_some() {
                    own
                } else {
                    "fleet.half_extent".into()
                }
            }
            Param::Initial { agent } => agent_key(agent, "initial"),
            Param::Obstacle { obstacle } => format!("obstacles[{}].vertices", obstacle + 1),
            Param::FaultAgent { fault } => fault_key(fault, "agent"),
            Param::FaultStart { fault } => fault_key(fault, "start"),
            Param::FaultBias { fault } => fault_key(fault, "bias"),
            Param::FaultRate { fault } => fault_key(fault, "rate"),
            Param::FaultLimit { fault } => fault_key(fault, "limit"),
            Param::FaultNoise { fault } => fault_key(fault, "half_extent"),
            Param::FaultKind { fault } => fault_key(fault, "kind"),
            Param::Guarantee => "controller.guarantee".into(),
            Param::Quadrotor(q) => format!("plant.quadrotor.{}", q.name()),
            _ => param.to_string(),
        }
    }
}
