//! Importance densities `φ(q, t)` over the workspace (Cortés, Martínez, Karataş, Bullo 2004) and
//! their integrals over convex polygons: the mass, the first moment and the second moment about
//! a point, from which a cell's φ-weighted centroid and the locational cost
//! `H = Σ_i ∫_{V_i} ‖q − x_i‖² φ(q) dq` follow.
//!
//! A density is a raster (constant over each cell of a grid, its integrals exact cell by cell:
//! [`Raster`]) or a constant floor plus Gaussian features (each a weighted normal pdf, so that its
//! weight is its mass, its mean moving at a constant velocity). The floor's integrals are exact
//! (the polygon's moments in closed form); each feature's are computed in its whitened frame
//! `z = L⁻¹(q − μ)` (`Σ = L Lᵀ`), where it is the standard normal, by the divergence theorem:
//! one-dimensional integrals along the polygon's edges by Gauss–Legendre rules on pieces cut for
//! the accuracy needed (`edges`); a feature's share below [`RELATIVE_TOLERANCE`] of (a lower
//! bound of) the polygon's mass is dropped, and a small share integrated only to its part of
//! that tolerance. Against exact rectangle integrals (products of `erf`, the tests): within
//! 1e-14 of a lone feature's weight, within 1e-9 of its own share of a rectangle 2–8 deviations
//! away (but for the part beyond [`CUTOFF`], below 1e-17 of the weight), and within 1e-11 of the
//! mass of a rectangle under a mixture of near and far features over a floor.

mod edges;
mod moments;
mod raster;

pub use moments::{Moments, RELATIVE_TOLERANCE};
pub use raster::{Raster, RasterError};

use crate::geometry::{ConvexPolygon, Vec2};
use nalgebra::Matrix2;

/// How closely a centroid is integrated, relative to its cell's mass: it moves by at most this
/// times the cell's size, nanometres for any cell a fleet flies (the coverage cost keeps
/// [`RELATIVE_TOLERANCE`]).
pub const CENTROID_TOLERANCE: f64 = 1e-9;

/// How far (in standard deviations) a feature's integrals reach.
pub const CUTOFF: f64 = 9.0;

/// One Gaussian feature: `weight · N(q; mean + velocity·t, covariance)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Gaussian {
    /// Its mean at `t = 0` (m).
    pub mean: Vec2,
    /// Its covariance (m²), symmetric positive definite.
    pub covariance: Matrix2<f64>,
    /// Its mass (the pdf's integral over the plane times this).
    pub weight: f64,
    /// The mean's velocity (m/s): a feature that moves.
    pub velocity: Vec2,
}

/// What is wrong with a density.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DensityError {
    /// The floor is negative or not finite.
    #[error("density floor {0} must be finite and ≥ 0")]
    Floor(f64),
    #[error("gaussian {index}: weight {weight} must be finite and > 0")]
    /// A feature's weight is not positive.
    Weight {
        /// The feature (from 0).
        index: usize,
        /// Its weight.
        weight: f64,
    },
    #[error("gaussian {index}: the covariance must be symmetric positive definite (sigma > 0)")]
    /// A feature's covariance is not symmetric positive definite.
    Covariance {
        /// The feature (from 0).
        index: usize,
    },
    #[error("gaussian {index}: mean and velocity must be finite")]
    /// A feature's mean or velocity is not finite.
    NotFinite {
        /// The feature (from 0).
        index: usize,
    },
    /// A raster's own refusal.
    #[error("{0}")]
    Raster(#[from] RasterError),
    /// Neither a floor nor a feature.
    #[error("the density is zero everywhere: give a floor > 0 or a gaussian")]
    Zero,
}

/// An importance density: `floor + Σ_k gaussians[k]`, in mass per m².
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Density {
    /// `φ = 1`: every point counts the same (the paper's objective, a uniform area).
    #[default]
    Uniform,
    /// A constant floor plus Gaussian features.
    Gaussians {
        /// The constant added everywhere (mass per m²).
        floor: f64,
        /// The features.
        features: Vec<Gaussian>,
    },
    /// A raster of constant values over a rectangle, zero outside it.
    Grid(Raster),
}

/// A feature's frame at time `t`: mean, Cholesky factor `L` and its inverse.
#[derive(Clone, Copy)]
struct Frame {
    mean: Vec2,
    l: Matrix2<f64>,
    l_inv: Matrix2<f64>,
    weight: f64,
}

impl Gaussian {
    /// Its frame at `t`: the Cholesky factor of the covariance, written out for 2 × 2.
    fn frame(&self, t: f64) -> Option<Frame> {
        let c = &self.covariance;
        let l11 = c[(0, 0)].sqrt();
        let l21 = c[(1, 0)] / l11;
        let l22 = (c[(1, 1)] - l21 * l21).sqrt();
        if !(l11 > 0.0 && l22 > 0.0 && l21.is_finite()) {
            return None;
        }
        let l = Matrix2::new(l11, 0.0, l21, l22);
        let l_inv = Matrix2::new(1.0 / l11, 0.0, -l21 / (l11 * l22), 1.0 / l22);
        Some(Frame {
            mean: self.mean + self.velocity * t,
            l,
            l_inv,
            weight: self.weight,
        })
    }
}

impl Density {
    /// Checked: a floor ≥ 0, weights > 0, covariances positive definite, something > 0.
    pub fn validate(&self) -> Result<(), DensityError> {
        let (floor, features) = match self {
            Density::Uniform => return Ok(()),
            Density::Grid(r) => return Ok(r.validate()?),
            Density::Gaussians { floor, features } => (floor, features),
        };
        if !(floor.is_finite() && *floor >= 0.0) {
            return Err(DensityError::Floor(*floor));
        }
        for (index, g) in features.iter().enumerate() {
            if !(g.weight.is_finite() && g.weight > 0.0) {
                return Err(DensityError::Weight {
                    index,
                    weight: g.weight,
                });
            }
            let finite = |v: Vec2| v.x.is_finite() && v.y.is_finite();
            if !(finite(g.mean) && finite(g.velocity)) {
                return Err(DensityError::NotFinite { index });
            }
            let sym = (g.covariance[(0, 1)] - g.covariance[(1, 0)]).abs()
                <= 1e-12 * g.covariance.abs().max();
            if !sym || g.covariance.iter().any(|v| !v.is_finite()) || g.frame(0.0).is_none() {
                return Err(DensityError::Covariance { index });
            }
        }
        if *floor == 0.0 && features.is_empty() {
            return Err(DensityError::Zero);
        }
        Ok(())
    }

    /// `φ(q, t)`.
    pub fn value(&self, q: Vec2, t: f64) -> f64 {
        match self {
            Density::Uniform => 1.0,
            Density::Grid(r) => r.value(q),
            Density::Gaussians { floor, features } => {
                let mut v = *floor;
                for f in features.iter().filter_map(|g| g.frame(t)) {
                    let z = f.l_inv * (q - f.mean);
                    let det = f.l[(0, 0)] * f.l[(1, 1)];
                    v += f.weight * (-0.5 * z.norm_squared()).exp() / (std::f64::consts::TAU * det);
                }
                v
            }
        }
    }

    /// The mass, first and second moments about `origin` of `φ(·, t)` over `poly`.
    pub fn moments(&self, poly: &ConvexPolygon, t: f64, origin: Vec2) -> Moments {
        self.moments_within(poly, t, origin, RELATIVE_TOLERANCE)
    }

    /// [`Density::moments`] to a relative error `tolerance` of the polygon's mass instead of
    /// [`RELATIVE_TOLERANCE`] (the Gaussians' only: the floor and a raster are exact).
    pub fn moments_within(
        &self,
        poly: &ConvexPolygon,
        t: f64,
        origin: Vec2,
        tolerance: f64,
    ) -> Moments {
        match self {
            Density::Uniform => moments::uniform(poly.vertices(), origin).scaled(1.0),
            Density::Grid(r) => r.moments(poly, origin),
            Density::Gaussians { floor, features } => {
                let v = poly.vertices();
                let own = moments::uniform(v, origin);
                let mut m = own.scaled(*floor);
                if let Some(bbox) = poly.bounding_box() {
                    let polygon = moments::Polygon {
                        v,
                        bbox,
                        origin,
                        area: own.mass,
                    };
                    m += moments::gaussians(&polygon, *floor, features, t, tolerance);
                }
                m
            }
        }
    }

    /// The φ-weighted centroid of `poly` at `t`, to [`CENTROID_TOLERANCE`]; `None` when it
    /// holds no mass.
    pub fn centroid(&self, poly: &ConvexPolygon, t: f64) -> Option<Vec2> {
        let origin = poly.vertices().first().copied()?;
        (self.moments_within(poly, t, origin, CENTROID_TOLERANCE)).centroid(origin)
    }
}

#[cfg(test)]
mod accuracy_tests;
#[cfg(test)]
mod tests;
