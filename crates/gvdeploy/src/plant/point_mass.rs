//! The paper's position model (1).

use super::Plant;
use crate::geometry::Vec2;

/// The paper's position model (1): `x(k+1) = x(k) + Ts v(k)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointMass {
    /// The position `x(k)`.
    pub position: Vec2,
}

impl PointMass {
    /// A point mass at `position`.
    pub fn new(position: Vec2) -> Self {
        Self { position }
    }
}

impl Plant for PointMass {
    fn position(&self) -> Vec2 {
        self.position
    }
    fn advance(&mut self, command: Vec2, dt: f64) {
        self.position += command * dt;
    }
}
