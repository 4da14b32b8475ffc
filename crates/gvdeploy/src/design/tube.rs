//! The tube of one agent: observer and tube gains, the invariant sets and the tightened
//! constraints of the MPC (19), (21).

use super::{tube_gain, GainProblem};
use crate::geometry::{ConvexPolygon, Vec2};
use crate::riccati::solve_dare;
use crate::sets::{mrpi, RpiSet};
use crate::Error;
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

impl DesignParams {
    /// The paper's data (Section IV-B): `Ts = 0.2 s`, `L = I`, `R0 = {|r| <= 0.2}`, `v_max = 5`,
    /// `W = {|x| <= 5}`, `Q = 10 I`, `R = I`, `λ = 0.1`, `ρ = 0.57`.
    pub fn paper() -> Self {
        Self {
            ts: 0.2,
            l: Matrix2::identity(),
            half_extent: Vec2::new(0.2, 0.2),
            v_max: Vec2::new(5.0, 5.0),
            workspace: ConvexPolygon::centered_box(Vec2::zeros(), Vec2::new(5.0, 5.0)),
            q: Matrix2::identity() * 10.0,
            r: Matrix2::identity(),
            gain_lambda: 0.1,
            gain_rho: 0.57,
            rpi_epsilon: 1e-6,
        }
    }
}

/// The designed tube (spec section 4).
#[derive(Debug, Clone, PartialEq)]
pub struct TubeDesign {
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
    /// `K S`.
    pub ks: ConvexPolygon,
    /// The input set `U`.
    pub u: ConvexPolygon,
    /// `U ⊖ K S`, the nominal input constraint of (19).
    pub u_tightened: ConvexPolygon,
    /// `W ⊖ (S̃ ⊕ S)`.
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
    /// `X = V^g ⊖ (S̃ ⊕ S)`.
    pub x: ConvexPolygon,
    /// `X^λ = x_obj ⊕ λ (V^g ⊕ {−x_obj}) ⊖ (S̃ ⊕ S)`, (21).
    pub terminal: ConvexPolygon,
}

impl TubeDesign {
    /// Designs the tube from `params`; each failure names the parameter to change.
    pub fn new(params: DesignParams) -> Result<Self, Error> {
        check_params(&params)?;
        let eye = Matrix2::identity();
        let r0 = ConvexPolygon::centered_box(Vec2::zeros(), params.half_extent);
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

        let gain = tube_gain(&gain_problem(&params, &w_e)?).map_err(|e| match e {
            Error::LmiInfeasible { rho, lambda, .. } => Error::LmiInfeasible {
                rho,
                lambda,
                hint: infeasibility_hint(&params, &w_e),
            },
            e => e,
        })?;
        let k = Matrix2::from_fn(|i, j| gain.k[(i, j)]);
        let a_e = eye + k * params.ts;
        let rpi = mrpi(&a_e, &w_e, params.rpi_epsilon)?;
        let s = rpi.set.clone();
        let s_sum = s_tilde.minkowski_sum(&s);
        let ks = s.linear_image(&k);
        let u = ConvexPolygon::centered_box(Vec2::zeros(), params.v_max);
        let u_tightened = u.pontryagin_difference(&ks);
        if !u_tightened.is_full_dimensional() {
            return Err(Error::EmptyTightenedSet {
                what: "input set U ⊖ K S".into(),
                hint: "the tube's feedback needs the whole input set; lower rho or the rectangle"
                    .into(),
            });
        }
        let w_tightened = params.workspace.pontryagin_difference(&s_sum);
        if !w_tightened.is_full_dimensional() {
            return Err(Error::EmptyTightenedSet {
                what: "workspace W ⊖ (S̃ ⊕ S)".into(),
                hint:
                    "the workspace is too small for the tube; enlarge it or shrink the rectangles"
                        .into(),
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
            s_sum,
            ks,
            u,
            u_tightened,
            w_tightened,
        })
    }

    /// The paper's design.
    pub fn paper() -> Result<Self, Error> {
        Self::new(DesignParams::paper())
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
        cell.pontryagin_difference_into(&self.s_sum, &mut out.x, &mut scratch.points);
        cell.scaled_about_into(x_obj, terminal_lambda, &mut scratch.scaled);
        scratch.scaled.pontryagin_difference_into(
            &self.s_sum,
            &mut out.terminal,
            &mut scratch.points,
        );
    }
}

fn check_params(p: &DesignParams) -> Result<(), Error> {
    let positive = |what: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(Error::OutOfRange {
                what: what.into(),
                value: v,
                allowed: "a finite number > 0".into(),
            })
        }
    };
    positive("Ts", p.ts)?;
    positive("v_max.x", p.v_max.x)?;
    positive("v_max.y", p.v_max.y)?;
    for (what, v) in [
        ("half_extent.x", p.half_extent.x),
        ("half_extent.y", p.half_extent.y),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(Error::OutOfRange {
                what: what.into(),
                value: v,
                allowed: "a finite number >= 0".into(),
            });
        }
    }
    if !p.workspace.is_full_dimensional() {
        return Err(Error::DegeneratePolygon {
            what: "workspace".into(),
            vertices: p.workspace.len(),
        });
    }
    Ok(())
}

/// The LMI data: `A = I`, `B = Ts I` (the error dynamics (14)), the vertices of `W_e`, the
/// workspace facets normalised about its Chebyshev centre, the velocity box.
fn gain_problem(p: &DesignParams, w_e: &ConvexPolygon) -> Result<GainProblem, Error> {
    let centre = crate::chebyshev::chebyshev_center(&p.workspace)
        .ok_or_else(|| Error::DegeneratePolygon {
            what: "workspace".into(),
            vertices: 0,
        })?
        .center;
    let state_rows = p
        .workspace
        .halfplanes()
        .map(|h| {
            let theta = h.offset - h.normal.dot(&centre);
            DVector::from_vec(vec![h.normal.x / theta, h.normal.y / theta])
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

/// For `A = I, B = Ts I` the LMIs need `ρ >= max_j |w_j| / (Ts v_max)`: say so.
fn infeasibility_hint(p: &DesignParams, w_e: &ConvexPolygon) -> String {
    let w_max = w_e.vertices().iter().map(|v| v.norm()).fold(0.0, f64::max);
    let bound = w_max / (p.ts * p.v_max.x.min(p.v_max.y));
    format!(
        "with these rectangles, Ts and v_max, rho must be at least about {bound:.4}; increase rho, or lambda, or reduce the rectangles"
    )
}
