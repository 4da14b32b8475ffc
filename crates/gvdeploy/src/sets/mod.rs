//! Invariant sets of the tube: the ε-outer approximation of the minimal robust positively
//! invariant (mRPI) set of Raković, Kerrigan, Kouramas and Mayne.

mod rpi;

pub use rpi::{mrpi, RpiSet, RPI_MAX_ITERATIONS};
