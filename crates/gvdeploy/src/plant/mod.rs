//! The plants the agents drive: the paper's position model (1) and, later, quadrotors. A plant
//! takes the velocity command of its agent, held for one control period, and exposes its real
//! position only to the sensor and the safety monitor, never to the agent.
//!
//! ```
//! use gvdeploy::geometry::Vec2;
//! use gvdeploy::plant::{Plant, PointMass, Quadrotor, QuadrotorParams};
//!
//! let mut p = PointMass::new(Vec2::zeros());
//! p.advance(Vec2::new(1.0, 0.0), 0.2);
//! assert_eq!(p.position(), Vec2::new(0.2, 0.0));
//!
//! let mut q = Quadrotor::new(QuadrotorParams::default(), Vec2::zeros()).unwrap();
//! q.advance(Vec2::new(0.5, 0.0), 0.2); // 200 inner steps of 1 ms
//! assert!(q.position().x > 0.0);
//! ```

mod point_mass;
mod quadrotor;

pub use point_mass::PointMass;
pub use quadrotor::{
    zero_order_hold, InnerLoopGains, Inputs, Quadrotor, QuadrotorParams, QuadrotorSample, State,
};

use crate::geometry::Vec2;

/// A vehicle driven by velocity commands held over a control period.
pub trait Plant: Send {
    /// The real x-y position.
    fn position(&self) -> Vec2;
    /// Applies `command` (a velocity reference, m/s) held for `dt` seconds.
    fn advance(&mut self, command: Vec2, dt: f64);
    /// Inputs clamped so far (actuator saturation), for plants that have any.
    fn clamped_steps(&self) -> usize {
        0
    }
    /// The altitude, for plants that fly.
    fn altitude(&self) -> Option<f64> {
        None
    }
    /// The quadrotor behind this plant, if it is one (for its full-state log).
    fn as_quadrotor(&self) -> Option<&Quadrotor> {
        None
    }
}
