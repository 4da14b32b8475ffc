//! The tube of one agent: observer and tube gains, the invariant sets and the tightened
//! constraints of the MPC (19), (21).

use super::params::check_params;
use super::params::DesignParams;
use super::{tube_gain, GainProblem};
use super::{DesignError, TightenedSet};
use crate::geometry::{ConvexPolygon, Vec2};
use crate::riccati::solve_dare;
use crate::sets::{mrpi, RpiSet};
use nalgebra::{DMatrix, DVector, Matrix2};

/// The designed tube (Section III): gains, invariant sets and tightened constraints. Its parts
/// are read through accessors, so that none can be changed out of step with the others.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TubeDesign {
    /// The data it was designed from.
    params: DesignParams,
    /// Tube gain `K` of (11), `K = Y M⁻¹` from the LMIs.
    k: Matrix2<f64>,
    /// Terminal weight `P` of (19): the DARE solution of `(I, Ts I, Q, R)`.
    p: Matrix2<f64>,
    /// The LMIs' optimal `γ`.
    gamma: f64,
    /// `R0`, the measurement rectangle.
    r0: ConvexPolygon,
    /// `S̃`: RPI for the observer error (13); exactly `R0` when `L = I`.
    s_tilde: ConvexPolygon,
    /// The RPI construction of `S̃` (absent when `L = I`, where `S̃ = R0` exactly).
    s_tilde_rpi: Option<RpiSet>,
    /// The disturbance set of (14): `W_e = L (S̃ ⊕ R0)`.
    w_e: ConvexPolygon,
    /// `S`: RPI for the tube error (14).
    s: ConvexPolygon,
    /// The RPI construction of `S`.
    rpi: RpiSet,
    /// `S̃ ⊕ S`: the real position lies in `{x̄} ⊕ S̃ ⊕ S`, (18).
    s_sum: ConvexPolygon,
    /// The set that tightens the cells, the constraint sets and the terminal set: where the
    /// real position stays around the nominal for the vehicle flown. `S̃ ⊕ S` for model (1),
    /// which (18) proves; for a quadrotor certified for its rectangle, the box of its
    /// certificate ([`TubeDesign::with_tube`]).
    tube: ConvexPolygon,
    /// `K S`.
    ks: ConvexPolygon,
    /// The input set `U`.
    u: ConvexPolygon,
    /// `U ⊖ K S`, the nominal input constraint of (19).
    u_tightened: ConvexPolygon,
    /// `W ⊖ tube` (`W ⊖ (S̃ ⊕ S)` for model (1)).
    w_tightened: ConvexPolygon,
}

/// Reading the design.
impl TubeDesign {
    /// The data it was designed from.
    pub fn params(&self) -> &DesignParams {
        &self.params
    }

    /// Tube gain `K` of (11), `K = Y M⁻¹` from the LMIs.
    pub fn k(&self) -> Matrix2<f64> {
        self.k
    }

    /// Terminal weight `P` of (19): the DARE solution of `(I, Ts I, Q, R)`.
    pub fn p(&self) -> Matrix2<f64> {
        self.p
    }

    /// The LMIs' optimal `γ`.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// `R0`, the measurement rectangle.
    pub fn r0(&self) -> &ConvexPolygon {
        &self.r0
    }

    /// `S̃`: RPI for the observer error (13); exactly `R0` when `L = I`.
    pub fn s_tilde(&self) -> &ConvexPolygon {
        &self.s_tilde
    }

    /// The RPI construction of `S̃` (absent when `L = I`, where `S̃ = R0` exactly).
    pub fn s_tilde_rpi(&self) -> Option<&RpiSet> {
        self.s_tilde_rpi.as_ref()
    }

    /// The disturbance set of (14): `W_e = L (S̃ ⊕ R0)`.
    pub fn w_e(&self) -> &ConvexPolygon {
        &self.w_e
    }

    /// `S`: RPI for the tube error (14).
    pub fn s(&self) -> &ConvexPolygon {
        &self.s
    }

    /// The RPI construction of `S`.
    pub fn rpi(&self) -> &RpiSet {
        &self.rpi
    }

    /// `S̃ ⊕ S`: the real position lies in `{x̄} ⊕ S̃ ⊕ S`, (18).
    pub fn s_sum(&self) -> &ConvexPolygon {
        &self.s_sum
    }

    /// The set that tightens the cells, the constraint sets and the terminal set: where the
    /// real position stays around the nominal for the vehicle flown. `S̃ ⊕ S` for model (1),
    /// which (18) proves; for a quadrotor certified for its rectangle, the box of its
    /// certificate ([`TubeDesign::with_tube`]).
    pub fn tube(&self) -> &ConvexPolygon {
        &self.tube
    }

    /// `K S`.
    pub fn ks(&self) -> &ConvexPolygon {
        &self.ks
    }

    /// The input set `U`.
    pub fn u(&self) -> &ConvexPolygon {
        &self.u
    }

    /// `U ⊖ K S`, the nominal input constraint of (19).
    pub fn u_tightened(&self) -> &ConvexPolygon {
        &self.u_tightened
    }

    /// `W ⊖ tube` (`W ⊖ (S̃ ⊕ S)` for model (1)).
    pub fn w_tightened(&self) -> &ConvexPolygon {
        &self.w_tightened
    }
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
        let (s_tilde, s_tilde_rpi) = if params.settings.l == eye {
            (r0.clone(), None)
        } else {
            // (13): x̃⁺ = (I − L) x̃ − L r
            let rpi = mrpi(
                &(eye - params.settings.l),
                &r0.linear_image(&(-params.settings.l)),
                params.settings.rpi_epsilon,
            )?;
            (rpi.set.clone(), Some(rpi))
        };
        let w_e = s_tilde.minkowski_sum(&r0).linear_image(&params.settings.l);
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
        let a_e = eye + k * params.settings.ts;
        let rpi = mrpi(&a_e, &w_e, params.settings.rpi_epsilon)?;
        let s = rpi.set.clone();
        let s_sum = s_tilde.minkowski_sum(&s);
        let ks = s.linear_image(&k);
        let u = ConvexPolygon::centered_box(Vec2::zeros(), params.settings.v_max)?;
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
            &dm(&(eye * params.settings.ts)),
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
        DVector::from_vec(vec![1.0 / p.settings.v_max.x, 0.0]),
        DVector::from_vec(vec![0.0, 1.0 / p.settings.v_max.y]),
    ];
    Ok(GainProblem {
        a: DMatrix::identity(2, 2),
        b: DMatrix::identity(2, 2) * p.settings.ts,
        lambda: p.settings.gain_lambda,
        rho: p.settings.gain_rho,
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
        let reach = p.settings.v_max[j] * p.settings.ts;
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
    w_max / (p.settings.ts * p.settings.v_max.x.min(p.settings.v_max.y))
}
