//! `agent-N.jsonl`: one agent's record of a run, written by its own process one control step
//! per line (each line flushed as it is written, so a killed process loses nothing it had
//! logged) and merged by the launcher into a run's outputs (`steps.jsonl`, `summary.json`,
//! figures). Floats are written as the shortest text that reads back to the same `f64` and read
//! back exactly (serde_json's `float_roundtrip`), so a merged run equals the in-process run to
//! the bit. A non-finite number (a diverged plant) is written `null` and read back as NaN.

use crate::error::{refuse as bail, Context, Refused as Result};
use gvdeploy::agent::StepOutcome;
use gvdeploy::geometry::Vec2;
use gvdeploy::plant::QuadrotorSample;
use gvdeploy::qp::QpStatus;
use gvdeploy::sim::AgentRecord;
use serde::{Deserialize, Deserializer, Serialize};
use std::path::Path;

/// The record file of agent `id` (from 1) in `dir`.
pub fn agent_record_path(dir: &Path, id: usize) -> std::path::PathBuf {
    dir.join(format!("agent-{id}.jsonl"))
}

pub(crate) fn num<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

fn pair<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    let [x, y] = <[Option<f64>; 2]>::deserialize(d)?;
    Ok([x.unwrap_or(f64::NAN), y.unwrap_or(f64::NAN)])
}

/// One agent at one control step, as its process logged it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AgentLine {
    /// The control step.
    pub k: u64,
    /// `k Ts` (s).
    pub t: f64,
    /// The agent, from 1.
    pub agent: usize,
    /// The real position (the simulated plant's; only the monitor uses it).
    #[serde(deserialize_with = "pair")]
    pub real: [f64; 2],
    /// The measurement.
    #[serde(deserialize_with = "pair")]
    pub measured: [f64; 2],
    /// The estimate.
    #[serde(deserialize_with = "pair")]
    pub estimate: [f64; 2],
    /// The nominal position.
    #[serde(deserialize_with = "pair")]
    pub nominal: [f64; 2],
    /// The objective point.
    #[serde(deserialize_with = "pair")]
    pub objective: [f64; 2],
    /// The Chebyshev centre of the cell (`null`: an empty cell).
    pub chebyshev: Option<[f64; 2]>,
    /// Its radius.
    #[serde(deserialize_with = "num")]
    pub chebyshev_radius: f64,
    /// With the centroid objective, the projected centroid aimed at.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centroid: Option<[f64; 2]>,
    /// The cell's vertices.
    pub cell: Vec<[f64; 2]>,
    /// The nominal inputs planned.
    pub plan: Vec<[f64; 2]>,
    /// The command.
    #[serde(deserialize_with = "pair")]
    pub command: [f64; 2],
    /// `optimal`, or the fallback: `plan_tail`, `hold`, `recover` ([`StepOutcome::name`]).
    pub outcome: StepOutcome,
    /// `optimal`, `infeasible`, `max_iterations`, `numerical_error` ([`QpStatus::name`]).
    pub qp_status: QpStatus,
    /// The real position's signed margin in the cell.
    #[serde(deserialize_with = "num")]
    pub cell_margin: f64,
    /// What the plant adds (its process's: the agent's, or the vehicle's over ROS 2).
    #[serde(flatten)]
    pub plant: PlantLine,
    /// Neighbours taken from a stale (grown) broadcast at this step.
    #[serde(default)]
    pub stale: u32,
    /// Neighbours held after their liveliness was lost.
    #[serde(default)]
    pub held: u32,
    /// The agent kept its cell at this step: the cell from what it heard no longer held its
    /// tube, and it used the hull of that cell and the next cell it planned into before.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub kept_cell: bool,
    /// The agent braked at this step under the acknowledged-motion rule (some live agent had
    /// not acknowledged a recent broadcast of it).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub braked: bool,
    /// The vehicle's pose did not arrive (over ROS 2): the agent braked to hold, without a
    /// measurement (`measured` is `null`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub pose_missing: bool,
    /// Broadcasts refused so far (a signed fleet; written once something was).
    #[serde(default, skip_serializing_if = "Rejections::is_empty")]
    pub rejected: Rejections,
    /// Wall clock at the end of the step (ns since the Unix epoch).
    #[serde(default)]
    pub wall_ns: u64,
    /// Time spent waiting for the neighbours' broadcasts (ns).
    #[serde(default)]
    pub wait_ns: u64,
}

/// The record file of agent `id`'s vehicle process (from 1) in `dir` (`gvdeploy vehicle`).
pub fn vehicle_record_path(dir: &Path, id: usize) -> std::path::PathBuf {
    dir.join(format!("vehicle-{id}.jsonl"))
}

/// One vehicle at one control step, as its own process (`gvdeploy vehicle`) logged it: what the
/// agent's record cannot know over ROS 2, merged into it by step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VehicleLine {
    /// The control step.
    pub k: u64,
    /// The agent, from 1.
    pub agent: usize,
    /// The real position at step `k`.
    #[serde(deserialize_with = "pair")]
    pub real: [f64; 2],
    /// The measurement sent.
    #[serde(deserialize_with = "pair")]
    pub measured: [f64; 2],
    /// The command flown from step `k` to `k + 1` (`null`: none came).
    pub command: Option<[f64; 2]>,
    /// What the plant adds.
    #[serde(flatten)]
    pub plant: PlantLine,
}

/// What a step's line holds of the plant flown, whichever process flies it (the agent's own, or
/// the vehicle's over ROS 2, merged into the agent's line by step).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PlantLine {
    /// A flying plant's altitude error (m).
    #[serde(default)]
    pub altitude_error: Option<f64>,
    /// Inner steps with clamped inputs so far (a quadrotor's).
    #[serde(default)]
    pub clamped: usize,
    /// The 1 ms samples the plant logged since the previous line: `t`, the 12 states, the 4
    /// duty cycles.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub samples: Vec<Vec<f64>>,
}

impl AgentLine {
    /// Takes the plant's fields from the vehicle's line of the same step: where the agent did
    /// not know the real position (a PX4 has none to tell it), the real position's margin in
    /// the cell is the vehicle's.
    pub fn merge_vehicle(&mut self, v: &VehicleLine) {
        if self.real != v.real {
            let cell: Vec<Vec2> = self.cell.iter().copied().map(vec2).collect();
            self.cell_margin = gvdeploy::geometry::ConvexPolygon::from_points(&cell)
                .map_or(f64::NAN, |c| c.margin(vec2(v.real)));
        }
        self.real = v.real;
        self.plant.clone_from(&v.plant);
    }
}

/// Broadcasts an agent refused, by reason (signed fleets, docs/protocol.md), counted from the
/// start of its run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Rejections {
    /// Not signed (or not the length of a signed broadcast).
    pub unsigned: u64,
    /// Signed, but not by the agent it claims to be.
    pub bad_signature: u64,
    /// Correctly signed, but older than the sender's last broadcast but one: a replay.
    pub replayed: u64,
    /// For a step further ahead than any agent can be (not even checked: a flood costs nothing).
    pub out_of_rate: u64,
    /// The first refused message: when (ns since the Unix epoch) and the sender it claimed
    /// (from 1, as on the wire even beyond the fleet; 0 when too short to claim one).
    pub first: Option<(u64, usize)>,
}

impl Rejections {
    /// Whether nothing was refused.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }

    /// Every refusal.
    pub fn total(&self) -> u64 {
        self.unsigned + self.bad_signature + self.replayed + self.out_of_rate
    }

    /// Adds another agent's counts (the earlier first refusal kept).
    pub fn add(&mut self, o: &Self) {
        self.unsigned += o.unsigned;
        self.bad_signature += o.bad_signature;
        self.replayed += o.replayed;
        self.out_of_rate += o.out_of_rate;
        self.first = match (self.first, o.first) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
    }
}

/// A point as written in the crate's JSON files.
pub(crate) fn xy(v: Vec2) -> [f64; 2] {
    [v.x, v.y]
}

fn vec2(p: [f64; 2]) -> Vec2 {
    Vec2::new(p[0], p[1])
}

impl AgentLine {
    /// The line of `rec` at step `k`; the plant's and the transport's fields are left at zero.
    pub fn new(k: u64, t: f64, rec: &AgentRecord) -> Self {
        Self {
            k,
            t,
            agent: rec.id + 1,
            real: xy(rec.real),
            measured: xy(rec.measured),
            estimate: xy(rec.estimate),
            nominal: xy(rec.nominal),
            objective: xy(rec.objective),
            chebyshev: rec.chebyshev.map(xy),
            chebyshev_radius: rec.chebyshev_radius,
            centroid: rec.centroid.map(xy),
            cell: rec.cell.iter().copied().map(xy).collect(),
            plan: rec.plan.iter().copied().map(xy).collect(),
            command: xy(rec.command),
            outcome: rec.outcome,
            qp_status: rec.qp_status,
            cell_margin: rec.cell_margin,
            plant: PlantLine::default(),
            stale: 0,
            held: 0,
            kept_cell: false,
            braked: false,
            pose_missing: false,
            rejected: Rejections::default(),
            wall_ns: 0,
            wait_ns: 0,
        }
    }

    /// The library's record of the line.
    pub fn record(&self) -> crate::Result<AgentRecord> {
        self.record_inner()
            .map_err(crate::ScenarioFileError::of(crate::FileErrorKind::Format))
    }

    fn record_inner(&self) -> Result<AgentRecord> {
        let (outcome, qp_status) = (self.outcome, self.qp_status);
        if self.agent == 0 {
            bail!("agent 0; agents count from 1");
        }
        Ok(AgentRecord {
            id: self.agent - 1,
            real: vec2(self.real),
            measured: vec2(self.measured),
            estimate: vec2(self.estimate),
            nominal: vec2(self.nominal),
            objective: vec2(self.objective),
            chebyshev: self.chebyshev.map(vec2),
            chebyshev_radius: self.chebyshev_radius,
            centroid: self.centroid.map(vec2),
            cell: self.cell.iter().copied().map(vec2).collect(),
            plan: self.plan.iter().copied().map(vec2).collect(),
            command: vec2(self.command),
            outcome,
            qp_status,
            cell_margin: self.cell_margin,
        })
    }

    /// The plant's samples of the line.
    pub fn quadrotor_samples(&self) -> crate::Result<Vec<QuadrotorSample>> {
        self.samples_inner()
            .map_err(crate::ScenarioFileError::of(crate::FileErrorKind::Format))
    }

    fn samples_inner(&self) -> Result<Vec<QuadrotorSample>> {
        (self.plant.samples.iter())
            .map(|row| match row.as_slice() {
                [t, rest @ ..] if rest.len() == 16 => Ok(QuadrotorSample {
                    t: *t,
                    state: gvdeploy::plant::State::from_column_slice(&rest[..12]),
                    duty: gvdeploy::plant::Inputs::from_column_slice(&rest[12..]),
                }),
                _ => bail!("a sample has 17 numbers (t, 12 states, 4 duty cycles)"),
            })
            .collect()
    }
}

/// A sample as a row of the record: `t`, the 12 states, the 4 duty cycles.
pub fn sample_row(s: &QuadrotorSample) -> Vec<f64> {
    let mut row = Vec::with_capacity(17);
    row.push(s.t);
    row.extend(s.state.iter().chain(s.duty.iter()));
    row
}

/// Reads an agent's record. A last line cut short (its process killed while writing it) is
/// dropped; any other broken line is an error naming the file and the line.
pub fn read_agent_record(path: &Path) -> crate::Result<Vec<AgentLine>> {
    read_inner(path).map_err(crate::ScenarioFileError::of(crate::FileErrorKind::Format))
}

/// Reads `vehicle-N.jsonl` (a last line cut short by a killed process is dropped).
pub fn read_vehicle_record(path: &Path) -> crate::Result<Vec<VehicleLine>> {
    read_inner(path).map_err(crate::ScenarioFileError::of(crate::FileErrorKind::Format))
}

fn read_inner<T: serde::de::DeserializeOwned>(path: &Path) -> Result<Vec<T>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let complete = text.ends_with('\n');
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::with_capacity(lines.len());
    for (n, line) in lines.iter().enumerate() {
        match serde_json::from_str::<T>(line) {
            Ok(l) => out.push(l),
            Err(_) if n + 1 == lines.len() && !complete => break,
            Err(e) => bail!("{} line {}: {e}", path.display(), n + 1),
        }
    }
    Ok(out)
}
