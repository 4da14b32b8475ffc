//! A run's `summary.json` and its table on the terminal, and the error that makes an unsafe run
//! exit with code 3.

use crate::outputs::xy;
use gvdeploy::sim::{SafetyMonitor, Scenario, StepRecord, Violation, ViolationKind};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The exit code of a run that broke its guarantee.
pub const UNSAFE_EXIT_CODE: u8 = 3;

/// A run that broke its guarantee: `main` prints it and exits with [`UNSAFE_EXIT_CODE`].
#[derive(Debug, thiserror::Error)]
#[error("the run was unsafe: {what}; its outputs are in {}", directory.display())]
pub struct UnsafeRun {
    what: String,
    directory: PathBuf,
}

impl UnsafeRun {
    /// `what` broke, the outputs in `directory`.
    pub fn new(what: String, directory: &Path) -> Self {
        Self {
            what,
            directory: directory.to_path_buf(),
        }
    }
}

#[derive(Debug, Serialize)]
struct FinalAgent {
    id: usize,
    real: [f64; 2],
    nominal: [f64; 2],
    chebyshev: Option<[f64; 2]>,
    dist_real_nominal: f64,
    dist_nominal_chebyshev: Option<f64>,
    /// Largest one-period distance of the real position from model (1)'s prediction.
    max_model_deviation: f64,
}

/// The first breach, agents counted from 1.
#[derive(Debug, Serialize)]
struct ViolationOut {
    t: f64,
    agent: usize,
    kind: &'static str,
    margin: Option<f64>,
    altitude_error: Option<f64>,
}

impl ViolationOut {
    fn new(v: &Violation) -> Self {
        let (kind, margin, altitude_error) = match v.kind {
            ViolationKind::OutsideCell { margin } => ("outside_cell", Some(margin), None),
            ViolationKind::NonFinite => ("non_finite", None, None),
            ViolationKind::Altitude { error } => ("altitude", None, Some(error)),
            _ => ("other", None, None),
        };
        Self {
            t: v.t,
            agent: v.agent + 1,
            kind,
            margin,
            altitude_error,
        }
    }

    fn describe(&self) -> String {
        match (self.kind, self.margin, self.altitude_error) {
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
#[derive(Debug, Serialize)]
pub struct Summary {
    plant: &'static str,
    agents: usize,
    steps: usize,
    duration_s: f64,
    seed: u64,
    workspace: Vec<[f64; 2]>,
    half_extents: Vec<[f64; 2]>,
    /// No real position left its cell or diverged, no altitude beyond the bound.
    safe: bool,
    /// The faults (1-based) declared beyond their rectangles: outside the guarantees on purpose.
    beyond_guarantees: Vec<usize>,
    first_violation: Option<ViolationOut>,
    min_cell_margin: f64,
    min_pair_distance: f64,
    fallback_steps: usize,
    clamped_steps: usize,
    max_altitude_error: Option<f64>,
    #[serde(rename = "final")]
    final_agents: Vec<FinalAgent>,
    wall_time_s: f64,
    /// The transport of a run over a network (absent for an in-process run).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub transport: Option<TransportOut>,
}

/// An agent process that died during the run.
#[derive(Debug, Clone, Serialize)]
pub struct LostAgent {
    /// The agent, from 1.
    pub agent: usize,
    /// Its last logged step and time (s).
    pub last_step: usize,
    pub last_t: f64,
}

/// `summary.json`'s figures of a run over the Zenoh transport.
#[derive(Debug, Clone, Serialize)]
pub struct TransportOut {
    pub kind: &'static str,
    pub clock: &'static str,
    /// Agent processes started.
    pub processes: usize,
    /// The injected faults.
    pub loss: f64,
    pub delay_ms: u64,
    pub jitter_ms: u64,
    pub fault_seed: u64,
    /// Agent processes that died (killed, or failed) before the end.
    pub lost_agents: Vec<LostAgent>,
    /// Neighbour-steps taken from a stale (grown) broadcast, and held after a death.
    pub stale_broadcasts: u64,
    pub held_broadcasts: u64,
    /// The fleet's wall time per control step (ms): median and 99th percentile.
    pub step_ms_median: f64,
    pub step_ms_p99: f64,
}

impl Summary {
    /// The summary of a finished run: its scenario, monitor and last step.
    pub fn new(
        sc: &Scenario,
        m: &SafetyMonitor,
        last: &StepRecord,
        steps: usize,
        clamped_steps: usize,
        wall_time_s: f64,
    ) -> Self {
        let deviation = |i: usize| m.max_model_deviation.get(i).copied().unwrap_or(0.0);
        Self {
            plant: sc.plant.name(),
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
            clamped_steps,
            max_altitude_error: m.max_altitude_error,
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
                    max_model_deviation: deviation(a.id),
                })
                .collect(),
            wall_time_s,
            transport: None,
        }
    }

    /// The error to exit with when the run was unsafe.
    pub fn unsafe_run(&self, directory: &Path) -> Option<UnsafeRun> {
        let what = self.first_violation.as_ref()?.describe();
        Some(UnsafeRun {
            what,
            directory: directory.to_path_buf(),
        })
    }

    /// The table printed after a run.
    pub fn table(&self, written: &[PathBuf]) -> String {
        let mut t = String::new();
        let plant = match self.plant {
            "integrator" => "point-mass",
            other => other,
        };
        t += &format!(
            "{} agents, {plant} plant, {} control steps over {:.1} s (simulated in {:.3} s)\n",
            self.agents, self.steps, self.duration_s, self.wall_time_s
        );
        let verdict = match &self.first_violation {
            None => "every real position stayed in its cell".to_string(),
            Some(v) => format!("UNSAFE: {}", v.describe()),
        };
        t += &format!(
            "smallest cell margin {:.4} m ({verdict}), smallest distance between agents {:.3} m, fallbacks {}, clamped duty cycles {}\n",
            self.min_cell_margin, self.min_pair_distance, self.fallback_steps, self.clamped_steps
        );
        if let Some(a) = self.max_altitude_error {
            t += &format!("largest altitude error {a:.4} m\n");
        }
        t += "\nagent   real x   real y   |x − x̄| [m]   |x̄ − cheb| [m]   off model (1) [m]\n";
        for f in &self.final_agents {
            let cheb = f
                .dist_nominal_chebyshev
                .map_or("-".into(), |d| format!("{d:.2e}"));
            t += &format!(
                "{:>5} {:>8.3} {:>8.3} {:>13.4} {:>16} {:>19.2e}\n",
                f.id, f.real[0], f.real[1], f.dist_real_nominal, cheb, f.max_model_deviation
            );
        }
        t += "\nwrote:";
        for w in written {
            t += &format!(" {}", w.display());
        }
        t
    }
}
