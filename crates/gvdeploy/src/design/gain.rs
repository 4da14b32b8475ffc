//! The tube gain `K` of Limon, Alvarado, Alamo and Camacho (Section III), from LMIs solved with
//! Clarabel's semidefinite cones.
//!
//! With the state constraint normalised as `h_kᵀx <= 1` and the input constraint as `g_kᵀv <= 1`,
//! find `M = Mᵀ ≻ 0`, `Y`, `γ` minimising `γ` subject to, for every vertex `w_j` of the
//! disturbance set and every row `h_k`, `g_k`:
//!
//! ```text
//! [[λM, 0, (AM+BY)ᵀ], [0, 1−λ, w_jᵀ], [AM+BY, w_j, M]] ⪰ 0   (E robustly invariant, contraction λ)
//! [[ρ², g_kᵀY], [Yᵀg_k, M]] ⪰ 0                              (K E ⊆ ρ U)
//! [[γ, h_kᵀM], [M h_k, M]] ⪰ 0                               (E ⊆ √γ · state constraint)
//! ```
//!
//! with `E = { e : eᵀM⁻¹e <= 1 }` and `K = Y M⁻¹`.

use super::{DesignError, DesignParam};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{DMatrix, DVector};

/// The data of the gain design.
#[derive(Debug, Clone, PartialEq)]
pub struct GainProblem {
    /// The error dynamics' `A` (n×n).
    pub a: DMatrix<f64>,
    /// The error dynamics' `B` (n×m).
    pub b: DMatrix<f64>,
    /// Contraction rate of the invariant ellipsoid, in (0, 1).
    pub lambda: f64,
    /// Share of the input set the tube's feedback may use, > 0.
    pub rho: f64,
    /// Vertices of the disturbance polytope.
    pub disturbance_vertices: Vec<DVector<f64>>,
    /// Rows `h_k` of the normalised state constraint `h_kᵀ x <= 1`.
    pub state_rows: Vec<DVector<f64>>,
    /// Rows `g_k` of the normalised input constraint `g_kᵀ v <= 1`.
    pub input_rows: Vec<DVector<f64>>,
}

/// The designed gain and its certificate.
#[derive(Debug, Clone, PartialEq)]
pub struct TubeGain {
    /// `K = Y M⁻¹`.
    pub k: DMatrix<f64>,
    /// The ellipsoid's matrix `M` (E = { e : eᵀM⁻¹e <= 1 }).
    pub m: DMatrix<f64>,
    /// The optimal `γ`.
    pub gamma: f64,
}

/// An affine symmetric matrix `F(x) = F0 + Σ x_k F_k`, upper triangle stored.
struct AffineSym {
    d: usize,
    constant: Vec<f64>,
    terms: Vec<Vec<(usize, f64)>>,
}

impl AffineSym {
    fn new(d: usize) -> Self {
        Self {
            d,
            constant: vec![0.0; d * d],
            terms: vec![Vec::new(); d * d],
        }
    }
    fn at(&self, r: usize, c: usize) -> usize {
        let (r, c) = if r <= c { (r, c) } else { (c, r) };
        c * self.d + r
    }
    fn add_const(&mut self, r: usize, c: usize, v: f64) {
        let i = self.at(r, c);
        self.constant[i] += v;
    }
    /// Adds `coeff · M` on the diagonal block starting at `off` (M symmetric n×n, entry (i, j)
    /// the variable `var(i, j)`).
    fn add_m_block(
        &mut self,
        off: usize,
        n: usize,
        var: impl Fn(usize, usize) -> usize,
        coeff: f64,
    ) {
        for i in 0..n {
            for j in i..n {
                self.add_var(off + i, off + j, var(i, j), coeff);
            }
        }
    }
    fn add_var(&mut self, r: usize, c: usize, var: usize, coeff: f64) {
        if coeff != 0.0 {
            let i = self.at(r, c);
            self.terms[i].push((var, coeff));
        }
    }
    /// Appends the rows of `s = svec(F(x)) = b − A x` (Clarabel's scaled upper triangle, column
    /// by column, off-diagonals times √2).
    fn push_rows(&self, rows: &mut Vec<Vec<(usize, f64)>>, b: &mut Vec<f64>) {
        for c in 0..self.d {
            for r in 0..=c {
                let scale = if r == c {
                    1.0
                } else {
                    std::f64::consts::SQRT_2
                };
                let i = c * self.d + r;
                b.push(scale * self.constant[i]);
                rows.push(
                    self.terms[i]
                        .iter()
                        .map(|&(v, k)| (v, -scale * k))
                        .collect(),
                );
            }
        }
    }
}

/// Solves the LMIs; [`DesignError::LmiInfeasible`] names `ρ` and `λ` when there is no solution.
pub fn tube_gain(p: &GainProblem) -> Result<TubeGain, DesignError> {
    let n = p.a.nrows();
    let m = p.b.ncols();
    crate::riccati::check_shapes(&[("A", &p.a, n, n), ("B", &p.b, n, m)])?;
    if !(p.lambda > 0.0 && p.lambda < 1.0) {
        return Err(DesignError::OutOfRange {
            param: DesignParam::GainLambda,
            value: p.lambda,
            allowed: "0 < lambda < 1",
        });
    }
    if !(p.rho > 0.0 && p.rho.is_finite()) {
        return Err(DesignError::OutOfRange {
            param: DesignParam::GainRho,
            value: p.rho,
            allowed: "a finite number > 0",
        });
    }
    let n_m = n * (n + 1) / 2;
    let m_var = |i: usize, j: usize| {
        let (i, j) = if i <= j { (i, j) } else { (j, i) };
        j * (j + 1) / 2 + i
    };
    let y_var = |r: usize, c: usize| n_m + c * m + r;
    let gamma = n_m + m * n;
    let n_vars = gamma + 1;

    let mut lmis: Vec<AffineSym> = Vec::new();
    for w in &p.disturbance_vertices {
        let mut f = AffineSym::new(2 * n + 1);
        f.add_m_block(0, n, m_var, p.lambda);
        f.add_m_block(n + 1, n, m_var, 1.0);
        f.add_const(n, n, 1.0 - p.lambda);
        for j in 0..n {
            f.add_const(n, n + 1 + j, w[j]);
            // entry (i, n+1+j) = (AM + BY)_{j i}
            for i in 0..n {
                for k in 0..n {
                    f.add_var(i, n + 1 + j, m_var(k, i), p.a[(j, k)]);
                }
                for l in 0..m {
                    f.add_var(i, n + 1 + j, y_var(l, i), p.b[(j, l)]);
                }
            }
        }
        lmis.push(f);
    }
    for g in &p.input_rows {
        let mut f = AffineSym::new(n + 1);
        f.add_const(0, 0, p.rho * p.rho);
        for j in 0..n {
            for l in 0..m {
                f.add_var(0, 1 + j, y_var(l, j), g[l]);
            }
        }
        f.add_m_block(1, n, m_var, 1.0);
        lmis.push(f);
    }
    for h in &p.state_rows {
        let mut f = AffineSym::new(n + 1);
        f.add_var(0, 0, gamma, 1.0);
        for j in 0..n {
            for l in 0..n {
                f.add_var(0, 1 + j, m_var(l, j), h[l]);
            }
        }
        f.add_m_block(1, n, m_var, 1.0);
        lmis.push(f);
    }

    let mut rows = Vec::new();
    let mut b = Vec::new();
    let mut cones = Vec::new();
    for f in &lmis {
        f.push_rows(&mut rows, &mut b);
        cones.push(SupportedConeT::PSDTriangleConeT(f.d));
    }
    let a_mat = csc_from_rows(&rows, n_vars);
    let p_mat = CscMatrix::zeros((n_vars, n_vars));
    let mut q = vec![0.0; n_vars];
    q[gamma] = 1.0;
    let settings = DefaultSettings {
        verbose: false,
        max_iter: 500,
        ..DefaultSettings::default()
    };
    crate::blas::single_threaded();
    let mut solver = DefaultSolver::new(&p_mat, &q, &a_mat, &b, &cones, settings)
        .map_err(DesignError::Solver)?;
    solver.solve();
    let infeasible = || DesignError::LmiInfeasible {
        rho: p.rho,
        lambda: p.lambda,
        rho_min: None,
    };
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            return Err(infeasible())
        }
        status => return Err(DesignError::SolverStopped { status }),
    }
    let x = &solver.solution.x;
    let mm = DMatrix::from_fn(n, n, |i, j| x[m_var(i, j)]);
    let y = DMatrix::from_fn(m, n, |r, c| x[y_var(r, c)]);
    let m_inv = mm.clone().try_inverse().ok_or_else(infeasible)?;
    let k = &y * m_inv;
    if k.iter().any(|v| !v.is_finite()) {
        return Err(infeasible());
    }
    Ok(TubeGain {
        k,
        m: mm,
        gamma: x[gamma],
    })
}

fn csc_from_rows(rows: &[Vec<(usize, f64)>], n_cols: usize) -> CscMatrix<f64> {
    let mut cols: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n_cols];
    for (r, row) in rows.iter().enumerate() {
        for &(c, v) in row {
            cols[c].push((r, v));
        }
    }
    let mut colptr = Vec::with_capacity(n_cols + 1);
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    colptr.push(0);
    for col in &mut cols {
        col.sort_by_key(|&(r, _)| r);
        // merge duplicates
        let mut last: Option<usize> = None;
        for &(r, v) in col.iter() {
            if last == Some(r) {
                if let Some(z) = nzval.last_mut() {
                    *z += v;
                }
            } else {
                rowval.push(r);
                nzval.push(v);
                last = Some(r);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows.len(), n_cols, colptr, rowval, nzval)
}
