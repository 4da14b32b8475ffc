//! The identifiers of a scenario's parameters, and the ranges they must lie in: what the errors
//! of [`Scenario::plan`](super::Scenario::plan) name.

use std::fmt;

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
    /// The limit on the change of `v̄` per period.
    InputChange,
    /// The communication range.
    CommRange,
    /// The fleet-wide bound on half-diagonals.
    HMax,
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
    /// A fault as a whole (its kind, its data).
    FaultKind {
        /// The fault.
        fault: usize,
    },
    /// An obstacle's vertices.
    Obstacle {
        /// The obstacle.
        obstacle: usize,
    },
    /// What the guarantee is proved against.
    Guarantee,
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
            Param::InputChange => write!(f, "input_change"),
            Param::CommRange => write!(f, "comm_range"),
            Param::HMax => write!(f, "h_max"),
            Param::GainLambda => write!(f, "gain_lambda"),
            Param::GainRho => write!(f, "gain_rho"),
            Param::RpiEpsilon => write!(f, "rpi_epsilon"),
            Param::ChordTolerance => write!(f, "chord_tolerance"),
            Param::HalfExtent { agent } => write!(f, "agents[{agent}].half_extent"),
            Param::Initial { agent } => write!(f, "agents[{agent}].initial"),
            Param::Obstacle { obstacle } => write!(f, "obstacles[{obstacle}].vertices"),
            Param::FaultAgent { fault } => write!(f, "faults[{fault}].agent"),
            Param::FaultStart { fault } => write!(f, "faults[{fault}].start"),
            Param::FaultBias { fault } => write!(f, "faults[{fault}].bias"),
            Param::FaultRate { fault } => write!(f, "faults[{fault}].rate"),
            Param::FaultLimit { fault } => write!(f, "faults[{fault}].limit"),
            Param::FaultNoise { fault } => write!(f, "faults[{fault}].half_extent"),
            Param::FaultKind { fault } => write!(f, "faults[{fault}].kind"),
            Param::Guarantee => write!(f, "guarantee"),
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
