//! Invariant sets of the tube: the ε-outer approximation of the minimal robust positively
//! invariant (mRPI) set of Raković, Kerrigan, Kouramas and Mayne.
//!
//! ```
//! use gvdeploy::geometry::{ConvexPolygon, Vec2};
//! use gvdeploy::sets::mrpi;
//! use nalgebra::Matrix2;
//!
//! let w = ConvexPolygon::centered_box(Vec2::zeros(), Vec2::new(0.4, 0.4)).unwrap();
//! let rpi = mrpi(&(Matrix2::identity() * 0.0636), &w, 1e-6).unwrap();
//! let (_, hi) = rpi.set.bounding_box().unwrap();
//! assert!((hi.x - 0.4 / (1.0 - 0.0636)).abs() < 1e-5);
//! ```

mod rpi;

pub use rpi::{mrpi, RpiError, RpiSet, RPI_MAX_ITERATIONS};
