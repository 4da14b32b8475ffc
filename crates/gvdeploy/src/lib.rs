//! # gvdeploy
//!
//! Guaranteed Voronoi-based deployment of multi-agent systems under uncertain measurements,
//! after Chevet, Stoica Maniu, Vlad and Zhang. The crate is layered the way the paper is:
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
//! * [`sim`] — fleets of agents, plants, sensors with faults, and the safety monitor.
//!
//! The library does no I/O. Every fallible operation returns a typed [`Error`].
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

#[cfg(feature = "clarabel")]
pub mod agent;
pub mod chebyshev;
pub mod design;
pub mod error;
pub mod geometry;
#[cfg(feature = "clarabel")]
pub mod mpc;
pub mod plant;
pub mod qp;
pub mod riccati;
pub mod sets;
#[cfg(feature = "clarabel")]
pub mod sim;
pub mod voronoi;

// Links the system OpenBLAS/LAPACK that Clarabel's semidefinite cones call.
#[cfg(feature = "clarabel")]
extern crate openblas_src;

pub use error::Error;
