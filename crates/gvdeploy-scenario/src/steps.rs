//! `steps.jsonl`: one line per control step with every recorded agent's positions, cell, plan
//! and command (agents counted from 1) — one type that a run writes and the replay reads.

use gvdeploy::agent::StepOutcome;
use gvdeploy::geometry::Vec2;
use gvdeploy::sim::{AgentRecord, StepRecord};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::borrow::Cow;

/// A point as `[x, y]`; a coordinate that is not finite is written `null` (JSON has no NaN) and
/// read back as NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Xy(pub Vec2);

impl Serialize for Xy {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        [self.0.x, self.0.y].serialize(s)
    }
}

impl<'de> Deserialize<'de> for Xy {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let [x, y] = <[Option<f64>; 2]>::deserialize(d)?;
        Ok(Self(Vec2::new(
            x.unwrap_or(f64::NAN),
            y.unwrap_or(f64::NAN),
        )))
    }
}

/// One agent in a line of `steps.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepsAgent {
    /// The agent, counted from 1.
    pub id: usize,
    /// Its real position `x(k)`.
    pub real: Xy,
    /// Its measurement `y(k)`.
    pub measured: Xy,
    /// Its estimate `x̂(k)`.
    pub estimate: Xy,
    /// Its nominal position `x̄(k)`.
    pub nominal: Xy,
    /// Its objective point.
    pub objective: Xy,
    /// Its cell's Chebyshev centre (`null` for an empty cell).
    pub chebyshev: Option<Xy>,
    /// Its cell's Chebyshev radius.
    pub chebyshev_radius: f64,
    /// With the centroid objective, the projected centroid its objective moved towards.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centroid: Option<Xy>,
    /// Its cell's vertices.
    pub cell: Vec<Xy>,
    /// The nominal inputs planned.
    pub plan: Vec<Xy>,
    /// The command `v(k)`.
    pub command: Xy,
    /// `"optimal"`, or `"fallback"` for any of the safe fallbacks.
    pub qp: Cow<'static, str>,
}

/// One line of `steps.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepsLine {
    /// Time `k Ts` (s).
    pub t: f64,
    /// The recorded agents, in fleet order.
    pub agents: Vec<StepsAgent>,
    /// The locational cost of the real positions, with a `[density]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coverage_cost: Option<f64>,
}

impl StepsAgent {
    /// The line's record of an agent.
    pub fn of(a: &AgentRecord) -> Self {
        let pts = |v: &[Vec2]| v.iter().copied().map(Xy).collect();
        Self {
            id: a.id + 1,
            real: Xy(a.real),
            measured: Xy(a.measured),
            estimate: Xy(a.estimate),
            nominal: Xy(a.nominal),
            objective: Xy(a.objective),
            chebyshev: a.chebyshev.map(Xy),
            chebyshev_radius: a.chebyshev_radius,
            centroid: a.centroid.map(Xy),
            cell: pts(&a.cell),
            plan: pts(&a.plan),
            command: Xy(a.command),
            qp: Cow::Borrowed(match a.outcome {
                StepOutcome::Optimal => "optimal",
                StepOutcome::Fallback(_) => "fallback",
            }),
        }
    }

    /// Whether the step's QP was solved (no fallback).
    pub fn optimal(&self) -> bool {
        self.qp == "optimal"
    }
}

impl StepsLine {
    /// The line of a step's record for the agents `detail` (0-based, in fleet order).
    pub fn of(rec: &StepRecord, detail: &[usize]) -> Self {
        Self {
            t: rec.t,
            agents: (detail.iter())
                .filter_map(|&i| rec.agents.get(i))
                .map(StepsAgent::of)
                .collect(),
            coverage_cost: rec.coverage_cost,
        }
    }

    /// The line as JSON (without its newline).
    pub fn to_json(&self) -> serde_json::Result<String> {
        serde_json::to_string(self)
    }

    /// A line read back.
    pub fn parse(line: &str) -> serde_json::Result<Self> {
        serde_json::from_str(line)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_reads_back_as_written_non_finite_coordinates_as_nan() {
        let line = r#"{"t":0.2,"agents":[{"id":1,"real":[1.0,null],"measured":[0.0,0.0],"estimate":[0.0,0.0],"nominal":[0.0,0.0],"objective":[0.0,0.0],"chebyshev":null,"chebyshev_radius":0.0,"cell":[[0.0,0.0],[1.0,0.0],[0.0,1.0]],"plan":[],"command":[0.5,-0.5],"qp":"fallback"}]}"#;
        let parsed = StepsLine::parse(line).unwrap();
        assert!(parsed.agents[0].real.0.y.is_nan() && !parsed.agents[0].optimal());
        assert_eq!(parsed.to_json().unwrap(), line);
    }
}
