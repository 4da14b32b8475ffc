//! Tube design (Section III): everything an agent needs before it can run its tube MPC, computed
//! from its model and its measurement rectangle, never typed in by hand.
//!
//! ```
//! use gvdeploy::design::TubeDesign;
//!
//! let d = TubeDesign::paper().unwrap();
//! assert!((d.k()[(0, 0)] + 4.6818).abs() < 1e-3); // K from the LMIs
//! assert!((d.p()[(0, 0)] - 21.5831).abs() < 1e-4); // P from the Riccati equation
//! let (_, hi) = d.s_sum().bounding_box().unwrap();
//! assert!((hi.x - 0.6272).abs() < 1e-4);          // S̃ ⊕ S
//! ```

mod error;
#[cfg(feature = "clarabel")]
mod gain;
#[cfg(feature = "clarabel")]
mod params;
#[cfg(feature = "clarabel")]
mod tube;

pub use crate::riccati::{RiccatiError, RiccatiFailure, ShapeMismatch};
pub use crate::sets::RpiError;
pub use error::{DesignError, DesignParam, TightenedSet};
#[cfg(feature = "clarabel")]
pub use gain::{tube_gain, GainProblem, TubeGain};
#[cfg(feature = "clarabel")]
pub use params::{DesignParams, TubeSettings};
#[cfg(feature = "clarabel")]
pub use tube::{SetsScratch, TightenedSets, TubeDesign};
