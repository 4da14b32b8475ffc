//! Tube design (Section III): everything an agent needs before it can run its tube MPC, computed
//! from its model and its measurement rectangle, never typed in by hand.

#[cfg(feature = "lmi")]
mod gain;
#[cfg(feature = "lmi")]
mod tube;

#[cfg(feature = "lmi")]
pub use gain::{tube_gain, GainProblem, TubeGain};
#[cfg(feature = "lmi")]
pub use tube::{DesignParams, TightenedSets, TubeDesign};
