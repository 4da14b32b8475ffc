//! Errors of the simulation layer: what [`Scenario::plan`](super::Scenario::plan) finds,
//! as data. Agent indices are 0-based; each parameter is named by a [`Param`], so a front end can
//! point at the place in its own file format. An error that wraps another layer's keeps it as
//! its `source()` and says only its own part, so a chain of causes prints each once.

use super::param::{Allowed, Param};
use crate::agent::AgentError;
use crate::design::DesignError;
use thiserror::Error;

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
    #[error("{duration} s of Ts = {ts} s is {steps:e} control steps; allowed: at most {max:e} (a longer Ts or a shorter duration)")]
    TooManySteps {
        /// The duration (s).
        duration: f64,
        /// The control period (s).
        ts: f64,
        /// `duration / Ts`.
        steps: f64,
        /// The cap.
        max: f64,
    },
    /// A quadrotor's position period holds more inner steps than the cascade analysis takes.
    #[error("Ts / inner_dt = {steps} inner steps per period; allowed: at most {max} (Ts up to 2 s with 1 ms inner loops)")]
    InnerStepsPerPeriod {
        /// `Ts / inner_dt`.
        steps: f64,
        /// [`MAX_INNER_STEPS`](crate::plant::MAX_INNER_STEPS).
        max: usize,
    },
    /// A limit on the change of `v̄` that lets one change saturate a quadrotor's motors.
    #[error("{value} m/s per period lets one change of the velocity reference saturate the motors; allowed: at most {max:.4} m/s (or leave it out for that)")]
    InputChangeTooLarge {
        /// The limit given.
        value: f64,
        /// [`CascadeReport::input_change_limit`](crate::plant::CascadeReport::input_change_limit).
        max: f64,
    },
    /// A declared bound on half-diagonals below an agent's.
    #[error("{value} is below agent index {agent}'s half-diagonal {largest:.6}; allowed: at least the largest half-diagonal (or leave it out for that)")]
    BelowHalfDiagonal {
        /// The bound given.
        value: f64,
        /// The agent with the largest half-diagonal.
        agent: usize,
        /// Its half-diagonal.
        largest: f64,
    },
    /// A communication range too short to leave a disc around an agent's rectangle.
    #[error("{value} m leaves no room around the rectangles; allowed: more than {min:.6} m (the largest half-diagonal plus h_max)")]
    RangeTooShort {
        /// The range given.
        value: f64,
        /// `max ‖h_i‖ + h_max`.
        min: f64,
    },
    /// A communication range whose disc around a nominal cannot hold the agent's tube.
    #[error("{value} m keeps agent index {agent}'s cell in a disc too small for its tube (radius {tube:.4} m); allowed: more than {min:.4} m (twice the tube's radius plus the agent's half-diagonal plus h_max)")]
    RangeTooShortForTube {
        /// The range given.
        value: f64,
        /// The shortest range that holds the tube.
        min: f64,
        /// The agent.
        agent: usize,
        /// The tube's radius about the nominal (m).
        tube: f64,
    },
    /// An obstacle not inside the workspace.
    #[error("the obstacle is not inside the workspace; allowed: a convex polygon within it")]
    ObstacleOutsideWorkspace,
    /// An obstacle without area, or the obstacles' vertices too many.
    #[error("{0}")]
    Obstacles(crate::voronoi::ObstacleError),
    /// A given initial position whose tube could meet an obstacle.
    #[error("its tube about a first measurement in its rectangle could meet obstacle {obstacle}; allowed: a position farther from it")]
    InitialNearObstacle {
        /// The obstacle (1-based, as the file counts).
        obstacle: usize,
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
    /// An agent's faults, each within its rectangle, add up to more than it.
    #[error("agent index {agent}'s faults add up to ±[{}, {}], beyond its rectangle R0 = ±[{}, {}]; allowed: concurrent faults whose sum lies in R0 (or beyond_rectangle = true)", value[0], value[1], bound[0], bound[1])]
    StackedFaultsExceedRectangle {
        /// The sum of the faults' bounds per axis.
        value: [f64; 2],
        /// The agent.
        agent: usize,
        /// Its rectangle's half-extents.
        bound: [f64; 2],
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
    /// An agent's quadrotor cascade is unstable or can saturate a motor.
    #[error("agent index {agent}: {problem}")]
    Cascade {
        /// The agent.
        agent: usize,
        /// What is wrong.
        problem: CascadeProblem,
    },
    /// An agent's quadrotor cannot be certified for every error in its rectangle, and the
    /// scenario asks for that ([`Guarantee::Rectangle`](super::Guarantee::Rectangle)).
    #[error("agent index {agent}: {problem}")]
    NotCertified {
        /// The first agent with that design.
        agent: usize,
        /// What failed, for which data, and what passes.
        problem: Box<NotCertified>,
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
    #[error("{agents} agents cannot fit: their tubes cover {needed:.1} m², the workspace has {area:.1} m²; use fewer agents, smaller rectangles or a larger workspace")]
    FleetDoesNotFit {
        /// The agents.
        agents: usize,
        /// The sum of their tubes' areas (m²).
        needed: f64,
        /// The workspace's area (m²).
        area: f64,
    },
    /// The fleet cannot fit among the obstacles: its tubes cover more than the free area.
    #[error("{agents} agents cannot fit among the obstacles: their tubes cover {needed:.1} m², the free area (the workspace minus the obstacles) has {free:.1} m²; use fewer agents, smaller rectangles or fewer obstacles")]
    FleetDoesNotFitAmongObstacles {
        /// The agents.
        agents: usize,
        /// The sum of their tubes' areas (m²).
        needed: f64,
        /// The workspace's area minus the obstacles' union's (m²).
        free: f64,
    },
    /// A plan handed ([`Scenario::with_plan`](super::Scenario::with_plan)) that is not this
    /// scenario's: another fleet size, or agent `agent`'s design or certificate for another
    /// rectangle, workspace, controller or plant.
    #[error("the plan handed is not this scenario's (agent {}'s part differs); plan the scenario again", agent + 1)]
    HandedPlan {
        /// The first agent (0-based) whose part differs.
        agent: usize,
    },
    /// An agent asked of a plan ([`FleetPlan::agent`](super::FleetPlan::agent)) that it does
    /// not have.
    #[error("the plan is for {planned} agents, agent index {agents} was asked")]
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

    /// A run of `duration` at the period `ts` past [`MAX_STEPS`](super::MAX_STEPS): blamed on
    /// `Ts` when it is under the quadrotor's 1 ms inner loop (the slip is then the period's),
    /// else on the duration.
    pub(crate) fn too_many_steps(duration: f64, ts: f64) -> Self {
        let reason = Invalid::TooManySteps {
            duration,
            ts,
            steps: duration / ts,
            max: super::MAX_STEPS as f64,
        };
        let param = if ts < 1e-3 {
            Param::Ts
        } else {
            Param::Duration
        };
        Self::invalid(param, reason)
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

/// A quadrotor loop that its certificate refuses: the failure, the data it was computed for,
/// and a tuning that passes where the search finds one.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("the quadrotor is not certified for every error in its rectangle ±[{}, {}] m with L = diag({}, {}), K = diag({:.4}, {:.4}), input_change = {} m/s, Ts = {} s: {failure}; {}; or say [controller] guarantee = \"declared\"", half_extent[0], half_extent[1], l[0], l[1], k[0], k[1], input_change, ts, passing_hint(passing))]
pub struct NotCertified {
    /// Why.
    pub failure: crate::plant::CertificateFailure,
    /// The rectangle's half-extents.
    pub half_extent: [f64; 2],
    /// `L`'s diagonal.
    pub l: [f64; 2],
    /// `K`'s diagonal.
    pub k: [f64; 2],
    /// The bound on the change of `v̄` per period (m/s).
    pub input_change: f64,
    /// `Ts` (s).
    pub ts: f64,
    /// A passing `(l, gain_lambda, input_change, certified deviation)`, if the search found one.
    pub passing: Option<[f64; 4]>,
}

fn passing_hint(p: &Option<[f64; 4]>) -> String {
    match p {
        Some([l, lambda, delta, dev]) => format!(
            "controller.L = [[{l}, 0.0], [0.0, {l}]], gain_lambda = {lambda}, input_change = {delta} pass (certified within ±{dev:.3} m)"
        ),
        None => "no L = l I (l = 0.5, 0.3) with gain_lambda = 0.99 and input_change down to 0.02 passes".into(),
    }
}

/// What is wrong with an agent's quadrotor cascade.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum CascadeProblem {
    /// The sampled loop is not Schur stable: the flight diverges.
    #[error("the quadrotor cascade (tube law (11), observer (12), 1 ms inner loops, sampled at Ts) is unstable: spectral radius {spectral_radius:.4} >= 1{}", passing(*passing_l))]
    Unstable {
        /// Its spectral radius.
        spectral_radius: f64,
        /// An `l` with `L = l I` that passes, if one does.
        passing_l: Option<f64>,
    },
    /// The loop settles too slowly to bound its response (spectral radius too close to 1).
    #[error("the quadrotor cascade settles too slowly to be bounded: spectral radius {spectral_radius:.6}{}", passing(*passing_l))]
    TooSlow {
        /// Its spectral radius.
        spectral_radius: f64,
        /// An `l` with `L = l I` that passes, if one does.
        passing_l: Option<f64>,
    },
    /// The declared measurement errors can drive a motor out of its range.
    #[error("the quadrotor cascade can saturate a motor: the declared faults can move a duty cycle by {duty:.3}, the room around hover is {headroom:.3}{}", passing(*passing_l))]
    Saturates {
        /// The bound on the duty-cycle deviation.
        duty: f64,
        /// `min(U_eq, 1 − U_eq)`.
        headroom: f64,
        /// An `l` with `L = l I` that passes, if one does.
        passing_l: Option<f64>,
    },
    /// The real position can lag behind the nominal, as its nominal speeds up to the objective's
    /// rate, beyond the tube `S̃ ⊕ S` that the cell constraint (19) keeps clear.
    #[error("the quadrotor can lag its nominal position by up to ±[{:.3}, {:.3}] m speeding up to objective_rate, beyond its tube S̃ ⊕ S ±[{:.3}, {:.3}] m; {}", lag[0], lag[1], tube[0], tube[1], rate_hint(*passing_rate))]
    Lags {
        /// The bound on `|x − x̄|` per axis.
        lag: [f64; 2],
        /// The half-widths of the box inside `S̃ ⊕ S` (per axis).
        tube: [f64; 2],
        /// The largest objective rate that passes, if one does.
        passing_rate: Option<f64>,
    },
}

fn rate_hint(rate: Option<f64>) -> String {
    match rate {
        Some(r) => format!("objective_rate = {r:.3} passes"),
        None => {
            "no objective rate passes: widen the agent's rectangle or declare smaller faults".into()
        }
    }
}

fn passing(l: Option<f64>) -> String {
    match l {
        Some(l) => format!("; L = {l} I passes (controller.L = [[{l}, 0.0], [0.0, {l}]])"),
        None => "; no L = l I with l from 0.9 to 0.1 passes: raise gain_lambda, or change Ts or the rectangle".into(),
    }
}

impl From<crate::voronoi::ToleranceError> for Invalid {
    fn from(e: crate::voronoi::ToleranceError) -> Self {
        use crate::voronoi::ToleranceError as E;
        match e {
            E::TooFine { value, min } => Invalid::ToleranceTooFine { value, min },
            E::NotPositive { value } => Invalid::OutOfRange {
                value,
                allowed: super::param::Allowed::Positive,
            },
        }
    }
}
