//! The ε-outer approximation of the minimal RPI set, Raković, Kerrigan, Kouramas and Mayne,
//! IEEE TAC 50(3), 2005.
//!
//! For Schur `A` and a polytope `W` with 0 in its interior and facets `f_iᵀw <= g_i`:
//! `F_s = ⊕_{i<s} AⁱW`, `α(s) = max_i h_W((Aˢ)ᵀ f_i) / g_i`,
//! `M(s) = max_j max(Σ_{i<s} h_W((Aⁱ)ᵀ e_j), Σ_{i<s} h_W(−(Aⁱ)ᵀ e_j))`; the smallest `s` with
//! `α(s) <= ε / (ε + M(s))` gives `S = (1 − α)⁻¹ F_s`, robustly positively invariant and within `ε`
//! (∞-norm) of the minimal RPI set.

use crate::geometry::{ConvexPolygon, GeometryError, Vec2};
use nalgebra::Matrix2;
use thiserror::Error;

/// Why an invariant set could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum RpiError {
    /// The accuracy `ε` is not a finite number > 0.
    #[error("rpi_epsilon = {value} is out of range; allowed: a finite number > 0")]
    EpsilonOutOfRange {
        /// The value given.
        value: f64,
    },
    /// A matrix entry is NaN or infinite.
    #[error("{what} has an entry that is not a finite number")]
    NotFinite {
        /// The matrix.
        what: &'static str,
    },
    /// The matrix is not Schur stable.
    #[error("the matrix is not Schur stable (spectral radius {spectral_radius:.6} >= 1); an invariant set needs all eigenvalues inside the unit disc")]
    NotSchur {
        /// Its spectral radius.
        spectral_radius: f64,
    },
    /// The disturbance set does not contain the origin.
    #[error("the disturbance set must contain the origin")]
    DisturbanceWithoutOrigin,
    /// The iteration hit its cap.
    #[error("the invariant-set approximation did not reach the accuracy within {cap} terms")]
    IterationCap {
        /// The cap.
        cap: usize,
    },
    /// A set could not be built.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
}

/// Iteration cap of [`mrpi`].
pub const RPI_MAX_ITERATIONS: usize = 500;

/// An RPI outer approximation and the figures of its construction.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RpiSet {
    /// The set `S = (1 − α)⁻¹ F_s`.
    pub set: ConvexPolygon,
    /// Number of terms `s` of the Minkowski sum.
    pub s: usize,
    /// `α(s)`, with `Aˢ W ⊆ α W`.
    pub alpha: f64,
    /// The ∞-norm distance bound to the minimal RPI set achieved: `α M(s) / (1 − α) <= ε`.
    pub epsilon: f64,
}

/// The ε-approximation of the mRPI set of `x⁺ = A x + w`, `w ∈ W`.
///
/// `W` must contain 0. A `W` with 0 on its boundary or with no interior (a segment, a point: a
/// rectangle with a zero half-extent) is first enlarged by a box of half-side `1e-9·scale`, so the
/// result is RPI for the enlarged set and hence for `W` (an outer, safe answer).
pub fn mrpi(a: &Matrix2<f64>, w: &ConvexPolygon, epsilon: f64) -> Result<RpiSet, RpiError> {
    if !(epsilon.is_finite() && epsilon > 0.0) {
        return Err(RpiError::EpsilonOutOfRange { value: epsilon });
    }
    if a.iter().any(|v| !v.is_finite()) {
        return Err(RpiError::NotFinite {
            what: "the invariant set's matrix A",
        });
    }
    let radius = a
        .complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    if radius >= 1.0 {
        return Err(RpiError::NotSchur {
            spectral_radius: radius,
        });
    }
    if w.is_empty() || w.margin(Vec2::zeros()) < -1e-12 * w.scale() {
        return Err(RpiError::DisturbanceWithoutOrigin);
    }
    let pad = 1e-9 * w.scale();
    let w = if w.margin(Vec2::zeros()) <= pad {
        w.minkowski_sum(&ConvexPolygon::centered_box(
            Vec2::zeros(),
            Vec2::new(pad, pad),
        )?)
    } else {
        w.clone()
    };
    let facets: Vec<_> = w.halfplanes().collect();
    let axes = [Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0)];
    let mut power = Matrix2::identity(); // Aⁱ
    let mut f_s = ConvexPolygon::from_points(&[Vec2::zeros()])?;
    let mut m_sums = [[0.0f64; 2]; 2]; // Σ h_W(±(Aⁱ)ᵀ e_j)
    for s in 1..=RPI_MAX_ITERATIONS {
        // add the term i = s − 1
        f_s = f_s.minkowski_sum(&w.linear_image(&power));
        for (j, e) in axes.iter().enumerate() {
            let d = power.transpose() * e;
            m_sums[j][0] += w.support(d);
            m_sums[j][1] += w.support(-d);
        }
        power *= a; // now Aˢ
        let alpha = facets
            .iter()
            .map(|f| w.support(power.transpose() * f.normal()) / f.offset())
            .fold(0.0, f64::max);
        let m = m_sums.iter().flatten().fold(0.0f64, |x, &y| x.max(y));
        if alpha <= epsilon / (epsilon + m) {
            let set = f_s.scaled_about(Vec2::zeros(), 1.0 / (1.0 - alpha));
            return Ok(RpiSet {
                set,
                s,
                alpha,
                epsilon: alpha * m / (1.0 - alpha),
            });
        }
    }
    Err(RpiError::IterationCap {
        cap: RPI_MAX_ITERATIONS,
    })
}
