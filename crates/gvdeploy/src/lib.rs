//! # gvdeploy
//!
//! Guaranteed Voronoi-based deployment of multi-agent systems under uncertain measurements, after
//!
//! > Thomas Chevet, Cristina Stoica Maniu, Cristina Vlad and Youmin Zhang, *Guaranteed
//! > Voronoi-based Deployment for Multi-Agent Systems under Uncertain Measurements*, European
//! > Control Conference (ECC), 2019.
//!
//! Equation numbers `(n)` in the documentation are the paper's. The crate is layered the way the
//! paper is, and data flows one way, from the top of this list to the bottom:
//!
//! * [`geometry`] — convex polygon algebra in the plane (clipping, Minkowski sum, Pontryagin
//!   difference, support functions);
//! * [`voronoi`] — guaranteed Voronoi (GV) cells of uncertain rectangles, (6)–(10), and their
//!   safe inner polygonal approximations;
//! * [`chebyshev`] — the Chebyshev centre of a cell, LP (20);
//! * [`riccati`] — the discrete Riccati equation and LQR;
//! * [`sets`] — the ε-approximation of the minimal robust positively invariant set;
//! * [`design`] — the tube: gain `K` from LMIs (Clarabel), `P`, `S̃`, `S`, tightened sets (21);
//! * [`qp`] — the dense Goldfarb–Idnani QP solver, and Clarabel as the reference;
//! * [`mpc`] — the nominal MPC (19) of one agent;
//! * [`agent`] — one decentralised agent: cell, centre, MPC, control law (11), observer (12);
//! * [`plant`] — the point-mass model (1) and the nonlinear quadrotor with its inner loops;
//! * [`protocol`] — what an agent does with what it heard under message loss: acknowledgements,
//!   growth of stale rectangles, hold, reach and brake, and the in-process lossy links;
//! * [`sim`] — scenarios and their validation, fleets of agents, plants, sensors with faults, and
//!   the safety monitor;
//!
//! and beneath them all [`rng`], the seeded generator of every random draw.
//!
//! The library does no I/O. Every fallible operation returns the typed error of its layer
//! ([`geometry::GeometryError`], [`design::DesignError`], [`qp::QpError`], [`mpc::MpcError`],
//! [`agent::AgentError`], [`sim::ScenarioError`]), each of which converts into [`Error`].
//! The feature `clarabel` (on by default) brings the LMI tube design, the agents and the
//! simulation, and Clarabel as the reference QP solver.
//!
//! ```
//! use gvdeploy::geometry::{ConvexPolygon, Vec2};
//! use gvdeploy::voronoi::{guaranteed_cells, CellApproximation, UncertainRect};
//!
//! let w = ConvexPolygon::rectangle(Vec2::new(-5.0, -5.0), Vec2::new(5.0, 5.0)).unwrap();
//! let agents = [
//!     UncertainRect::new(Vec2::new(-2.0, 0.0), Vec2::new(0.2, 0.2)).unwrap(),
//!     UncertainRect::new(Vec2::new(2.0, 0.0), Vec2::new(0.2, 0.2)).unwrap(),
//! ];
//! let cells = guaranteed_cells(&w, &agents, CellApproximation::PaperChords);
//! assert!(cells[0].contains(Vec2::new(-2.0, 0.0)));
//! assert!(!cells[0].contains(Vec2::new(0.0, 0.0))); // the corridor belongs to nobody
//! ```

#![warn(missing_docs)]

#[cfg(feature = "clarabel")]
pub mod agent;
#[cfg(feature = "clarabel")]
mod blas;
pub mod chebyshev;
pub mod density;
pub mod design;
pub mod error;
pub mod geometry;
#[cfg(feature = "clarabel")]
pub mod mpc;
pub mod plant;
#[cfg(feature = "clarabel")]
pub mod protocol;
pub mod qp;
pub mod riccati;
pub mod rng;
pub mod sets;
#[cfg(feature = "clarabel")]
pub mod sim;
pub mod voronoi;

// Links the system OpenBLAS/LAPACK that Clarabel's semidefinite cones call.
#[cfg(feature = "clarabel")]
extern crate openblas_src;

pub use error::Error;

/// Serialize and Deserialize an enum with `name()` and `from_name()` as its name (feature
/// `serde`); `allowed` lists the names for the error of an unknown one.
#[cfg(feature = "serde")]
#[macro_export]
#[doc(hidden)]
macro_rules! serde_by_name {
    ($t:ty, $allowed:literal) => {
        impl serde::Serialize for $t {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }
        impl<'de> serde::Deserialize<'de> for $t {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let name = <std::borrow::Cow<'de, str> as serde::Deserialize>::deserialize(d)?;
                <$t>::from_name(&name).ok_or_else(|| {
                    serde::de::Error::custom(format!("{name:?}; allowed: {}", $allowed))
                })
            }
        }
    };
}

/// The README's Rust examples, compiled and run as doctests so they stay true.
#[cfg(all(doctest, feature = "clarabel"))]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
