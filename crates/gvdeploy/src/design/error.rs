//! Errors of the design layer: the Riccati equation, the invariant sets, the gain LMIs and the
//! tightened sets.

use crate::geometry::GeometryError;
use crate::riccati::{RiccatiError, ShapeMismatch};
use crate::sets::RpiError;
use thiserror::Error;

/// A design parameter, named as in [`DesignParams`](super::DesignParams).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum DesignParam {
    /// The sampling period `Ts`.
    Ts,
    /// The velocity bound `v_max` (either axis).
    VMax,
    /// The half-extents of `R0` (either axis).
    HalfExtent,
    /// The contraction rate `λ` of the gain LMIs.
    GainLambda,
    /// The input share `ρ` of the gain LMIs.
    GainRho,
    /// The accuracy `ε` of the invariant-set approximations.
    RpiEpsilon,
    /// The workspace `W`.
    Workspace,
}

impl std::fmt::Display for DesignParam {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            DesignParam::Ts => "Ts",
            DesignParam::VMax => "v_max",
            DesignParam::HalfExtent => "half_extent",
            DesignParam::GainLambda => "gain_lambda",
            DesignParam::GainRho => "gain_rho",
            DesignParam::RpiEpsilon => "rpi_epsilon",
            DesignParam::Workspace => "workspace",
        })
    }
}

/// A set that the tube tightens and that must keep an interior.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum TightenedSet {
    /// The nominal input set `U ⊖ K S`.
    Input,
    /// The nominal workspace `W ⊖ (S̃ ⊕ S)`.
    Workspace,
}

/// Why a tube could not be designed.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum DesignError {
    /// A parameter is outside its range.
    #[error("{param} = {value} is out of range; allowed: {allowed}")]
    OutOfRange {
        /// The parameter.
        param: DesignParam,
        /// Its value.
        value: f64,
        /// What is allowed, in words.
        allowed: &'static str,
    },
    /// Matrix dimensions do not fit together.
    #[error(transparent)]
    Dimension(#[from] ShapeMismatch),
    /// The Riccati equation of the terminal weight (or of the inner loops) failed.
    #[error(transparent)]
    Riccati(#[from] RiccatiError),
    /// An invariant set could not be computed.
    #[error(transparent)]
    Rpi(#[from] RpiError),
    /// The tube-gain LMIs are infeasible.
    #[error("the tube-gain LMIs are infeasible for rho = {rho} and lambda = {lambda}: {}", lmi_hint(*rho_min))]
    LmiInfeasible {
        /// The input share `ρ` tried.
        rho: f64,
        /// The contraction rate `λ` tried.
        lambda: f64,
        /// The lower bound `max_j |w_j| / (Ts min v_max)` that `ρ` must exceed, known for the
        /// agents' model `A = I`, `B = Ts I`.
        rho_min: Option<f64>,
    },
    /// Clarabel refused the problem data (its settings or dimensions: a defect of this library,
    /// not of the scenario).
    #[cfg(feature = "clarabel")]
    #[error(
        "the conic solver refused the gain LMIs (a defect of gvdeploy: please report the scenario)"
    )]
    Solver(#[source] clarabel::solver::SolverError),
    /// Clarabel stopped without a solution or an infeasibility certificate.
    #[cfg(feature = "clarabel")]
    #[error("{}", solver_hint(*status))]
    SolverStopped {
        /// Clarabel's status.
        status: clarabel::solver::SolverStatus,
    },
    /// A tightened set is empty.
    #[error("{}", tightened_message(*set, *rho_min))]
    EmptyTightenedSet {
        /// Which set.
        set: TightenedSet,
        /// For the input set: the lower bound on `ρ` of [`DesignError::LmiInfeasible`], so that
        /// the message can say how far `ρ` may be lowered.
        rho_min: Option<f64>,
    },
    /// No linear feedback at all can hold the tube: along an axis, the error one period adds
    /// (`W_e = L (S̃ ⊕ R0)`) is at least what the inputs can undo in a period (`v_max Ts`).
    ///
    /// Why no `K` (hence no `ρ`, no `λ`) works: any RPI set `S` of `e⁺ = (I + Ts K) e + w`
    /// satisfies `h_S(d) ≥ h_S((I + Ts K)ᵀ d) + h_W(d)`; with `h_S(a + b) ≥ h_S(a) − h_S(−b)` and
    /// `d = e_j` this gives `Ts h_{K S}(−e_j) ≥ h_W(e_j)`, and `S` is symmetric, so `U ⊖ K S` has
    /// an interior only if `h_W(e_j) < Ts v_max_j`.
    #[error("no tube gain can exist: along {axis} the estimate error adds up to {disturbance:.4} m per period (L (S̃ ⊕ R0)), and the inputs can undo at most v_max · Ts = {reach:.4} m in a period; no value of rho or lambda works: shrink the rectangle (the error scales with it: below {:.1}% of its size), lower L (L = l I scales the error by l) or raise v_max", 100.0 * reach / disturbance)]
    DisturbanceBeyondInput {
        /// `"x"` or `"y"`.
        axis: &'static str,
        /// `h_W(e_j)` (m).
        disturbance: f64,
        /// `v_max_j Ts` (m).
        reach: f64,
    },
    /// A set could not be built from the parameters.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
}

#[cfg(feature = "clarabel")]
fn solver_hint(status: clarabel::solver::SolverStatus) -> String {
    use clarabel::solver::SolverStatus as S;
    let what = match status {
        S::MaxIterations | S::MaxTime => "did not converge",
        S::DualInfeasible | S::AlmostDualInfeasible => "found them unbounded",
        _ => "ran into numerical trouble",
    };
    format!(
        "the conic solver {what} on the tube-gain LMIs (status {status:?}): the data are badly scaled or on the edge of feasibility; move rho and lambda away from their bounds (rho further above its minimum, lambda further from 0 and 1), or make the rectangles, Ts and v_max less extreme"
    )
}

fn lmi_hint(rho_min: Option<f64>) -> String {
    match rho_min {
        Some(bound) => format!("with these rectangles, Ts and v_max, rho must be at least about {bound:.4}; increase rho, or lambda, or reduce the rectangles"),
        None => "increase rho (the share of the input set the tube may use) or lambda (the contraction rate)".into(),
    }
}

fn tightened_message(set: TightenedSet, rho_min: Option<f64>) -> String {
    match (set, rho_min) {
        (TightenedSet::Input, Some(bound)) => format!("the tightened input set U ⊖ K S is empty: the tube's feedback needs the whole input set; lower rho (the LMIs need it above about {bound:.4}); if no rho between works, shrink the rectangle, lower L or raise v_max"),
        (TightenedSet::Input, None) => "the tightened input set U ⊖ K S is empty: the tube's feedback needs the whole input set; lower rho or the rectangle".into(),
        (TightenedSet::Workspace, _) => "the tightened workspace W ⊖ (S̃ ⊕ S) is empty: the workspace is too small for the tube; enlarge it or shrink the rectangles".into(),
    }
}
