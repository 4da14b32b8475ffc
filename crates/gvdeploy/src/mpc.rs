//! The nominal MPC (19) of one agent, with the terminal set (21), as a dense QP in the stacked
//! nominal inputs `z = [v̄(k), …, v̄(k+Np−1)]`.
//!
//! ```
//! use gvdeploy::design::TubeDesign;
//! use gvdeploy::geometry::{ConvexPolygon, Vec2};
//! use gvdeploy::mpc::{MpcConfig, TubeMpc};
//! use gvdeploy::qp::QpStatus;
//!
//! let design = TubeDesign::paper().unwrap();
//! let mut mpc = TubeMpc::new(&design, &MpcConfig::paper()).unwrap();
//! let cell = ConvexPolygon::rectangle(Vec2::new(0.0, 0.0), Vec2::new(5.0, 5.0)).unwrap();
//! let centre = Vec2::new(2.5, 2.5);
//! let sets = design.tightened_sets(&cell, centre, 0.95);
//! let mut plan = Vec::new();
//! let solution = mpc.solve(Vec2::new(1.0, 1.0), Vec2::zeros(), centre, &sets.x, &sets.terminal, &mut plan);
//! assert_eq!(solution.status, QpStatus::Optimal);
//! assert!(plan[0].x > 0.0 && plan[0].y > 0.0); // towards the objective
//! ```

use crate::design::{DesignParams, TubeDesign};
use crate::geometry::{ConvexPolygon, HalfPlane, Vec2};
use crate::qp::{DenseQp, GoldfarbIdnani, QpError, QpSettings, QpSolution, QpSolverKind, QpStatus};
use nalgebra::Matrix2;

/// The MPC's tuning.
#[derive(Debug, Clone, PartialEq)]
pub struct MpcConfig {
    /// Prediction horizon `Np`.
    pub horizon: usize,
    /// Stage weight on `x̄ − x_obj`.
    pub q: Matrix2<f64>,
    /// Stage weight on `v̄`.
    pub r: Matrix2<f64>,
    /// Contraction `λ` of the terminal set (21).
    pub terminal_lambda: f64,
    /// QP solver.
    pub solver: QpSolverKind,
    /// Settings of the active-set solver.
    pub qp_settings: QpSettings,
    /// Largest change of the nominal input `v̄` from one period to the next, per axis (m/s):
    /// `|v̄(k) − v̄(k−1)| ≤ δ` on the input to apply, `v̄(k−1)` the input applied last.
    /// `None`: unlimited, the paper's (19). A quadrotor's validation sets it so that one change
    /// of the velocity reference keeps the motors in range (see
    /// [`CascadeReport::input_change_limit`](crate::plant::CascadeReport::input_change_limit)).
    pub input_change: Option<f64>,
    /// With an input change limit: limit every change along the plan, not only the first, and
    /// end the plan at rest (`|v̄(k+Np−1)| <= δ`), so that a plan found is one the nominal can
    /// fly and the previous plan's tail (then zero) stays admissible: the nominal never outruns
    /// its ability to brake inside its cell. Validation sets it for the rectangle guarantee.
    pub braking: bool,
}

impl MpcConfig {
    /// The paper's: `Np = 5`, the weights of [`DesignParams::paper`] (`Q = 10 I`, `R = I`),
    /// `λ = 0.95`.
    pub fn paper() -> Self {
        let weights = DesignParams::paper();
        Self {
            horizon: 5,
            q: weights.q,
            r: weights.r,
            terminal_lambda: 0.95,
            solver: QpSolverKind::ActiveSet,
            qp_settings: QpSettings::default(),
            input_change: None,
            braking: false,
        }
    }
}

/// The QP data of (19) that an agent keeps: the constant Hessian and the linear term.
#[derive(Debug, Clone)]
struct QpBuffers {
    /// The constant Hessian, 2Np × 2Np row-major.
    h: Vec<f64>,
    f: Vec<f64>,
    /// The rows of the last [`TubeMpc::build`] (empty unless it was called).
    rows: Rows,
}

/// The constraint rows `G z <= b` of (19), rebuilt every solve.
#[derive(Debug, Clone, Default)]
struct Rows {
    g: Vec<f64>,
    b: Vec<f64>,
}

thread_local! {
    /// The rows of the MPC being solved on this thread. They are rebuilt at every solve, so one
    /// buffer per thread serves every agent: kept per agent, the dense `G` was most of an
    /// agent's memory (docs/benchmarks.md).
    static ROWS: std::cell::RefCell<Rows> = std::cell::RefCell::new(Rows::default());
}

/// The MPC of one agent: the constant Hessian factored once, the constraint buffers reused. The
/// QP data, the solver and its solution buffer are separate fields, so a solve borrows each on
/// its own.
#[derive(Debug, Clone)]
pub struct TubeMpc {
    np: usize,
    ts: f64,
    q: Matrix2<f64>,
    p: Matrix2<f64>,
    solver: QpSolverKind,
    input_set: Vec<HalfPlane>,
    input_change: Option<f64>,
    braking: bool,
    /// The current nominal may lie outside `X` (it plans into a next cell).
    start_outside: bool,
    qp: QpBuffers,
    active_set: GoldfarbIdnani,
    z: Vec<f64>,
}

/// Why an MPC could not be built.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MpcError {
    /// The horizon is outside `1..=50`.
    #[error("horizon {horizon} is out of range; allowed: an integer from 1 to 50")]
    Horizon {
        /// The horizon asked for.
        horizon: usize,
    },
    /// The input change limit is not a finite number > 0.
    #[error("input change limit = {value} m/s is out of range; allowed: a finite number > 0")]
    InputChange {
        /// The limit given.
        value: f64,
    },
    /// The weights do not give a positive definite Hessian (`R ≻ 0`, `Q, P ⪰ 0` needed).
    #[error("the MPC weights do not give a positive definite QP; R must be positive definite, Q and P positive semidefinite")]
    Weights(#[source] QpError),
}

impl TubeMpc {
    /// The MPC for a designed tube (its `P`, `Ts` and `U ⊖ K S`).
    pub fn new(design: &TubeDesign, config: &MpcConfig) -> Result<Self, MpcError> {
        let np = config.horizon;
        if !(1..=50).contains(&np) {
            return Err(MpcError::Horizon { horizon: np });
        }
        if let Some(value) = config.input_change {
            if !(value.is_finite() && value > 0.0) {
                return Err(MpcError::InputChange { value });
            }
        }
        let ts = design.params().settings.ts;
        let n = 2 * np;
        // H_ij = 2 (δ_ij R + Ts² ((Np − 1 − max(i, j)) Q + P)), blocks of 2×2
        let mut h = vec![0.0; n * n];
        for bi in 0..np {
            for bj in 0..np {
                let later = (np - 1 - bi.max(bj)) as f64;
                let mut blk = (config.q * later + design.p()) * (ts * ts);
                if bi == bj {
                    blk += config.r;
                }
                for (r, c) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                    h[(2 * bi + r) * n + 2 * bj + c] = 2.0 * blk[(r, c)];
                }
            }
        }
        let active_set =
            GoldfarbIdnani::new(n, &h, config.qp_settings).map_err(MpcError::Weights)?;
        Ok(Self {
            np,
            ts,
            q: config.q,
            p: design.p(),
            solver: config.solver,
            input_set: design.u_tightened().halfplanes().collect(),
            input_change: config.input_change,
            braking: config.braking,
            start_outside: false,
            qp: QpBuffers {
                h,
                f: vec![0.0; n],
                rows: Rows::default(),
            },
            active_set,
            z: vec![0.0; n],
        })
    }

    /// Limits the change of the nominal input per period to `delta` (m/s) when the MPC has no
    /// limit yet (a leash under loss, `docs/protocol.md`); one it has is kept. False, and
    /// nothing changed, unless `delta` is a finite number > 0.
    pub fn limit_input_change(&mut self, delta: f64) -> bool {
        let ok = delta.is_finite() && delta > 0.0;
        if ok && self.input_change.is_none() {
            self.input_change = Some(delta);
        }
        ok
    }

    /// Horizon `Np`.
    pub fn horizon(&self) -> usize {
        self.np
    }

    /// Largest change of `v̄` per period and axis, if limited.
    pub fn input_change(&self) -> Option<f64> {
        self.input_change
    }

    /// Whether the next solves plan into a next cell, which the current nominal need not lie
    /// in (it lies in the current cell): the `l = 0` constraint `x0 ∈ X` is then left out.
    /// Braking plans always do.
    pub fn set_start_outside(&mut self, allowed: bool) {
        self.start_outside = allowed;
    }

    /// Builds the QP of (19) for the nominal start `x0`, the input applied last `v_prev` (it
    /// matters only with an [input change limit](MpcConfig::input_change)), the objective
    /// `x_obj`, the tightened state set `X` and the terminal set `X^λ`; `None` when it is
    /// trivially infeasible (empty sets, or `x0 ∉ X`, the `l = 0` constraint).
    pub fn build(
        &mut self,
        x0: Vec2,
        v_prev: Vec2,
        x_obj: Vec2,
        x_set: &ConvexPolygon,
        terminal: &ConvexPolygon,
    ) -> Option<DenseQp<'_>> {
        let mut rows = std::mem::take(&mut self.qp.rows);
        let filled = self.fill(x0, v_prev, x_obj, x_set, terminal, &mut rows);
        self.qp.rows = rows;
        if !filled {
            return None;
        }
        self.qp.problem(2 * self.np, &self.qp.rows)
    }

    /// Writes the QP data into the buffers; false when trivially infeasible.
    fn fill(
        &mut self,
        x0: Vec2,
        v_prev: Vec2,
        x_obj: Vec2,
        x_set: &ConvexPolygon,
        terminal: &ConvexPolygon,
        rows: &mut Rows,
    ) -> bool {
        // with braking plans the agent plans in its next cell, which its current nominal need
        // not lie in (it lies in the current one)
        let next = self.start_outside || (self.braking && self.input_change.is_some());
        let outside = !next && x_set.margin(x0) < -1e-9;
        if !x_set.is_full_dimensional() || terminal.is_empty() || outside {
            return false;
        }
        let (np, ts) = (self.np, self.ts);
        let n = 2 * np;
        let dx = x0 - x_obj;
        let qp = &mut self.qp;
        for i in 0..np {
            let w = self.q * ((np - 1 - i) as f64) + self.p;
            let fi = w * dx * (2.0 * ts);
            qp.f[2 * i] = fi.x;
            qp.f[2 * i + 1] = fi.y;
        }
        rows.g.clear();
        rows.b.clear();
        // x̄(k+l) = x0 + Ts Σ_{i<l} v̄_i ∈ X (l = 1..Np−1) and ∈ X^λ (l = Np)
        for l in 1..=np {
            let set = if l < np { x_set } else { terminal };
            let (g, b) = (&mut rows.g, &mut rows.b);
            let mut push = |hp: HalfPlane| {
                push_state_row(
                    g,
                    b,
                    n,
                    l,
                    ts,
                    hp.normal(),
                    hp.offset() - hp.normal().dot(&x0),
                )
            };
            if set.is_full_dimensional() {
                set.halfplanes().for_each(&mut push);
            } else {
                // a degenerate terminal set (a point or segment): two-sided rows
                degenerate_rows(set).into_iter().for_each(&mut push);
            }
        }
        for l in 0..np {
            for hp in &self.input_set {
                let start = rows.g.len();
                rows.g.resize(start + n, 0.0);
                rows.g[start + 2 * l] = hp.normal().x;
                rows.g[start + 2 * l + 1] = hp.normal().y;
                rows.b.push(hp.offset());
            }
        }
        if let Some(delta) = self.input_change {
            let changes = if self.braking { np } else { 1 };
            push_change_rows(&mut rows.g, &mut rows.b, np, changes, v_prev, delta);
            if self.braking {
                push_rest_rows(&mut rows.g, &mut rows.b, np, delta);
            }
        }
        true
    }

    /// Solves (19) (arguments as for [`build`](Self::build)); on success writes the optimal
    /// nominal inputs into `plan` (Np entries). A trivially infeasible problem is
    /// [`QpStatus::Infeasible`] after no iteration.
    pub fn solve(
        &mut self,
        x0: Vec2,
        v_prev: Vec2,
        x_obj: Vec2,
        x_set: &ConvexPolygon,
        terminal: &ConvexPolygon,
        plan: &mut Vec<Vec2>,
    ) -> QpSolution {
        let infeasible = QpSolution {
            status: QpStatus::Infeasible,
            iterations: 0,
        };
        let failed = QpSolution {
            status: QpStatus::NumericalError,
            iterations: 0,
        };
        let result = ROWS.with_borrow_mut(|rows| {
            if !self.fill(x0, v_prev, x_obj, x_set, terminal, rows) {
                return Ok(infeasible);
            }
            let Some(qp) = self.qp.problem(2 * self.np, rows) else {
                return Ok(failed);
            };
            match self.solver {
                QpSolverKind::ActiveSet => self.active_set.solve(&qp, &mut self.z),
                #[cfg(feature = "clarabel")]
                QpSolverKind::Clarabel => crate::qp::solve_with_clarabel(&qp, &mut self.z),
            }
        });
        // the buffers were sized from the same n: a dimension error cannot happen here
        let mut solution = result.unwrap_or(failed);
        if solution.status == QpStatus::Optimal {
            if self.z.iter().all(|v| v.is_finite()) {
                plan.clear();
                plan.extend(self.z.chunks(2).map(|c| Vec2::new(c[0], c[1])));
            } else {
                solution.status = QpStatus::NumericalError;
            }
        }
        solution
    }

    /// The tightened input set `U ⊖ K S` as half-planes.
    pub fn input_set(&self) -> &[HalfPlane] {
        &self.input_set
    }
}

impl QpBuffers {
    /// The QP over the buffers, `n` variables.
    fn problem<'a>(&'a self, n: usize, rows: &'a Rows) -> Option<DenseQp<'a>> {
        DenseQp::new(n, rows.b.len(), &self.h, &self.f, &rows.g, &rows.b).ok()
    }
}

fn push_state_row(
    g: &mut Vec<f64>,
    b: &mut Vec<f64>,
    n: usize,
    l: usize,
    ts: f64,
    normal: Vec2,
    rhs: f64,
) {
    let start = g.len();
    g.resize(start + n, 0.0);
    for i in 0..l {
        g[start + 2 * i] = ts * normal.x;
        g[start + 2 * i + 1] = ts * normal.y;
    }
    b.push(rhs);
}

/// `±(v̄_l − v̄_{l−1})_axis ≤ δ` for the first `changes` inputs, `v̄_{−1} = v_prev`: 4 rows
/// each. With one, only the input applied is limited (the later ones are re-planned each period
/// from the input applied, and the plan-tail fallback checks its own).
fn push_change_rows(
    g: &mut Vec<f64>,
    b: &mut Vec<f64>,
    np: usize,
    changes: usize,
    v_prev: Vec2,
    delta: f64,
) {
    let n = 2 * np;
    for l in 0..changes.min(np) {
        for axis in 0..2 {
            for sign in [1.0, -1.0] {
                let start = g.len();
                g.resize(start + n, 0.0);
                g[start + 2 * l + axis] = sign;
                if l == 0 {
                    b.push(delta + sign * v_prev[axis]);
                } else {
                    g[start + 2 * (l - 1) + axis] = -sign;
                    b.push(delta);
                }
            }
        }
    }
}

/// `±(v̄_{Np−1})_axis ≤ δ`: the plan ends where one more change stops the nominal.
fn push_rest_rows(g: &mut Vec<f64>, b: &mut Vec<f64>, np: usize, delta: f64) {
    let n = 2 * np;
    for axis in 0..2 {
        for sign in [1.0, -1.0] {
            let start = g.len();
            g.resize(start + n, 0.0);
            g[start + 2 * (np - 1) + axis] = sign;
            b.push(delta);
        }
    }
}

/// Half-planes whose intersection is a point or a segment.
fn degenerate_rows(set: &ConvexPolygon) -> Vec<HalfPlane> {
    let v = set.vertices();
    let mut rows = Vec::new();
    let (a, b) = (v[0], *v.last().unwrap_or(&v[0]));
    let dir = if (b - a).norm() > 0.0 {
        (b - a).normalize()
    } else {
        Vec2::new(1.0, 0.0)
    };
    let nrm = Vec2::new(-dir.y, dir.x);
    for (d, p, q) in [(nrm, a, a), (dir, b, a)] {
        rows.push(HalfPlane::from_unit(d, d.dot(&p)));
        rows.push(HalfPlane::from_unit(-d, -d.dot(&q)));
    }
    rows
}
