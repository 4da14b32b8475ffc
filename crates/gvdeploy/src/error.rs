//! The library's errors: one enum per layer, each `#[non_exhaustive]` and carrying numbers and
//! identifiers, and [`Error`], which holds any of them for callers that use several layers.

#[cfg(feature = "clarabel")]
pub use crate::agent::AgentError;
pub use crate::design::DesignError;
pub use crate::geometry::GeometryError;
#[cfg(feature = "clarabel")]
pub use crate::mpc::MpcError;
pub use crate::qp::QpError;
#[cfg(feature = "clarabel")]
pub use crate::sim::ScenarioError;

/// Any error of the library, by layer.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// From the geometry layer.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// From the design layer (Riccati, invariant sets, LMIs, tightened sets).
    #[error(transparent)]
    Design(#[from] DesignError),
    /// From the QP layer.
    #[error(transparent)]
    Qp(#[from] QpError),
    /// From building an MPC.
    #[cfg(feature = "clarabel")]
    #[error(transparent)]
    Mpc(#[from] MpcError),
    /// From building an agent.
    #[cfg(feature = "clarabel")]
    #[error(transparent)]
    Agent(#[from] AgentError),
    /// From validating a scenario.
    #[cfg(feature = "clarabel")]
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
}
