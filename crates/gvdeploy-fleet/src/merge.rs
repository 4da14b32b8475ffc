//! The records of a fleet's agent processes (`agents/agent-N.jsonl`) merged into the steps of
//! one run, observed by the safety monitor through the same call as the in-process simulation
//! ([`SafetyMonitor::observe_step`](gvdeploy::sim::SafetyMonitor::observe_step)), so that a
//! lossless lockstep run gives the in-process `summary.json` to the bit.
//!
//! An agent whose process died stays in the record at its last logged state (its vehicle holds
//! position: the rule of `docs/protocol.md`); it is left out of `steps.jsonl`, `positions.csv`
//! and the monitor's cell checks from then on, kept in the distance between agents (its vehicle
//! is still there), and listed in `summary.json`'s `transport.lost_agents`.

use crate::fleet_error::{FleetError, Result};
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::plant::QuadrotorSample;
use gvdeploy::sim::{mean_spacing, FleetPlan, SafetyMonitor, Scenario, StepRecord};
use gvdeploy::voronoi::{closest_pair_distance, PointGrid};
use gvdeploy_scenario::record::{
    agent_record_path, read_agent_record, read_vehicle_record, vehicle_record_path, AgentLine,
};
use gvdeploy_scenario::run::FleetRun;
use gvdeploy_scenario::summary::{nearest_rank, LostAgent, TransportOut};
use gvdeploy_scenario::ScenarioFile;
use std::path::Path;

/// A run merged from its agents' records.
pub struct Merged {
    scenario: Scenario,
    plan: FleetPlan,
    lines: Vec<Vec<AgentLine>>,
    k: usize,
    record: StepRecord,
    monitor: SafetyMonitor,
    grid: PointGrid,
    real: Vec<Vec2>,
    /// The grid's cell size for the closest-pair search, as the simulation's.
    spacing: f64,
    logs: Vec<(usize, Vec<QuadrotorSample>)>,
    transport: TransportOut,
}

impl Merged {
    /// Reads every agent's record from `dir`; `killed[i]` says the launcher killed agent `i`.
    pub fn read(
        file: &ScenarioFile,
        plan: FleetPlan,
        dir: &Path,
        killed: Vec<bool>,
        configured: TransportOut,
    ) -> Result<Self> {
        let sc = file.scenario.clone();
        let (n, total) = (sc.agents.len(), sc.steps() + 1);
        let mut lines = Vec::with_capacity(n);
        let mut lost_agents = Vec::new();
        for (i, &was_killed) in killed.iter().enumerate().take(n) {
            let l = read_agent_record(&agent_record_path(dir, i + 1))?;
            for (k, line) in l.iter().enumerate() {
                if line.k != k as u64 || line.agent != i + 1 {
                    return Err(FleetError::Record(format!(
                        "agent {}'s record: line {} is step {} of agent {}, expected step {k}",
                        i + 1,
                        k + 1,
                        line.k,
                        line.agent
                    )));
                }
            }
            if l.is_empty() {
                let what = format!("agent {}'s process logged no step", i + 1);
                return Err(FleetError::Record(what));
            }
            let mut l = l;
            overlay_vehicle(&mut l, dir, i)?;
            if l.len() < total {
                if !was_killed {
                    return Err(FleetError::Record(format!(
                        "agent {}'s record stops at step {} of {total}",
                        i + 1,
                        l.len()
                    )));
                }
                lost_agents.push(LostAgent {
                    agent: i + 1,
                    last_step: l.len() - 1,
                    last_t: l[l.len() - 1].t,
                });
            }
            lines.push(l);
        }
        let detail = file.output.detail(n);
        let mut logs = Vec::new();
        for &i in &detail {
            let samples: Vec<QuadrotorSample> = (lines[i].iter())
                .map(AgentLine::quadrotor_samples)
                .collect::<gvdeploy_scenario::Result<Vec<_>>>()?
                .concat();
            if !samples.is_empty() {
                logs.push((i, samples));
            }
        }
        let transport = transport_figures(configured, &lines, lost_agents, total);
        Ok(Self {
            record: StepRecord::default(),
            monitor: SafetyMonitor::default(),
            grid: PointGrid::new(),
            real: Vec::with_capacity(n),
            spacing: mean_spacing(&sc.workspace, n),
            k: 0,
            scenario: sc,
            plan,
            lines,
            logs,
            transport,
        })
    }
}

/// The transport's figures (beyond the `configured` ones): stale and held neighbour-steps, and
/// the fleet's wall time per step (from the latest end of each step over the agents).
/// Over ROS 2 (`--transport ros2`) the plant is in the vehicle's process: its real position,
/// altitude and samples come from `vehicle-N.jsonl`, step by step.
fn overlay_vehicle(lines: &mut [AgentLine], dir: &Path, i: usize) -> Result<()> {
    let path = vehicle_record_path(dir, i + 1);
    if !path.is_file() {
        return Ok(());
    }
    let vehicle = read_vehicle_record(&path)?;
    for line in lines.iter_mut() {
        match vehicle.get(line.k as usize) {
            Some(v) if v.k == line.k => line.merge_vehicle(v),
            _ => {
                return Err(FleetError::Record(format!(
                    "vehicle {}'s record has no step {} of its agent's",
                    i + 1,
                    line.k
                )))
            }
        }
    }
    Ok(())
}

fn transport_figures(
    configured: TransportOut,
    lines: &[Vec<AgentLine>],
    lost_agents: Vec<LostAgent>,
    total: usize,
) -> TransportOut {
    let ends: Vec<u64> = (0..total)
        .map(|k| {
            (lines.iter().filter_map(|l| l.get(k)))
                .map(|l| l.wall_ns)
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut per_step: Vec<f64> = (ends.windows(2))
        .map(|w| w[1].saturating_sub(w[0]) as f64 * 1e-6)
        .collect();
    per_step.sort_by(f64::total_cmp);
    let spent: f64 = per_step.iter().sum::<f64>() * 1e-3;
    let steps_per_second = if spent > 0.0 {
        per_step.len() as f64 / spent
    } else {
        0.0
    };
    let all = lines.iter().flatten();
    let missing = all.clone().filter(|l| l.pose_missing).count() as u64;
    let rejected = configured.rejected.map(|_| {
        let mut sum = gvdeploy_scenario::record::Rejections::default();
        for last in lines.iter().filter_map(|l| l.last()) {
            sum.add(&last.rejected);
        }
        sum
    });
    TransportOut {
        rejected,
        poses_missing: configured.poses_missing.map(|_| missing),
        processes: lines.len(),
        lost_agents,
        stale_broadcasts: all.clone().map(|l| u64::from(l.stale)).sum(),
        held_broadcasts: all.clone().map(|l| u64::from(l.held)).sum(),
        kept_cells: all.clone().filter(|l| l.kept_cell).count() as u64,
        braked_steps: all.filter(|l| l.braked).count() as u64,
        steps_per_second,
        step_ms_median: nearest_rank(&per_step, 0.5),
        step_ms_p99: nearest_rank(&per_step, 0.99),
        ..configured
    }
}

impl FleetRun for Merged {
    fn total_steps(&self) -> usize {
        self.scenario.steps() + 1
    }

    fn advance(&mut self) -> gvdeploy_scenario::Result<()> {
        let k = self.k;
        let ts = self.scenario.controller.ts();
        let n = self.lines.len();
        self.record.t = k as f64 * ts;
        if self.record.agents.len() != n {
            // every record has step 0 (checked when read)
            self.record.agents = (self.lines.iter())
                .map(|l| l[0].record())
                .collect::<gvdeploy_scenario::Result<_>>()?;
        }
        for (i, l) in self.lines.iter().enumerate() {
            if let Some(line) = l.get(k) {
                self.record.agents[i] = line.record()?;
            } else {
                // dead: its vehicle holds its last logged state
                let held = &mut self.record.agents[i];
                held.command = Vec2::zeros();
            }
        }
        let live = |i: usize| k < self.lines[i].len();
        self.real.clear();
        self.real.extend(self.record.agents.iter().map(|a| a.real));
        let pair = closest_pair_distance(&self.real, &mut self.grid, self.spacing);
        self.record.coverage_cost = self.scenario.coverage_cost(self.record.t, &self.real);
        let altitudes =
            (self.lines.iter()).map(|l| l.get(k).and_then(|line| line.plant.altitude_error));
        self.monitor
            .observe_step(&self.record, live, pair, altitudes);
        let agents = &self.record.agents;
        if k + 1 < self.total_steps() {
            for (i, (a, l)) in agents.iter().zip(&self.lines).enumerate() {
                // model (1): x(k+1) = x(k) + Ts v(k)
                if let Some(next) = l.get(k + 1) {
                    let predicted = a.real + a.command * ts;
                    let actual = Vec2::new(next.real[0], next.real[1]);
                    self.monitor.observe_model(i, predicted, actual);
                }
            }
        }
        self.k += 1;
        Ok(())
    }

    fn record(&self) -> &StepRecord {
        &self.record
    }

    fn live(&self, i: usize) -> bool {
        self.k <= self.lines[i].len()
    }

    fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    fn monitor(&self) -> &SafetyMonitor {
        &self.monitor
    }

    fn s_sums(&self) -> Vec<ConvexPolygon> {
        self.plan
            .designs()
            .iter()
            .map(|d| d.tube().clone())
            .collect()
    }

    fn take_samples(&mut self) -> Vec<(usize, Vec<QuadrotorSample>)> {
        // the records are read whole: every sample goes at the first call
        std::mem::take(&mut self.logs)
    }

    fn clamped_steps(&self) -> usize {
        self.lines
            .iter()
            .filter_map(|l| l.last())
            .map(|l| l.plant.clamped)
            .sum()
    }

    fn transport(&self) -> Option<TransportOut> {
        Some(self.transport.clone())
    }
}
