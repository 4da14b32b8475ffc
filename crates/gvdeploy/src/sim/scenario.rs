//! A scenario: everything a run needs, with the paper's values as defaults. Each default is
//! defined once, in the layer it belongs to ([`TubeSettings::paper`], [`MpcConfig::paper`],
//! [`AgentConfig::paper`], [`DesignParams::paper`]); this module only assembles them.

use super::sensor::{Fault, FaultKind};
use crate::agent::AgentConfig;
use crate::design::{DesignParams, TubeSettings};
use crate::geometry::{ConvexPolygon, Vec2};
use crate::plant::QuadrotorParams;

/// One agent of a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentSpec {
    /// Initial real position; `None` for a random feasible start.
    pub initial: Option<Vec2>,
    /// Half-extents of its measurement rectangle `R0`.
    pub half_extent: Vec2,
}

/// The position layer's parameters, shared by all agents (Sections III–IV): the tube design's
/// settings and the agents' (MPC, objective, cells), each held once.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerParams {
    /// `Ts`, `L`, `v_max` and the gain and invariant-set settings.
    pub tube: TubeSettings,
    /// The MPC (horizon, `Q`, `R`, terminal `λ`, solver), the objective rate, the cells.
    pub agent: AgentConfig,
    /// Communication range (m): each agent uses only the broadcasts of agents whose nominal is
    /// within it, and keeps its cell inside the disc of radius `(range − ‖h_i‖ − h_max)/2`
    /// (see [`Neighbourhood`](crate::voronoi::Neighbourhood)). `None`: unlimited.
    pub comm_range: Option<f64>,
    /// The fleet-wide bound `h_max` on the rectangles' half-diagonals that a limited range
    /// relies on; `None`: the validator derives it (the largest in the fleet).
    pub h_max: Option<f64>,
    /// What the guarantee must be proved against ([`Guarantee::Rectangle`] for a scenario
    /// file that does not say; the paper's own scenario is [`Guarantee::Declared`]).
    pub guarantee: Guarantee,
}

/// What an agent's guarantee (its real position stays in its cell) is proved against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Guarantee {
    /// Every measurement error sequence inside the agent's rectangle `R0`, for the plant
    /// flown: model (1) by (18); a quadrotor by its certificate
    /// ([`certify_quadrotor`](crate::plant::certify_quadrotor)). A scenario that asks for it
    /// and cannot be certified is refused.
    #[default]
    Rectangle,
    /// Only the faults the scenario declares were checked (for a quadrotor: its cascade's
    /// stability, the duty cycles for those faults, the lag): what the paper's tuning allows.
    Declared,
}

impl Guarantee {
    /// Its name in scenario files and outputs: `"rectangle"` or `"declared"`.
    pub fn name(self) -> &'static str {
        match self {
            Guarantee::Rectangle => "rectangle",
            Guarantee::Declared => "declared",
        }
    }
}

impl ControllerParams {
    /// The paper's (Section IV-B); its guarantee is [`Guarantee::Declared`]: the paper's tuning
    /// is not certified for every error in its rectangle on the quadrotor.
    pub fn paper() -> Self {
        Self {
            tube: TubeSettings::paper(),
            agent: AgentConfig::paper(),
            comm_range: None,
            h_max: None,
            guarantee: Guarantee::Declared,
        }
    }

    /// The sampling period `Ts`.
    pub fn ts(&self) -> f64 {
        self.tube.ts
    }

    /// The tube design data of an agent with rectangle `half_extent` in `workspace`.
    pub fn design_params(&self, half_extent: Vec2, workspace: &ConvexPolygon) -> DesignParams {
        let mpc = &self.agent.mpc;
        DesignParams::new(&self.tube, half_extent, workspace.clone(), mpc.q, mpc.r)
    }
}

/// The vehicle model a scenario declares.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum PlantModel {
    /// The paper's position model (1).
    PointMass,
    /// The nonlinear quadrotor with its inner loops (Section IV).
    Quadrotor(QuadrotorParams),
}

impl PlantModel {
    /// The quadrotor's parameters, if the plant is one.
    pub fn quadrotor(&self) -> Option<&QuadrotorParams> {
        match self {
            Self::Quadrotor(q) => Some(q),
            Self::PointMass => None,
        }
    }

    /// Its name: `"integrator"` or `"quadrotor"`.
    pub fn name(&self) -> &'static str {
        match self {
            PlantModel::PointMass => "integrator",
            PlantModel::Quadrotor(_) => "quadrotor",
        }
    }
}

/// A whole run: workspace, fleet, faults, controller, plant, duration.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The workspace `W`.
    pub workspace: ConvexPolygon,
    /// The agents, in fleet order.
    pub agents: Vec<AgentSpec>,
    /// Seed of the random start and of the sensor noise.
    pub seed: u64,
    /// The sensor faults.
    pub faults: Vec<Fault>,
    /// Convex obstacles inside the workspace that no agent may enter (`docs/obstacles.md`).
    pub obstacles: Vec<ConvexPolygon>,
    /// The position layer.
    pub controller: ControllerParams,
    /// The vehicles.
    pub plant: PlantModel,
    /// Simulated time (s).
    pub duration: f64,
    /// The importance density the coverage cost is reported for (and the centroid objective
    /// weights by); `None`: not declared, no cost reported.
    pub density: Option<crate::density::Density>,
}

impl Scenario {
    /// The locational cost of the positions `real` at time `t` over the free area, when the
    /// scenario declares a density ([`locational_cost`](crate::voronoi::locational_cost)).
    pub fn coverage_cost(&self, t: f64, real: &[Vec2]) -> Option<f64> {
        let d = self.density.as_ref()?;
        crate::voronoi::locational_cost(&self.workspace, &self.obstacles, d, t, real)
    }

    /// Whether every agent's tube is proved for every input sequence its controller can issue
    /// on the plant flown, a brake and go again included, once [`plan`](Self::plan) accepts
    /// it: model (1) always, a quadrotor fleet only with its certificate
    /// ([`Guarantee::Rectangle`]).
    pub fn every_input_proved(&self) -> bool {
        matches!(self.plant, PlantModel::PointMass)
            || self.controller.guarantee == Guarantee::Rectangle
    }

    /// The paper's scenario (Section IV-B, C): 4 quadrotors in `{|x| <= 5}` with
    /// `R0 = {|r| <= 0.2}` ([`DesignParams::paper`]), a random feasible start, agent 4's sensor
    /// (index 3) biased by `[−0.2, 0.2]` from 13 s, 30 s.
    pub fn paper() -> Self {
        let design = DesignParams::paper();
        Self {
            agents: (0..4)
                .map(|_| AgentSpec {
                    initial: None,
                    half_extent: design.half_extent,
                })
                .collect(),
            workspace: design.workspace,
            seed: 1,
            faults: vec![Fault {
                beyond_rectangle: false,
                agent: 3,
                start: 13.0,
                kind: FaultKind::ConstantBias(Vec2::new(-0.2, 0.2)),
            }],
            obstacles: Vec::new(),
            controller: ControllerParams::paper(),
            plant: PlantModel::Quadrotor(QuadrotorParams::default()),
            duration: 30.0,
            density: None,
        }
    }

    /// A large fleet for scale studies: `n` point-mass agents with the paper's tuning and
    /// rectangles, no faults, in the square that holds a `⌈√n⌉`-column grid of `pitch` m with
    /// half a pitch around it. With `jitter: Some(j)`, the agents start on that grid, each moved
    /// by up to `j` m per axis (seeded); with `None`, from the random feasible start.
    pub fn grid_fleet(n: usize, pitch: f64, jitter: Option<f64>, seed: u64) -> Self {
        let mut s = Self::paper();
        s.plant = PlantModel::PointMass;
        s.faults.clear();
        s.seed = seed;
        let cols = (n as f64).sqrt().ceil().max(1.0) as usize;
        let side = cols as f64 * pitch;
        s.workspace = ConvexPolygon::box_unchecked(Vec2::zeros(), Vec2::repeat(side));
        let half_extent = s.agents[0].half_extent;
        let mut rng = crate::rng::SplitMix64::new(seed ^ 0x9e37_79b9_7f4a_7c15);
        s.agents = (0..n)
            .map(|k| {
                let initial = jitter.map(|j| {
                    let cell = Vec2::new((k % cols) as f64 + 0.5, (k / cols) as f64 + 0.5);
                    cell * pitch + Vec2::new(rng.range(-j, j), rng.range(-j, j))
                });
                AgentSpec {
                    initial,
                    half_extent,
                }
            })
            .collect();
        s
    }

    /// Control steps after `t = 0` of a run: `duration / Ts`, rounded.
    pub fn steps(&self) -> usize {
        (self.duration / self.controller.ts()).round() as usize
    }
}
