//! The plants the agents drive: the paper's position model (1) and the quadrotor. A plant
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
//! assert!(q.altitude_error().unwrap() < 0.01);
//! ```

mod cascade;
mod point_mass;
mod quadrotor;
mod vehicle;

pub use cascade::{
    analyse_cascade, certify_quadrotor, residual_bounds, CascadeReport, CertificateFailure,
    CertificateInput, Envelope, QuadrotorCertificate, Residuals, MAX_INNER_STEPS, MAX_TILT,
};
pub use cascade::{worst_case_errors, worst_case_errors_point_mass};
pub use point_mass::PointMass;
pub use quadrotor::{
    zero_order_hold, InnerLoopGains, Inputs, Quadrotor, QuadrotorParams, QuadrotorSample, State,
};
pub use vehicle::Vehicle;

use crate::geometry::Vec2;

/// A vehicle driven by velocity commands held over a control period. The simulation is generic
/// over it, so a plant's own data (a quadrotor's log, its saturation count) stay on its type.
/// `Send + Sync`: the simulation steps the agents, which read their plants, in parallel.
pub trait Plant: Send + Sync {
    /// The real x-y position.
    fn position(&self) -> Vec2;
    /// Applies `command` (a velocity reference, m/s) held for `dt` seconds.
    fn advance(&mut self, command: Vec2, dt: f64);
    /// How far a flying plant is from the altitude it holds (m), for the safety monitor; `None`
    /// for plants that move in the plane only.
    fn altitude_error(&self) -> Option<f64> {
        None
    }
}
