//! The tube of one agent: observer and tube gains, the invariant sets and the tightened
//! constraints of the MPC (19), (21).

use super::{tube_gain, GainProblem};
use super::{DesignError, DesignParam, TightenedSet};
use crate::geometry::{ConvexPolygon, Vec2};
use crate::riccati::solve_dare;
use crate::sets::{mrpi, RpiSet};
use nalgebra::{DMatrix, DVector, Matrix2};

/// What the design needs: the agent's model (1), its sensor rectangle and its constraints.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignParams {
    /// Sampling period `Ts` of the position layer (s).
    pub ts: f64,
    /// Observer gain `L` of (12).
    pub l: Matrix2<f64>,
    /// Half-extents of the measurement rectangle `R0`, (3).
    pub half_extent: Vec2,
    /// Velocity bound per axis: `U = { |v_i| <= v_max_i }`.
    pub v_max: Vec2,
    /// The workspace `W`.
    pub workspace: ConvexPolygon,
    /// MPC state weight `Q` (for the terminal weight `P`).
    pub q: Matrix2<f64>,
    /// MPC input weight `R`.
    pub r: Matrix2<f64>,
    /// Contraction rate `λ` of the gain LMIs.
    pub gain_lambda: f64,
    /// Input share `ρ` of the gain LMIs.
    pub gain_rho: f64,
    /// Accuracy `ε` of the RPI approximations.
    pub rpi_epsilon: f64,
}

/// The design settings every agent of a fleet shares: everything of [`DesignParams`] but the
/// agent's rectangle, the workspace and the MPC weights.
#[derive(Debug, Clone, PartialEq)]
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
            ts: settings.ts,
            l: settings.l,
            half_extent,
            v_max: settings.v_max,
            workspace,
            q,
            r,
            gain_lambda: settings.gain_lambda,
            gain_rho: settings.gain_rho,
            rpi_epsilon: settings.rpi_epsilon,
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

/// The designed tube (Section III): gains, invariant sets and tightened constraints.
#[derive(Debug, Clone, PartialEq)]
pub struct TubeDesign {
    /// The data it was designed from.
    pub params: DesignParams,
    /// Tube gain `K` of (11), `K = Y M⁻¹` from the LMIs.
    pub k: Matrix2<f64>,
    /// Terminal weight `P` of (19): the DARE solution of `(I, Ts I, Q, R)`.
    pub p: Matrix2<f64>,
    /// The LMIs' optimal `γ`.
    pub gamma: f64,
    /// `R0`, the measurement rectangle.
    pub r0: ConvexPolygon,
    /// `S̃`: RPI for the observer error (13); exactly `R0` when `L = I`.
    pub s_tilde: ConvexPolygon,
    /// The RPI construction of `S̃` (absent when `L = I`, where `S̃ = R0` exactly).
    pub s_tilde_rpi: Option<RpiSet>,
    /// The disturbance set of (14): `W_e = L (S̃ ⊕ R0)`.
    pub w_e: ConvexPolygon,
    /// `S`: RPI for the tube error (14).
    pub s: ConvexPolygon,
    /// The RPI construction of `S`.
    pub rpi: RpiSet,
    /// `S̃ ⊕ S`: the real position lies in `{x̄} ⊕ S̃ ⊕ S`, (18).
    pub s_sum: ConvexPolygon,
    /// The set that tightens the cells, the constraint sets and the terminal set: where the
    /// real position stays around the nominal for the vehicle flown. `S̃ ⊕ S` for model (1),
    /// which (18) proves; for a quadrotor certified for its rectangle, the box of its
    /// certificate ([`TubeDesign::with_tube`]).
    pub tube: ConvexPolygon,
    /// `K S`.
    pub ks: ConvexPolygon,
    /// The input set `U`.
    pub u: ConvexPolygon,
    /// `U ⊖ K S`, the nominal input constraint of (19).
    pub u_tightened: ConvexPolygon,
    /// `W ⊖ tube` (`W ⊖ (S̃ ⊕ S)` for model (1)).
    pub w_tightened: ConvexPolygon,
}

/// Work buffers of [`TubeDesign::tightened_sets_into`].
#[derive(Debug, Clone, Default)]
pub struct SetsScratch {
    points: Vec<Vec2>,
    scaled: ConvexPolygon,
}

/// The tightened state set and the terminal set of one step's MPC.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TightenedSets {
    /// `X = V^g ⊖ (S̃ ⊕ S)` (the design's `tube` in place of `S̃ ⊕ S`).
    pub x: ConvexPolygon,
    /// `X^λ = x_obj ⊕ λ (V^g ⊕ {−x_obj}) ⊖ (S̃ ⊕ S)`, (21).
    pub terminal: ConvexPolygon,
}

impl TubeDesign {
    /// Designs the tube from `params`; each failure names the parameter to change.
    pub fn new(params: DesignParams) -> Result<Self, DesignError> {
        check_params(&params)?;
        let eye = Matrix2::identity();
        let r0 = ConvexPolygon::centered_box(Vec2::zeros(), params.half_extent)?;
        let (s_tilde, s_tilde_rpi) = if params.l == eye {
            (r0.clone(), None)
        } else {
            // (13): x̃⁺ = (I − L) x̃ − L r
            let rpi = mrpi(
                &(eye - params.l),
                &r0.linear_image(&(-params.l)),
                params.rpi_epsilon,
            )?;
            (rpi.set.clone(), Some(rpi))
        };
        let w_e = s_tilde.minkowski_sum(&r0).linear_image(&params.l);
        check_reach(&params, &w_e)?;
        let gain = tube_gain(&gain_problem(&params, &w_e)?).map_err(|e| match e {
            DesignError::LmiInfeasible { rho, lambda, .. } => DesignError::LmiInfeasible {
                rho,
                lambda,
                rho_min: Some(rho_lower_bound(&params, &w_e)),
            },
            e => e,
        })?;
        let k = Matrix2::from_fn(|i, j| gain.k[(i, j)]);
        let a_e = eye + k * params.ts;
        let rpi = mrpi(&a_e, &w_e, params.rpi_epsilon)?;
        let s = rpi.set.clone();
        let s_sum = s_tilde.minkowski_sum(&s);
        let ks = s.linear_image(&k);
        let u = ConvexPolygon::centered_box(Vec2::zeros(), params.v_max)?;
        let u_tightened = u.pontryagin_difference(&ks);
        if !u_tightened.is_full_dimensional() {
            return Err(DesignError::EmptyTightenedSet {
                set: TightenedSet::Input,
                rho_min: Some(rho_lower_bound(&params, &w_e)),
            });
        }
        let w_tightened = params.workspace.pontryagin_difference(&s_sum);
        if !w_tightened.is_full_dimensional() {
            return Err(DesignError::EmptyTightenedSet {
                set: TightenedSet::Workspace,
                rho_min: None,
            });
        }
        let dm = |m: &Matrix2<f64>| DMatrix::from_fn(2, 2, |i, j| m[(i, j)]);
        let dare = solve_dare(
            &dm(&eye),
            &dm(&(eye * params.ts)),
            &dm(&params.q),
            &dm(&params.r),
        )?;
        let p = Matrix2::from_fn(|i, j| dare.p[(i, j)]);
        Ok(Self {
            params,
            k,
            p,
            gamma: gain.gamma,
            r0,
            s_tilde,
            s_tilde_rpi,
            w_e,
            s,
            rpi,
            tube: s_sum.clone(),
            s_sum,
            ks,
            u,
            u_tightened,
            w_tightened,
        })
    }

    /// The same design with another set tightening the cells (the certified set of the vehicle
    /// flown); refused when it leaves the tightened workspace empty.
    pub fn with_tube(&self, tube: ConvexPolygon) -> Result<Self, DesignError> {
        let w_tightened = self.params.workspace.pontryagin_difference(&tube);
        if !w_tightened.is_full_dimensional() {
            return Err(DesignError::EmptyTightenedSet {
                set: TightenedSet::Workspace,
                rho_min: None,
            });
        }
        Ok(Self {
            tube,
            w_tightened,
            ..self.clone()
        })
    }

    /// The paper's design.
    pub fn paper() -> Result<Self, DesignError> {
        Self::new(DesignParams::paper())
    }

    /// The per-axis bound on the nominal inputs, `max |v̄|` over `U ⊖ K S` (m/s): how fast the
    /// nominal can move, which a late broadcast is grown by ([`Heard`](crate::voronoi::Heard)).
    pub fn nominal_speed_bound(&self) -> Vec2 {
        let v = self.u_tightened.vertices().iter();
        v.fold(Vec2::zeros(), |m, p| m.sup(&p.abs()))
    }

    /// The state set and terminal set of (19) for a cell and an objective point, (21).
    pub fn tightened_sets(
        &self,
        cell: &ConvexPolygon,
        x_obj: Vec2,
        terminal_lambda: f64,
    ) -> TightenedSets {
        let mut sets = TightenedSets::default();
        self.tightened_sets_into(
            cell,
            x_obj,
            terminal_lambda,
            &mut sets,
            &mut SetsScratch::default(),
        );
        sets
    }

    /// [`tightened_sets`](Self::tightened_sets) into reused buffers: the hot-path form.
    pub fn tightened_sets_into(
        &self,
        cell: &ConvexPolygon,
        x_obj: Vec2,
        terminal_lambda: f64,
        out: &mut TightenedSets,
        scratch: &mut SetsScratch,
    ) {
        cell.pontryagin_difference_into(&self.tube, &mut out.x, &mut scratch.points);
        cell.scaled_about_into(x_obj, terminal_lambda, &mut scratch.scaled);
        scratch.scaled.pontryagin_difference_into(
            &self.tube,
            &mut out.terminal,
            &mut scratch.points,
        );
    }
}

fn check_params(p: &DesignParams) -> Result<(), DesignError> {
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
    check(DesignParam::Ts, p.ts, p.ts > 0.0, "a finite number > 0")?;
    for v in p.v_max.iter() {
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
    let (lambda, rho, eps) = (p.gain_lambda, p.gain_rho, p.rpi_epsilon);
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

/// The LMI data: `A = I`, `B = Ts I` (the error dynamics (14)), the vertices of `W_e`, the
/// workspace facets normalised about its Chebyshev centre, the velocity box.
fn gain_problem(p: &DesignParams, w_e: &ConvexPolygon) -> Result<GainProblem, DesignError> {
    let centre = crate::chebyshev::chebyshev_center(&p.workspace)
        .ok_or(crate::geometry::GeometryError::DegeneratePolygon {
            vertices: p.workspace.len(),
        })?
        .center;
    let state_rows = p
        .workspace
        .halfplanes()
        .map(|h| {
            let theta = h.offset() - h.normal().dot(&centre);
            DVector::from_vec(vec![h.normal().x / theta, h.normal().y / theta])
        })
        .collect();
    let input_rows = vec![
        DVector::from_vec(vec![1.0 / p.v_max.x, 0.0]),
        DVector::from_vec(vec![0.0, 1.0 / p.v_max.y]),
    ];
    Ok(GainProblem {
        a: DMatrix::identity(2, 2),
        b: DMatrix::identity(2, 2) * p.ts,
        lambda: p.gain_lambda,
        rho: p.gain_rho,
        disturbance_vertices: w_e
            .vertices()
            .iter()
            .map(|v| DVector::from_vec(vec![v.x, v.y]))
            .collect(),
        state_rows,
        input_rows,
    })
}

/// For `A = I, B = Ts I` the LMIs need `ρ >= max_j |w_j| / (Ts v_max)`.
/// [`DesignError::DisturbanceBeyondInput`] when, along an axis, `h_W(e_j) ≥ Ts v_max_j`: no
/// linear feedback can then leave `U ⊖ K S` an interior.
fn check_reach(p: &DesignParams, w_e: &ConvexPolygon) -> Result<(), DesignError> {
    for (j, axis) in ["x", "y"].into_iter().enumerate() {
        let disturbance = w_e.support(Vec2::ith(j, 1.0));
        let reach = p.v_max[j] * p.ts;
        if disturbance >= reach {
            return Err(DesignError::DisturbanceBeyondInput {
                axis,
                disturbance,
                reach,
            });
        }
    }
    Ok(())
}

fn rho_lower_bound(p: &DesignParams, w_e: &ConvexPolygon) -> f64 {
    let w_max = w_e.vertices().iter().map(|v| v.norm()).fold(0.0, f64::max);
    w_max / (p.ts * p.v_max.x.min(p.v_max.y))
}
