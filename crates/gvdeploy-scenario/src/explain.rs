//! The library's typed errors as the command line shows them: one line naming the file, the key
//! and its line, what is wrong and what is allowed, with agents counted from 1.

use super::keys::KeyLines;
use crate::error::Refusal;
use gvdeploy::design::{DesignError, DesignParam, RpiError, TightenedSet};
use gvdeploy::geometry::GeometryError;
use gvdeploy::sim::{CascadeProblem, Invalid, Param, ScenarioError, INITIAL_HINT};

/// The keys whose values together make the cascade's loop gain: a refusal of the loop is said
/// on the first the file writes (the one the user changed), the message naming what passes.
const TUNING: &[&str] = &[
    "controller.L",
    "controller.gain_rho",
    "controller.gain_lambda",
    "controller.input_change",
    "controller.Ts",
];

/// A scenario error as one line.
pub fn scenario(e: &ScenarioError, keys: &KeyLines, agents: usize) -> Refusal {
    let name = keys.name();
    match e {
        ScenarioError::Invalid { param, reason } => {
            let key = match *param {
                // a trace's errors are in `errors` or in its `file`, whichever the fault has
                Param::FaultKind { fault } => {
                    let leaf = |l: &str| format!("faults[{}].{l}", fault + 1);
                    keys.written_or(&[&leaf("errors"), &leaf("file")], &leaf("kind"))
                }
                p => keys.key_of(p),
            };
            keys.err(&key, invalid(reason))
        }
        ScenarioError::Design { agent, source } => {
            let what = format!("agent {}: {source}", agent + 1);
            match source {
                // rho is what to change, whether the file sets it or not
                DesignError::LmiInfeasible { .. } => keys.err("controller.gain_rho", what),
                // the input set: the gain (rho) against v_max; the workspace: the rectangle
                DesignError::EmptyTightenedSet {
                    set: TightenedSet::Input,
                    ..
                } => keys.err("controller.gain_rho", what),
                DesignError::EmptyTightenedSet {
                    set: TightenedSet::Workspace,
                    ..
                } => keys.err(&keys.key_of(Param::HalfExtent { agent: *agent }), what),
                // no rho works: on the key of the data the user wrote (the rectangle first, the
                // root), the message saying what to change; on rho only when it alone was written
                DesignError::DisturbanceBeyondInput { .. } => {
                    let rectangle = keys.key_of(Param::HalfExtent { agent: *agent });
                    let written = [
                        rectangle.as_str(),
                        "controller.v_max",
                        "controller.Ts",
                        "controller.L",
                        "controller.gain_rho",
                    ];
                    keys.err(&keys.written_or(&written, &rectangle), what)
                }
                DesignError::OutOfRange { param, .. } => {
                    keys.err(&keys.key_of(design_param(*param, *agent)), what)
                }
                // the messages say to move rho and lambda, or to loosen epsilon
                DesignError::SolverStopped { .. } => keys.err("controller.gain_rho", what),
                DesignError::Rpi(RpiError::IterationCap { .. } | RpiError::EpsilonOutOfRange { .. }) => {
                    keys.err("controller.rpi_epsilon", what)
                }
                DesignError::Rpi(RpiError::NotSchur { .. }) => keys.err("controller.L", what),
                _ => Refusal::msg(format!("{name}: {what}")),
            }
        }
        ScenarioError::NoAgents => keys.err("fleet.count", "a scenario needs at least one agent; allowed: 1 or more"),
        ScenarioError::InfeasibleStart { agent: Some(i) } => keys.err(
            &format!("agents[{}].initial", i + 1),
            format!("infeasible start for agent {}: {INITIAL_HINT}", i + 1),
        ),
        ScenarioError::InfeasibleStart { agent: None } => keys.err(
            "fleet.count",
            format!("no random feasible start found for {agents} agents; give initial positions, shrink the rectangles or enlarge the workspace"),
        ),
        ScenarioError::FleetDoesNotFit { .. } => keys.err("fleet.count", e),
        ScenarioError::Cascade { agent, problem } => {
            let key = match problem {
                CascadeProblem::Lags { .. } => "controller.objective_rate".to_string(),
                _ => keys.written_or(TUNING, "controller.L"),
            };
            keys.err(&key, format!("agent {}: {problem}", agent + 1))
        }
        ScenarioError::NotCertified { agent, problem } => keys.err(
            &keys.written_or(TUNING, "controller.guarantee"),
            format!("agent {}: {problem}", agent + 1),
        ),
        ScenarioError::Agent { agent, source } => {
            Refusal::msg(format!("{name}: agent {}: {source}", agent + 1))
        }
        ScenarioError::InnerLoops(source) => keys.err(
            "plant.quadrotor",
            format!("the inner loops cannot be designed: {source}"),
        ),
        other => Refusal::msg(format!("{name}: {other}")),
    }
}

/// The scenario parameter of a design parameter.
fn design_param(p: DesignParam, agent: usize) -> Param {
    match p {
        DesignParam::Ts => Param::Ts,
        DesignParam::VMax => Param::VMax,
        DesignParam::HalfExtent => Param::HalfExtent { agent },
        DesignParam::GainLambda => Param::GainLambda,
        DesignParam::GainRho => Param::GainRho,
        DesignParam::RpiEpsilon => Param::RpiEpsilon,
        _ => Param::Workspace,
    }
}

/// What is wrong with a value, agents counted from 1.
fn invalid(reason: &Invalid) -> String {
    match *reason {
        Invalid::NotAnAgent { agent, count } => {
            format!("{} is not an agent; allowed: 1 to {count}", agent + 1)
        }
        Invalid::ExceedsRectangle {
            value,
            agent,
            bound,
        } => format!(
            "[{}, {}] exceeds agent {}'s rectangle R0 = ±[{}, {}]; the guarantees assume |r| <= R0",
            value[0],
            value[1],
            agent + 1,
            bound[0],
            bound[1]
        ),
        Invalid::RangeTooShortForTube {
            value,
            min,
            agent,
            tube,
        } => format!(
            "{value} m keeps agent {}'s cell in a disc too small for its tube (radius {tube:.4} m); allowed: more than {min:.4} m (twice the tube's radius plus the agent's half-diagonal plus h_max)",
            agent + 1
        ),
        Invalid::StackedFaultsExceedRectangle {
            value,
            agent,
            bound,
        } => format!(
            "agent {}'s faults add up to ±[{}, {}], beyond its rectangle R0 = ±[{}, {}]; allowed: concurrent faults whose sum lies in R0 (or beyond_rectangle = true on one of them)",
            agent + 1,
            value[0],
            value[1],
            bound[0],
            bound[1]
        ),
        ref other => other.to_string(),
    }
}

/// A workspace's geometry error, vertices counted from 1.
pub fn geometry(e: &GeometryError) -> String {
    match e {
        GeometryError::NonConvex { index } => format!(
            "the workspace is not convex: vertex {} lies inside the hull of the others; give the vertices of a convex polygon",
            index + 1
        ),
        GeometryError::DegeneratePolygon { vertices } => format!(
            "the workspace is degenerate: it needs at least 3 non-collinear vertices (got {vertices} distinct)"
        ),
        GeometryError::NotFinite { value } => {
            format!("the workspace's vertices must be finite numbers, got {value}")
        }
        other => format!("the workspace: {other}"),
    }
}
