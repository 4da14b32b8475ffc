//! What the fleet campaigns share: a plant that is either vehicle, so that one campaign serves
//! both, and the number of scenarios (`GVDEPLOY_CAMPAIGN`).

use gvdeploy::geometry::Vec2;
use gvdeploy::plant::{Plant, PointMass, Quadrotor};

/// `GVDEPLOY_CAMPAIGN`, else `default`.
pub fn cases(default: usize) -> usize {
    std::env::var("GVDEPLOY_CAMPAIGN")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Either plant.
pub enum Vehicle {
    Quadrotor(Box<Quadrotor>),
    PointMass(PointMass),
}

impl Plant for Vehicle {
    fn position(&self) -> Vec2 {
        match self {
            Vehicle::Quadrotor(q) => q.position(),
            Vehicle::PointMass(p) => p.position(),
        }
    }
    fn advance(&mut self, command: Vec2, dt: f64) {
        match self {
            Vehicle::Quadrotor(q) => q.advance(command, dt),
            Vehicle::PointMass(p) => p.advance(command, dt),
        }
    }
    fn altitude_error(&self) -> Option<f64> {
        match self {
            Vehicle::Quadrotor(q) => q.altitude_error(),
            Vehicle::PointMass(p) => p.altitude_error(),
        }
    }
}
