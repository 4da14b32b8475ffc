//! Errors of the simulation layer: what [`Scenario::validate`](super::Scenario::validate) finds,
//! as data. Agent indices are 0-based; each parameter is named by a [`Param`], so a front end can
//! point at the place in its own file format. An error that wraps another layer's keeps it as
//! its `source()` and says only its own part, so a chain of causes prints each once.

use crate::agent::AgentError;
use crate::design::DesignError;
use std::fmt;
use thiserror::Error;

/// A parameter of a scenario. Indices are 0-based.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Param {
    /// [`Scenario::duration`](super::Scenario::duration).
    Duration,
    /// [`Scenario::workspace`](super::Scenario::workspace).
    Workspace,
    /// The sampling period `Ts`.
    Ts,
    /// The MPC horizon `Np`.
    Horizon,
    /// The MPC state weight `Q`.
    Q,
    /// The MPC input weight `R`.
    R,
    /// The observer gain `L`.
    L,
    /// The terminal set's contraction `λ` (21).
    TerminalLambda,
    /// The velocity bound `v_max`.
    VMax,
    /// The objective point's rate.
    ObjectiveRate,
    /// The contraction rate `λ` of the gain LMIs.
    GainLambda,
    /// The input share `ρ` of the gain LMIs.
    GainRho,
    /// The accuracy `ε` of the invariant sets.
    RpiEpsilon,
    /// The chord tolerance of the cells.
    ChordTolerance,
    /// An agent's rectangle `R0`.
    HalfExtent {
        /// The agent.
        agent: usize,
    },
    /// An agent's given initial position.
    Initial {
        /// The agent.
        agent: usize,
    },
    /// The agent a fault belongs to.
    FaultAgent {
        /// The fault.
        fault: usize,
    },
    /// A fault's start time.
    FaultStart {
        /// The fault.
        fault: usize,
    },
    /// A constant fault's bias.
    FaultBias {
        /// The fault.
        fault: usize,
    },
    /// A drift fault's rate.
    FaultRate {
        /// The fault.
        fault: usize,
    },
    /// A drift fault's limit.
    FaultLimit {
        /// The fault.
        fault: usize,
    },
    /// A noise fault's half-extents.
    FaultNoise {
        /// The fault.
        fault: usize,
    },
    /// A parameter of the quadrotor plant.
    Quadrotor(QuadrotorParam),
}

/// A parameter of [`QuadrotorParams`](crate::plant::QuadrotorParams).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
#[allow(missing_docs)] // each names the field of the same name
pub enum QuadrotorParam {
    Mass,
    MotorGain,
    MomentCoeff,
    Arm,
    Inertia,
    Gravity,
    InnerDt,
    Altitude,
    QZ,
    RZ,
    QYaw,
    RYaw,
    QTilt,
    RTilt,
}

impl QuadrotorParam {
    /// The field's name.
    pub fn name(self) -> &'static str {
        use QuadrotorParam::*;
        match self {
            Mass => "mass",
            MotorGain => "motor_gain",
            MomentCoeff => "moment_coeff",
            Arm => "arm",
            Inertia => "inertia",
            Gravity => "gravity",
            InnerDt => "inner_dt",
            Altitude => "altitude",
            QZ => "q_z",
            RZ => "r_z",
            QYaw => "q_yaw",
            RYaw => "r_yaw",
            QTilt => "q_tilt",
            RTilt => "r_tilt",
        }
    }
}

impl fmt::Display for Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Param::Duration => write!(f, "duration"),
            Param::Workspace => write!(f, "workspace"),
            Param::Ts => write!(f, "Ts"),
            Param::Horizon => write!(f, "horizon"),
            Param::Q => write!(f, "Q"),
            Param::R => write!(f, "R"),
            Param::L => write!(f, "L"),
            Param::TerminalLambda => write!(f, "terminal_lambda"),
            Param::VMax => write!(f, "v_max"),
            Param::ObjectiveRate => write!(f, "objective_rate"),
            Param::GainLambda => write!(f, "gain_lambda"),
            Param::GainRho => write!(f, "gain_rho"),
            Param::RpiEpsilon => write!(f, "rpi_epsilon"),
            Param::ChordTolerance => write!(f, "chord_tolerance"),
            Param::HalfExtent { agent } => write!(f, "agents[{agent}].half_extent"),
            Param::Initial { agent } => write!(f, "agents[{agent}].initial"),
            Param::FaultAgent { fault } => write!(f, "faults[{fault}].agent"),
            Param::FaultStart { fault } => write!(f, "faults[{fault}].start"),
            Param::FaultBias { fault } => write!(f, "faults[{fault}].bias"),
            Param::FaultRate { fault } => write!(f, "faults[{fault}].rate"),
            Param::FaultLimit { fault } => write!(f, "faults[{fault}].limit"),
            Param::FaultNoise { fault } => write!(f, "faults[{fault}].half_extent"),
            Param::Quadrotor(q) => write!(f, "quadrotor.{}", q.name()),
        }
    }
}

/// The range a number must lie in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Allowed {
    /// A finite number > 0.
    Positive,
    /// A finite number >= 0.
    NonNegative,
    /// `0 < value < 1`.
    OpenUnit,
    /// `0 < value <= 1`.
    UnitLeftOpen,
    /// An integer from 1 to 50.
    Horizon,
    /// Finite numbers > 0 (each entry).
    PositiveEntries,
    /// Finite numbers >= 0 (each entry).
    NonNegativeEntries,
    /// Finite numbers (each entry).
    FiniteEntries,
    /// Numbers from 0 to [`MAX_COORDINATE`](crate::geometry::MAX_COORDINATE) (each entry).
    Extents,
    /// Numbers within ±[`MAX_COORDINATE`](crate::geometry::MAX_COORDINATE) (each entry).
    Coordinates,
}

impl fmt::Display for Allowed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Allowed::Positive => "a finite number > 0",
            Allowed::NonNegative => "a finite number >= 0",
            Allowed::OpenUnit => "0 < value < 1",
            Allowed::UnitLeftOpen => "0 < value <= 1",
            Allowed::Horizon => "an integer from 1 to 50",
            Allowed::PositiveEntries => "finite numbers > 0",
            Allowed::NonNegativeEntries => "finite numbers >= 0",
            Allowed::FiniteEntries => "finite numbers",
            Allowed::Extents => "numbers from 0 to 1e9",
            Allowed::Coordinates => "numbers from -1e9 to 1e9",
        })
    }
}

/// What is wrong with a parameter's value.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum Invalid {
    /// A number outside its range.
    #[error("{value} is out of range; allowed: {allowed}")]
    OutOfRange {
        /// The value.
        value: f64,
        /// The range.
        allowed: Allowed,
    },
    /// A vector with an entry outside its range.
    #[error("{value:?} is out of range; allowed: {allowed}")]
    VectorOutOfRange {
        /// The value.
        value: [f64; 2],
        /// The range of each entry.
        allowed: Allowed,
    },
    /// A matrix with a non-finite entry.
    #[error("entries must be finite numbers")]
    NotFiniteMatrix,
    /// A weight matrix that is not symmetric.
    #[error("must be symmetric")]
    NotSymmetric,
    /// A weight that must be positive definite is not.
    #[error("must be positive definite (smallest eigenvalue {min_eigenvalue:.4})")]
    NotPositiveDefinite {
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// A weight that must be positive semidefinite is not.
    #[error("must be positive semidefinite (smallest eigenvalue {min_eigenvalue:.4})")]
    NotPositiveSemidefinite {
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// `I − L` is not Schur stable: the observer (12) diverges.
    #[error(
        "I − L must be Schur stable for the observer (spectral radius {spectral_radius:.4} >= 1)"
    )]
    ObserverNotSchur {
        /// The spectral radius of `I − L`.
        spectral_radius: f64,
    },
    /// The run would take more control steps than [`MAX_STEPS`](super::MAX_STEPS).
    #[error("{steps:e} control steps of Ts; allowed: at most {max:e}")]
    TooManySteps {
        /// `duration / Ts`.
        steps: f64,
        /// The cap.
        max: f64,
    },
    /// The duration is shorter than one control period.
    #[error("{duration} s is shorter than one control period Ts = {ts} s")]
    ShorterThanTs {
        /// The duration.
        duration: f64,
        /// The period.
        ts: f64,
    },
    /// The workspace has no interior.
    #[error("the workspace needs at least 3 non-collinear vertices (got {vertices})")]
    DegenerateWorkspace {
        /// Its vertices.
        vertices: usize,
    },
    /// The workspace has more vertices than a cell computation should carry.
    #[error("{vertices} vertices; allowed: at most {max}")]
    TooManyVertices {
        /// Its vertices.
        vertices: usize,
        /// The cap, [`MAX_WORKSPACE_VERTICES`](super::MAX_WORKSPACE_VERTICES).
        max: usize,
    },
    /// A chord tolerance finer than the workspace's size allows.
    #[error("{value:e} is finer than this workspace allows; allowed: at least {min:.3e} (1e-6 times its size)")]
    ToleranceTooFine {
        /// The tolerance given.
        value: f64,
        /// The finest allowed.
        min: f64,
    },
    /// A given position lies outside the workspace.
    #[error("[{}, {}] is outside the workspace", point[0], point[1])]
    OutsideWorkspace {
        /// The position.
        point: [f64; 2],
    },
    /// A fault names an agent that does not exist.
    #[error("agent index {agent} does not exist; allowed: 0 to {}", count.saturating_sub(1))]
    NotAnAgent {
        /// The index given.
        agent: usize,
        /// The number of agents.
        count: usize,
    },
    /// A fault's bias exceeds its agent's rectangle, which the guarantees assume it stays in.
    #[error("[{}, {}] exceeds the rectangle R0 = ±[{}, {}] of agent index {agent}; the guarantees assume |r| <= R0", value[0], value[1], bound[0], bound[1])]
    ExceedsRectangle {
        /// The bias (or its bound).
        value: [f64; 2],
        /// The agent.
        agent: usize,
        /// The agent's half-extents.
        bound: [f64; 2],
    },
    /// The quadrotor cannot hover: its hover duty cycle exceeds the motors' range.
    #[error("hover needs duty cycles of {duty:.3} > 1: the motors cannot lift this mass")]
    HoverDutyTooHigh {
        /// `m g / (4 K)`.
        duty: f64,
    },
}

/// Why a scenario cannot be run.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The fleet is empty.
    #[error("a scenario needs at least one agent")]
    NoAgents,
    /// A parameter has a value that is not allowed.
    #[error("{param}: {reason}")]
    Invalid {
        /// The parameter.
        param: Param,
        /// What is wrong with it.
        reason: Invalid,
    },
    /// An agent's tube cannot be designed (the reason is the source).
    #[error("agent index {agent}: its tube cannot be designed")]
    Design {
        /// The first agent with that rectangle.
        agent: usize,
        /// The design's error.
        #[source]
        source: DesignError,
    },
    /// The quadrotor's inner loops cannot be designed (the reason is the source).
    #[error("the quadrotor's inner loops cannot be designed")]
    InnerLoops(#[source] DesignError),
    /// An agent cannot be built (the reason is the source).
    #[error("agent index {agent}: the agent cannot be built")]
    Agent {
        /// The agent.
        agent: usize,
        /// The agent's error.
        #[source]
        source: AgentError,
    },
    /// The fleet cannot fit: the agents' cells are disjoint, each must hold its tube
    /// `S̃ ⊕ S` around its nominal position, and their areas add up to more than the workspace's.
    #[error("{agents} agents cannot fit: their tubes S̃ ⊕ S cover {needed:.1} m², the workspace has {area:.1} m²; use fewer agents, smaller rectangles or a larger workspace")]
    FleetDoesNotFit {
        /// The agents.
        agents: usize,
        /// The sum of their tubes' areas (m²).
        needed: f64,
        /// The workspace's area (m²).
        area: f64,
    },
    /// A plan given to [`Simulation::from_plan`](super::Simulation::from_plan) is not the
    /// scenario's: it plans for another number of agents.
    #[error("the plan is for {planned} agents, the scenario has {agents}")]
    PlanMismatch {
        /// Agents of the scenario.
        agents: usize,
        /// Agents of the plan.
        planned: usize,
    },
    /// No feasible start: `Some(agent)` when that agent's given initial position is not
    /// feasible, `None` when no random start was found for the fleet.
    #[error("{}", infeasible_start(*agent))]
    InfeasibleStart {
        /// The agent to blame, if one is.
        agent: Option<usize>,
    },
}

impl ScenarioError {
    /// The parameter to blame, when one is.
    pub fn param(&self) -> Option<Param> {
        match self {
            ScenarioError::Invalid { param, .. } => Some(*param),
            ScenarioError::InfeasibleStart { agent: Some(agent) } => {
                Some(Param::Initial { agent: *agent })
            }
            _ => None,
        }
    }

    /// A shorthand for [`ScenarioError::Invalid`].
    pub(crate) fn invalid(param: Param, reason: Invalid) -> Self {
        ScenarioError::Invalid { param, reason }
    }
}

fn infeasible_start(agent: Option<usize>) -> String {
    match agent {
        Some(i) => format!("infeasible start for agent index {i}: {INITIAL_HINT}"),
        None => NO_RANDOM_START.to_string(),
    }
}

/// What to do about an infeasible given initial position.
pub const INITIAL_HINT: &str = "its given initial position is not inside its guaranteed cell tightened by the tube (S̃ ⊕ S): move it away from the others and from the workspace boundary";

/// What to do when no random feasible start is found.
pub const NO_RANDOM_START: &str = "no random feasible start found; give initial positions, shrink the rectangles or enlarge the workspace";
