//! What a tube is designed from: one agent's [`DesignParams`], and the [`TubeSettings`] every
//! agent of a fleet shares.

use super::{DesignError, DesignParam};
use crate::geometry::{ConvexPolygon, Vec2};
use nalgebra::Matrix2;

/// What the design needs: the agent's model (1), its sensor rectangle and its constraints.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DesignParams {
    /// What every agent of the fleet shares: `Ts`, `L`, `v_max`, the LMIs' `λ` and `ρ`, `ε`.
    pub settings: TubeSettings,
    /// Half-extents of the measurement rectangle `R0`, (3).
    pub half_extent: Vec2,
    /// The workspace `W`.
    pub workspace: ConvexPolygon,
    /// MPC state weight `Q` (for the terminal weight `P`).
    pub q: Matrix2<f64>,
    /// MPC input weight `R`.
    pub r: Matrix2<f64>,
}

/// The design settings every agent of a fleet shares: everything of [`DesignParams`] but the
/// agent's rectangle, the workspace and the MPC weights.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TubeSettings {
    /// Sampling period `Ts` of the position layer (s).
    pub ts: f64,
    /// Observer gain `L` of (12).
    pub l: Matrix2<f64>,
    /// Velocity bound per axis: `U = { |v_i| <= v_max_i }`.
    pub v_max: Vec2,
    /// Contraction rate `λ` of the gain LMIs.
    pub gain_lambda: f64,
    /// Input share `ρ` of the gain LMIs.
    pub gain_rho: f64,
    /// Accuracy `ε` of the RPI approximations.
    pub rpi_epsilon: f64,
}

impl TubeSettings {
    /// The paper's (Section IV-B): `Ts = 0.2 s`, `L = I`, `v_max = 5`, `λ = 0.1`, `ρ = 0.57`,
    /// `ε = 1e-6`.
    pub fn paper() -> Self {
        Self {
            ts: 0.2,
            l: Matrix2::identity(),
            v_max: Vec2::new(5.0, 5.0),
            gain_lambda: 0.1,
            gain_rho: 0.57,
            rpi_epsilon: 1e-6,
        }
    }
}

impl DesignParams {
    /// The design data of one agent: the fleet's settings, its rectangle, the workspace and the
    /// MPC weights (for the terminal weight `P`).
    pub fn new(
        settings: &TubeSettings,
        half_extent: Vec2,
        workspace: ConvexPolygon,
        q: Matrix2<f64>,
        r: Matrix2<f64>,
    ) -> Self {
        Self {
            settings: settings.clone(),
            half_extent,
            workspace,
            q,
            r,
        }
    }

    /// The paper's data (Section IV-B): [`TubeSettings::paper`], `R0 = {|r| <= 0.2}`,
    /// `W = {|x| <= 5}`, `Q = 10 I`, `R = I`.
    pub fn paper() -> Self {
        Self::new(
            &TubeSettings::paper(),
            Vec2::new(0.2, 0.2),
            ConvexPolygon::box_unchecked(Vec2::new(-5.0, -5.0), Vec2::new(5.0, 5.0)),
            Matrix2::identity() * 10.0,
            Matrix2::identity(),
        )
    }
}

pub(super) fn check_params(p: &DesignParams) -> Result<(), DesignError> {
    let check = |param, v: f64, ok: bool, allowed| {
        if v.is_finite() && ok {
            Ok(())
        } else {
            Err(DesignError::OutOfRange {
                param,
                value: v,
                allowed,
            })
        }
    };
    check(
        DesignParam::Ts,
        p.settings.ts,
        p.settings.ts > 0.0,
        "a finite number > 0",
    )?;
    for v in p.settings.v_max.iter() {
        check(DesignParam::VMax, *v, *v > 0.0, "finite numbers > 0")?;
    }
    for v in p.half_extent.iter() {
        check(
            DesignParam::HalfExtent,
            *v,
            *v >= 0.0,
            "finite numbers >= 0",
        )?;
    }
    let (lambda, rho, eps) = (
        p.settings.gain_lambda,
        p.settings.gain_rho,
        p.settings.rpi_epsilon,
    );
    check(
        DesignParam::GainLambda,
        lambda,
        lambda > 0.0 && lambda < 1.0,
        "0 < value < 1",
    )?;
    check(DesignParam::GainRho, rho, rho > 0.0, "a finite number > 0")?;
    check(
        DesignParam::RpiEpsilon,
        eps,
        eps > 0.0,
        "a finite number > 0",
    )?;
    if !p.workspace.is_full_dimensional() {
        return Err(crate::geometry::GeometryError::DegeneratePolygon {
            vertices: p.workspace.len(),
        }
        .into());
    }
    Ok(())
}
