//! A scenario: everything a run needs, with the paper's values as defaults.

use super::sensor::{Fault, FaultKind};
use crate::agent::AgentConfig;
use crate::design::DesignParams;
use crate::geometry::{ConvexPolygon, Vec2};
use crate::mpc::MpcConfig;
use crate::qp::QpSolverKind;
use crate::voronoi::CellApproximation;
use nalgebra::Matrix2;

/// One agent of a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentSpec {
    /// Initial real position; `None` for a random feasible start.
    pub initial: Option<Vec2>,
    /// Half-extents of its measurement rectangle `R0`.
    pub half_extent: Vec2,
}

/// The position layer's parameters, shared by all agents (Sections III–IV).
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerParams {
    pub ts: f64,
    pub horizon: usize,
    pub q: Matrix2<f64>,
    pub r: Matrix2<f64>,
    pub terminal_lambda: f64,
    pub v_max: Vec2,
    pub objective_rate: f64,
    pub l: Matrix2<f64>,
    pub gain_lambda: f64,
    pub gain_rho: f64,
    pub rpi_epsilon: f64,
    pub solver: QpSolverKind,
    pub approximation: CellApproximation,
}

impl ControllerParams {
    /// The paper's (Section IV-B).
    pub fn paper() -> Self {
        let mpc = MpcConfig::paper();
        let d = DesignParams::paper();
        Self {
            ts: d.ts,
            horizon: mpc.horizon,
            q: mpc.q,
            r: mpc.r,
            terminal_lambda: mpc.terminal_lambda,
            v_max: d.v_max,
            objective_rate: 0.2,
            l: d.l,
            gain_lambda: d.gain_lambda,
            gain_rho: d.gain_rho,
            rpi_epsilon: d.rpi_epsilon,
            solver: QpSolverKind::ActiveSet,
            approximation: CellApproximation::PaperChords,
        }
    }

    /// The tube design data of an agent with rectangle `half_extent` in `workspace`.
    pub fn design_params(&self, half_extent: Vec2, workspace: &ConvexPolygon) -> DesignParams {
        DesignParams {
            ts: self.ts,
            l: self.l,
            half_extent,
            v_max: self.v_max,
            workspace: workspace.clone(),
            q: self.q,
            r: self.r,
            gain_lambda: self.gain_lambda,
            gain_rho: self.gain_rho,
            rpi_epsilon: self.rpi_epsilon,
        }
    }

    /// The agents' configuration.
    pub fn agent_config(&self) -> AgentConfig {
        AgentConfig {
            mpc: MpcConfig {
                horizon: self.horizon,
                q: self.q,
                r: self.r,
                terminal_lambda: self.terminal_lambda,
                solver: self.solver,
            },
            objective_rate: self.objective_rate,
            approximation: self.approximation,
        }
    }
}

/// A whole run: workspace, fleet, faults, controller, duration.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    pub workspace: ConvexPolygon,
    pub agents: Vec<AgentSpec>,
    /// Seed of the random start and of the sensor noise.
    pub seed: u64,
    pub faults: Vec<Fault>,
    pub controller: ControllerParams,
    /// Simulated time (s).
    pub duration: f64,
}

impl Scenario {
    /// The paper's scenario (Section IV-B, C): 4 agents in `{|x| <= 5}`, `R0 = {|r| <= 0.2}`, a
    /// random feasible start, agent 4's sensor biased by `[−0.2, 0.2]` from 13 s, 30 s.
    pub fn paper() -> Self {
        Self {
            workspace: ConvexPolygon::centered_box(Vec2::zeros(), Vec2::new(5.0, 5.0)),
            agents: (0..4)
                .map(|_| AgentSpec {
                    initial: None,
                    half_extent: Vec2::new(0.2, 0.2),
                })
                .collect(),
            seed: 1,
            faults: vec![Fault {
                agent: 3,
                start: 13.0,
                kind: FaultKind::ConstantBias(Vec2::new(-0.2, 0.2)),
            }],
            controller: ControllerParams::paper(),
            duration: 30.0,
        }
    }
}
