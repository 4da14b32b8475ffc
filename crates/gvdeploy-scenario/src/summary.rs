//! A run's `summary.json`: what the command line writes and the Python package returns, from
//! the same values (one type, one serialisation).

use crate::record::xy;
use gvdeploy::sim::{SafetyMonitor, Scenario, StepRecord, Violation, ViolationKind};
use gvdeploy::voronoi::covering_radius_free;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
/// One agent at the run's end, counted from 1.
pub struct FinalAgent {
    /// The agent, counted from 1.
    pub id: usize,
    /// Its real position (m).
    pub real: [f64; 2],
    /// Its nominal position (m).
    pub nominal: [f64; 2],
    /// Its cell's Chebyshev centre (`None` for an empty cell).
    pub chebyshev: Option<[f64; 2]>,
    /// `|x − x̄|` (m).
    #[serde(deserialize_with = "crate::record::num")]
    pub dist_real_nominal: f64,
    /// `|x̄ − x_cheb|` (m), if the cell has a centre.
    pub dist_nominal_chebyshev: Option<f64>,
    /// The projected centroid it aimed at, under the centroid objective (absent otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centroid: Option<[f64; 2]>,
    /// `|x̄ − centroid|` (m), under the centroid objective (absent otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dist_nominal_centroid: Option<f64>,
    /// Largest one-period distance of the real position from model (1)'s prediction.
    #[serde(deserialize_with = "crate::record::num")]
    pub max_model_deviation: f64,
    /// What its guarantee was proved against: `"rectangle"` or `"declared"`.
    pub guarantee: Cow<'static, str>,
}

/// The first breach, agents counted from 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViolationOut {
    /// When (s).
    #[serde(deserialize_with = "crate::record::num")]
    pub t: f64,
    /// Which agent, counted from 1.
    pub agent: usize,
    /// What: `"outside_cell"`, `"non_finite"`, `"altitude"`.
    pub kind: Cow<'static, str>,
    /// For `outside_cell`: the signed margin (m, negative).
    pub margin: Option<f64>,
    /// For `altitude`: the altitude error (m).
    pub altitude_error: Option<f64>,
}

impl ViolationOut {
    /// The breach as written.
    pub fn new(v: &Violation) -> Self {
        let (margin, altitude_error) = match v.kind {
            ViolationKind::OutsideCell { margin } => (Some(margin), None),
            ViolationKind::Altitude { error } => (None, Some(error)),
            _ => (None, None),
        };
        let kind = v.kind.name().into();
        Self {
            t: v.t,
            agent: v.agent + 1,
            kind,
            margin,
            altitude_error,
        }
    }

    /// The breach in words, agents from 1.
    pub fn describe(&self) -> String {
        match (self.kind.as_ref(), self.margin, self.altitude_error) {
            ("outside_cell", Some(m), _) => format!(
                "agent {}'s real position left its cell at t = {:.2} s (by {:.4} m)",
                self.agent, self.t, -m
            ),
            ("non_finite", _, _) => format!(
                "agent {}'s real position is not a finite number at t = {:.2} s (the plant diverged)",
                self.agent, self.t
            ),
            (_, _, Some(e)) => format!(
                "agent {} is {e:.3} m from its altitude at t = {:.2} s (allowed: {} m)",
                self.agent,
                self.t,
                SafetyMonitor::ALTITUDE_BOUND
            ),
            _ => format!("agent {} broke its guarantee at t = {:.2} s", self.agent, self.t),
        }
    }
}

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// `"integrator"` or `"quadrotor"`.
    pub plant: Cow<'static, str>,
    /// What the scenario asked the guarantee to be proved against.
    pub guarantee: Cow<'static, str>,
    /// Agents in the fleet.
    pub agents: usize,
    /// Control steps run.
    pub steps: usize,
    /// Simulated time (s).
    #[serde(deserialize_with = "crate::record::num")]
    pub duration_s: f64,
    /// The scenario's seed.
    pub seed: u64,
    /// The workspace's vertices.
    pub workspace: Vec<[f64; 2]>,
    /// Every agent's rectangle half-extents.
    pub half_extents: Vec<[f64; 2]>,
    /// No real position left its cell or diverged, no altitude beyond the bound.
    pub safe: bool,
    /// The faults (1-based) declared beyond their rectangles: outside the guarantees on purpose.
    pub beyond_guarantees: Vec<usize>,
    /// The first breach of the guarantee, if any.
    pub first_violation: Option<ViolationOut>,
    /// The smallest margin of a real position in its cell (m).
    #[serde(deserialize_with = "crate::record::num")]
    pub min_cell_margin: f64,
    /// The smallest distance between two real positions (m).
    #[serde(deserialize_with = "crate::record::num")]
    pub min_pair_distance: f64,
    /// Agent-steps that used a safe fallback.
    pub fallback_steps: usize,
    /// Those agent-steps by the fallback used (absent in older runs).
    #[serde(default)]
    pub fallbacks: FallbacksOut,
    /// Agent-steps with an empty cell (held in the last non-empty one; no breach by itself).
    #[serde(default)]
    pub empty_cell_steps: usize,
    /// Inner steps with clamped duty cycles.
    pub clamped_steps: usize,
    /// The largest altitude error of a flying plant (m).
    pub max_altitude_error: Option<f64>,
    /// Whether every nominal came, and stayed, within [`Progress::CONVERGED`] of its Chebyshev
    /// centre, and from when (s).
    pub converged: bool,
    /// From when every nominal stayed within 5 cm of its centre (s), if it did.
    pub time_to_converge_s: Option<f64>,
    /// The largest distance from a point of the free area (the workspace minus the obstacles)
    /// to the nearest real position at the end (m): how well the fleet covers its area.
    pub covering_radius: Option<f64>,
    /// With a `[density]`: the locational cost `H` of the real positions at the end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coverage_cost_final: Option<f64>,
    /// With a `[density]`: `coverage_cost_final` over the cost of a centroidal Voronoi
    /// configuration (Lloyd's iteration from the final real positions, no uncertainty).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coverage_cost_ratio: Option<f64>,
    /// The sum of the agents' Chebyshev radii at the end (m), and its smallest over the run.
    #[serde(deserialize_with = "crate::record::num")]
    pub chebyshev_radius_sum: f64,
    /// The smallest sum of Chebyshev radii over the run (m).
    #[serde(deserialize_with = "crate::record::num")]
    pub min_chebyshev_radius_sum: f64,
    #[serde(rename = "final")]
    /// Every agent at the end (`final` in the file).
    pub final_agents: Vec<FinalAgent>,
    /// Wall time of the run (s).
    #[serde(deserialize_with = "crate::record::num")]
    pub wall_time_s: f64,
    /// The transport of a run over a network (absent for an in-process run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transport: Option<TransportOut>,
}

/// An agent process that died during the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LostAgent {
    /// The agent, from 1.
    pub agent: usize,
    /// Its last logged step and time (s).
    pub last_step: usize,
    /// The last step's time (s).
    #[serde(deserialize_with = "crate::record::num")]
    pub last_t: f64,
}

/// `summary.json`'s `fallbacks`: the agent-steps whose MPC problem had no solution, by the safe
/// fallback applied (`docs/protocol.md`; each keeps the guarantee).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct FallbacksOut {
    /// The previous plan's next input (still admissible).
    pub plan_tail: usize,
    /// The nominal held in place.
    pub hold: usize,
    /// The nominal driven back towards its cell's Chebyshev centre (the cell moved away).
    pub recover: usize,
}

/// [`TransportOut::clock`] of records merged by hand (`gvdeploy merge`): the agents' clock and
/// injected faults are their own options, not in their records.
pub const UNKNOWN_CLOCK: &str = "unknown";

/// `summary.json`'s figures of a run over the Zenoh transport.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TransportOut {
    /// The transport: `"zenoh"`.
    pub kind: Cow<'static, str>,
    /// `"lockstep"` or `"realtime"` ([`UNKNOWN_CLOCK`] for records merged by hand).
    pub clock: Cow<'static, str>,
    /// Agent processes started.
    pub processes: usize,
    /// The injected faults.
    #[serde(deserialize_with = "crate::record::num")]
    pub loss: f64,
    /// Added delay of every message (ms).
    pub delay_ms: u64,
    /// Added random delay of every message, up to (ms).
    pub jitter_ms: u64,
    /// The seed of the injected faults.
    pub fault_seed: u64,
    /// Agent processes that died (killed, or failed) before the end.
    pub lost_agents: Vec<LostAgent>,
    /// Neighbour-steps taken from a stale (grown) broadcast, and held after a death.
    pub stale_broadcasts: u64,
    /// Broadcasts replaced by a held one (a dead agent's).
    pub held_broadcasts: u64,
    /// The fleet's wall time per control step (ms): median and 99th percentile.
    #[serde(deserialize_with = "crate::record::num")]
    pub step_ms_median: f64,
    /// The fleet's wall time per step, 99th percentile (ms).
    #[serde(deserialize_with = "crate::record::num")]
    pub step_ms_p99: f64,
    /// Agent steps that kept their cell (heavy loss: see `docs/protocol.md`, "Kept cells").
    #[serde(default)]
    pub kept_cells: u64,
    /// Agent steps that braked under the acknowledged-motion rule.
    #[serde(default)]
    pub braked_steps: u64,
    /// The acknowledged-motion rule's window (`--ack-steps`; absent in older runs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ack_steps: Option<u64>,
    /// The longest half-size of the leash every agent flew (m; absent: none, `--leash off`
    /// or a run without faults).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub leash_m: Option<f64>,
    /// Control steps per second of wall time, the fleet's (its last step's end over the
    /// number of steps after step 0).
    #[serde(default, deserialize_with = "crate::record::num")]
    pub steps_per_second: f64,
    /// Over ROS 2: agent steps run without a pose from the vehicle (braking to hold).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poses_missing: Option<u64>,
    /// Broadcasts refused by the agents of a signed fleet, by reason, summed over the agents.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rejected: Option<crate::record::Rejections>,
    /// What secured the run: `"mutual-tls+acl+signed"`, `"mutual-tls+signed"` or `"insecure"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub security: Option<Cow<'static, str>>,
}

/// What the summary says of convergence and coverage over time, followed step by step.
#[derive(Debug, Clone, Default)]
pub struct Progress {
    /// The last time some nominal was far from its centre (or had none).
    far_at: Option<f64>,
    last_t: f64,
    steps: usize,
    min_radius_sum: f64,
    ts: f64,
}

impl Progress {
    /// A nominal within this of its target (the Chebyshev centre, or the projected centroid it
    /// aims at) has converged (m).
    pub const CONVERGED: f64 = 0.05;

    /// For a run with control period `ts`.
    pub fn new(ts: f64) -> Self {
        Self {
            min_radius_sum: f64::INFINITY,
            ts,
            ..Self::default()
        }
    }

    /// Observes one step.
    pub fn observe(&mut self, rec: &StepRecord) {
        let far = rec.agents.iter().any(|a| {
            a.target()
                .is_none_or(|c| (a.nominal - c).norm() > Self::CONVERGED)
        });
        if far {
            self.far_at = Some(rec.t);
        }
        let sum: f64 = rec.agents.iter().map(|a| a.chebyshev_radius).sum();
        self.min_radius_sum = self.min_radius_sum.min(sum);
        self.last_t = rec.t;
        self.steps += 1;
    }

    /// From when every nominal stayed converged, if it did before the end.
    pub fn converged_at(&self) -> Option<f64> {
        match self.far_at {
            None if self.steps > 0 => Some(0.0),
            // to the microsecond: a step's time, not its float sum (48, not 48.00000000000001)
            Some(t) if t + self.ts <= self.last_t + 1e-9 => {
                Some(((t + self.ts) * 1e6).round() / 1e6)
            }
            _ => None,
        }
    }
}

/// Lloyd's iterations for the centroidal reference, and the move that ends them (m).
const LLOYD_ITERATIONS: usize = 2_000;
const LLOYD_TOLERANCE: f64 = 1e-7;

/// The final cost over the cost of the centroidal configuration Lloyd reaches from the final
/// real positions (see [`Summary::coverage_cost_ratio`]).
fn coverage_ratio(sc: &Scenario, last: &StepRecord) -> Option<f64> {
    let (d, cost) = (sc.density.as_ref()?, last.coverage_cost?);
    let real: Vec<gvdeploy::geometry::Vec2> = last.agents.iter().map(|a| a.real).collect();
    let (w, o) = (&sc.workspace, &sc.obstacles);
    let reached =
        gvdeploy::voronoi::lloyd(w, o, d, last.t, &real, LLOYD_ITERATIONS, LLOYD_TOLERANCE);
    let best = gvdeploy::voronoi::locational_cost(w, o, d, last.t, &reached)?;
    (best > 0.0).then(|| cost / best)
}

impl Summary {
    /// The summary of a finished run: its scenario, monitor, progress and last step.
    pub fn new(
        sc: &Scenario,
        m: &SafetyMonitor,
        progress: &Progress,
        last: &StepRecord,
        steps: usize,
        clamped_steps: usize,
        wall_time_s: f64,
    ) -> Self {
        let deviation = |i: usize| m.max_model_deviation.get(i).copied().unwrap_or(0.0);
        let levels = sc.guarantees();
        let level = |i: usize| levels.get(i).map_or("declared", |g| g.name());
        Self {
            plant: sc.plant.name().into(),
            guarantee: sc.controller.guarantee.name().into(),
            agents: sc.agents.len(),
            steps,
            duration_s: last.t,
            seed: sc.seed,
            workspace: sc.workspace.vertices().iter().copied().map(xy).collect(),
            half_extents: sc.agents.iter().map(|a| xy(a.half_extent)).collect(),
            safe: m.safe(),
            beyond_guarantees: (sc.faults.iter().enumerate())
                .filter_map(|(i, f)| f.beyond_rectangle.then_some(i + 1))
                .collect(),
            first_violation: m.first_violation.as_ref().map(ViolationOut::new),
            min_cell_margin: m.min_cell_margin,
            min_pair_distance: m.min_pair_distance,
            fallback_steps: m.fallback_steps,
            fallbacks: FallbacksOut {
                plan_tail: m.fallbacks.plan_tail,
                hold: m.fallbacks.hold,
                recover: m.fallbacks.recover,
            },
            empty_cell_steps: m.empty_cell_steps,
            clamped_steps,
            max_altitude_error: m.max_altitude_error,
            converged: progress.converged_at().is_some(),
            time_to_converge_s: progress.converged_at(),
            covering_radius: covering_radius_free(
                &sc.workspace,
                &sc.obstacles,
                &last.agents.iter().map(|a| a.real).collect::<Vec<_>>(),
            ),
            coverage_cost_final: last.coverage_cost,
            coverage_cost_ratio: coverage_ratio(sc, last),
            chebyshev_radius_sum: last.agents.iter().map(|a| a.chebyshev_radius).sum(),
            min_chebyshev_radius_sum: if progress.min_radius_sum.is_finite() {
                progress.min_radius_sum
            } else {
                0.0
            },
            final_agents: last
                .agents
                .iter()
                .map(|a| FinalAgent {
                    id: a.id + 1,
                    real: xy(a.real),
                    nominal: xy(a.nominal),
                    chebyshev: a.chebyshev.map(xy),
                    dist_real_nominal: (a.real - a.nominal).norm(),
                    dist_nominal_chebyshev: a.chebyshev.map(|c| (a.nominal - c).norm()),
                    centroid: a.centroid.map(xy),
                    dist_nominal_centroid: a.centroid.map(|c| (a.nominal - c).norm()),
                    max_model_deviation: deviation(a.id),
                    guarantee: level(a.id).into(),
                })
                .collect(),
            wall_time_s,
            transport: None,
        }
    }

    /// The first breach in words, if the run broke its guarantee.
    pub fn verdict(&self) -> Option<String> {
        self.first_violation.as_ref().map(ViolationOut::describe)
    }
}

/// The `q`-quantile of sorted values by nearest rank (`round(q (n − 1))`); 0 for none.
pub fn nearest_rank(sorted: &[f64], q: f64) -> f64 {
    let last = sorted.len().saturating_sub(1);
    sorted
        .get(((last as f64 * q).round() as usize).min(last))
        .copied()
        .unwrap_or(0.0)
}

impl Summary {
    /// A `summary.json` read back (a non-finite number, written `null`, reads as NaN).
    pub fn parse(text: &str) -> serde_json::Result<Self> {
        serde_json::from_str(text)
    }
}
