//! The vehicle a scenario flies: model (1) or the quadrotor, one type for every front end (the
//! command line, the sweep, the agent processes, Python), built by the plan
//! ([`FleetPlan::vehicle`](crate::sim::FleetPlan::vehicle)).

use super::{Plant, PointMass, Quadrotor, QuadrotorSample};
use crate::geometry::Vec2;

/// A point mass (model (1)) or a quadrotor (12 states, 1 ms inner loops).
#[derive(Debug, Clone)]
pub enum Vehicle {
    /// The paper's position model (1).
    PointMass(PointMass),
    /// The nonlinear quadrotor (boxed: it carries its gains and its log).
    Quadrotor(Box<Quadrotor>),
}

impl Vehicle {
    /// Inner steps with clamped duty cycles (actuator saturation) so far; 0 for model (1).
    pub fn clamped_steps(&self) -> usize {
        match self {
            Self::PointMass(_) => 0,
            Self::Quadrotor(q) => q.clamped_steps(),
        }
    }

    /// The 1 ms samples logged since the last call ([`Quadrotor::take_samples`]); none for
    /// model (1) or a quadrotor that keeps no log.
    pub fn take_samples(&mut self) -> Vec<QuadrotorSample> {
        match self {
            Self::PointMass(_) => Vec::new(),
            Self::Quadrotor(q) => q.take_samples(),
        }
    }

    /// The quadrotor, if it is one.
    pub fn quadrotor(&self) -> Option<&Quadrotor> {
        match self {
            Self::PointMass(_) => None,
            Self::Quadrotor(q) => Some(q),
        }
    }
}

impl Plant for Vehicle {
    fn position(&self) -> Vec2 {
        match self {
            Self::PointMass(p) => p.position(),
            Self::Quadrotor(q) => q.position(),
        }
    }

    fn advance(&mut self, command: Vec2, dt: f64) {
        match self {
            Self::PointMass(p) => p.advance(command, dt),
            Self::Quadrotor(q) => q.advance(command, dt),
        }
    }

    fn altitude_error(&self) -> Option<f64> {
        match self {
            Self::PointMass(p) => p.altitude_error(),
            Self::Quadrotor(q) => q.altitude_error(),
        }
    }
}
