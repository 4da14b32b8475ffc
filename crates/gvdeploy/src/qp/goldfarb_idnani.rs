//! The dual active-set method of Goldfarb and Idnani (Math. Programming 27, 1983) for strictly
//! convex QPs, in the numerically stable form with the factors `J = L⁻ᵀ Q` and `R` updated by
//! Givens rotations (as in Powell's and Di Gaspero's QuadProg++ implementations).
//!
//! Written here because the MPC (19) is a tiny dense QP (10 variables, ~100 inequalities) solved
//! every step by every agent with a *constant* Hessian: the Cholesky factor is computed once, no
//! sparse machinery is needed, and nothing is allocated per solve. No permissively licensed Rust
//! crate offers a dense active-set QP with those properties.
//!
//! Warm start: the active set of the previous solve is re-imposed first (as equalities); if the
//! resulting multipliers are all non-negative the dual iteration continues from there, which
//! after a shift of the horizon is usually the optimum already. Otherwise it starts cold from the
//! unconstrained minimum.

// Index loops mirror the algorithm's matrix notation (J, R, d, z): clearer than iterators here.
#![allow(clippy::needless_range_loop)]

use super::givens::Givens;
use super::problem::check_len;
use super::{DenseQp, QpError, QpSettings, QpSolution, QpStatus};

/// Reusable solver state: the factor of a constant Hessian and the work buffers.
#[derive(Debug, Clone, Default)]
pub struct GoldfarbIdnani {
    n: usize,
    settings: QpSettings,
    /// `L⁻ᵀ` of the Hessian `H = L Lᵀ`, row-major n×n.
    j0: Vec<f64>,
    j: Vec<f64>,
    r: Vec<f64>,
    d: Vec<f64>,
    z: Vec<f64>,
    rv: Vec<f64>,
    u: Vec<f64>,
    active: Vec<usize>,
    is_active: Vec<bool>,
    s: Vec<f64>,
    prev_active: Vec<usize>,
    iterations: usize,
}

impl GoldfarbIdnani {
    /// Factors the Hessian (n×n, row-major); an error when its length is not `n²` or it is not
    /// positive definite.
    pub fn new(n: usize, h: &[f64], settings: QpSettings) -> Result<Self, QpError> {
        if n == 0 {
            return Err(QpError::NoVariables);
        }
        check_len("H", h.len(), n * n)?;
        // Cholesky H = L Lᵀ
        let mut l = vec![0.0; n * n];
        for i in 0..n {
            for k in 0..=i {
                let mut sum = h[i * n + k];
                for p in 0..k {
                    sum -= l[i * n + p] * l[k * n + p];
                }
                if i == k {
                    if sum <= 0.0 || !sum.is_finite() {
                        return Err(QpError::NotPositiveDefinite { pivot: i });
                    }
                    l[i * n + i] = sum.sqrt();
                } else {
                    l[i * n + k] = sum / l[k * n + k];
                }
            }
        }
        // J0 = L⁻ᵀ: solve Lᵀ J0 = I column by column (J0 upper triangular)
        let mut j0 = vec![0.0; n * n];
        for c in 0..n {
            for i in (0..n).rev() {
                let mut sum = if i == c { 1.0 } else { 0.0 };
                for p in i + 1..n {
                    sum -= l[p * n + i] * j0[p * n + c];
                }
                j0[i * n + c] = sum / l[i * n + i];
            }
        }
        Ok(Self {
            n,
            settings,
            j0,
            ..Self::default()
        })
    }

    /// The settings it solves with.
    pub fn settings(&self) -> &QpSettings {
        &self.settings
    }

    /// Solves `min ½ zᵀHz + fᵀz s.t. G z <= b` (H the factored Hessian, `qp.h()` is not read)
    /// into `x`; an error when `qp` or `x` does not have the factored Hessian's `n` variables.
    pub fn solve(&mut self, qp: &DenseQp, x: &mut [f64]) -> Result<QpSolution, QpError> {
        check_len("f", qp.n(), self.n)?;
        check_len("z", x.len(), self.n)?;
        self.ensure(qp.m());
        if !self.settings.warm_start || self.prev_active.iter().any(|&i| i >= qp.m()) {
            self.prev_active.clear();
        }
        let warm = !self.prev_active.is_empty();
        let mut status = self.run(qp, x, warm);
        let mut iterations = self.iterations;
        // any breakdown from the warm start is retried cold
        if warm
            && status != Run::Done(QpStatus::Optimal)
            && status != Run::Done(QpStatus::Infeasible)
        {
            status = self.run(qp, x, false);
            iterations += self.iterations;
        }
        self.prev_active.clear();
        let status = match status {
            Run::Done(QpStatus::Optimal) if x.iter().any(|v| !v.is_finite()) => {
                QpStatus::NumericalError
            }
            Run::Done(status) => status,
            Run::WarmStartRejected => QpStatus::NumericalError,
        };
        if status == QpStatus::Optimal {
            self.prev_active.extend_from_slice(&self.active);
        }
        Ok(QpSolution { status, iterations })
    }

    /// The 0-based rows active at the last optimal solution.
    pub fn active_set(&self) -> &[usize] {
        &self.prev_active
    }

    fn ensure(&mut self, m: usize) {
        let n = self.n;
        self.j.resize(n * n, 0.0);
        self.r.resize(n * n, 0.0);
        self.d.resize(n, 0.0);
        self.z.resize(n, 0.0);
        self.rv.resize(n + 1, 0.0);
        self.u.resize(n + 1, 0.0);
        self.is_active.resize(m, false);
        self.s.resize(m, 0.0);
        self.active.reserve(n + 1);
    }

    /// `s_i = b_i − g_iᵀ x` (>= 0 when satisfied).
    #[inline]
    fn slack(qp: &DenseQp, i: usize, x: &[f64]) -> f64 {
        qp.b()[i] - qp.row(i).iter().zip(x).map(|(a, b)| a * b).sum::<f64>()
    }

    fn run(&mut self, qp: &DenseQp, x: &mut [f64], warm: bool) -> Run {
        let (n, m) = (self.n, qp.m());
        let eps = self.settings.pivot_tol;
        self.iterations = 0;
        self.j.copy_from_slice(&self.j0);
        self.r.iter_mut().for_each(|v| *v = 0.0);
        self.active.clear();
        self.is_active.iter_mut().for_each(|v| *v = false);
        let mut r_norm = 1.0;
        // unconstrained minimum x = −H⁻¹ f = −J0 J0ᵀ f
        for i in 0..n {
            self.d[i] = (0..n).map(|k| self.j0[k * n + i] * qp.f()[k]).sum();
        }
        for i in 0..n {
            x[i] = -(0..n).map(|k| self.j0[i * n + k] * self.d[k]).sum::<f64>();
        }
        if warm {
            // re-impose the previous active set as equalities
            // (force_add leaves prev_active alone: index it rather than borrow it)
            let mut ok = true;
            for k in 0..self.prev_active.len() {
                let ip = self.prev_active[k];
                if !self.force_add(qp, ip, x, &mut r_norm) {
                    ok = false;
                    break;
                }
            }
            let q = self.active.len();
            if !ok || self.u[..q].iter().any(|&u| u < 0.0) {
                return Run::WarmStartRejected; // caller restarts cold
            }
        }
        let max_iter = self.settings.max_iter_per_row * (n + m) + 100;
        // the constraint being added in an unfinished (partial or dual) step
        let mut pending: Option<usize> = None;
        loop {
            self.iterations += 1;
            if self.iterations > max_iter {
                return Run::Done(QpStatus::MaxIterations);
            }
            let ip = match pending {
                Some(ip) => ip,
                None => {
                    // step 1: the most violated inactive constraint
                    let mut worst = 0.0;
                    let mut pick = None;
                    let scale = 1.0 + x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                    for i in 0..m {
                        if self.is_active[i] {
                            continue;
                        }
                        let s = Self::slack(qp, i, x);
                        self.s[i] = s;
                        let row_norm = 1.0 + qp.b()[i].abs();
                        if s < worst && s < -self.settings.violation_tol * scale * row_norm {
                            worst = s;
                            pick = Some(i);
                        }
                    }
                    let Some(ip) = pick else {
                        return Run::Done(QpStatus::Optimal);
                    };
                    let q = self.active.len();
                    self.u[q] = 0.0;
                    ip
                }
            };
            // step 2: directions for the normal n_p = −g_ip (constraint n_pᵀx + b ≥ 0)
            let q = self.active.len();
            let znp = self.directions(qp, ip, q);
            // step lengths
            let mut t1 = f64::INFINITY;
            let mut drop = None;
            for k in 0..q {
                if self.rv[k] > eps {
                    let t = self.u[k] / self.rv[k];
                    if t < t1 {
                        t1 = t;
                        drop = Some(k);
                    }
                }
            }
            let t2 = if self.z.iter().map(|v| v * v).sum::<f64>() > eps {
                -self.s[ip] / znp
            } else {
                f64::INFINITY
            };
            let t = t1.min(t2);
            if t == f64::INFINITY {
                return Run::Done(QpStatus::Infeasible);
            }
            if t2 == f64::INFINITY {
                // dual step only
                for k in 0..q {
                    self.u[k] -= t * self.rv[k];
                }
                self.u[q] += t;
                if let Some(k) = drop {
                    self.delete(k);
                }
                pending = Some(ip);
                continue;
            }
            for k in 0..n {
                x[k] += t * self.z[k];
            }
            for k in 0..q {
                self.u[k] -= t * self.rv[k];
            }
            self.u[q] += t;
            if t == t2 {
                // full step: add the constraint
                let uq = self.u[q];
                if !self.add(&mut r_norm) {
                    // numerically dependent on the active set: cannot happen with a non-zero
                    // primal step in exact arithmetic; give up and let the caller decide
                    return Run::Done(QpStatus::NumericalError);
                }
                self.active.push(ip);
                self.u[self.active.len() - 1] = uq;
                self.is_active[ip] = true;
                pending = None;
            } else {
                // partial step: drop the blocking constraint and go on with ip
                if let Some(k) = drop {
                    self.delete(k);
                }
                self.s[ip] = Self::slack(qp, ip, x);
                pending = Some(ip);
            }
        }
    }

    /// Adds constraint `ip` as an equality with a full primal step (warm start).
    fn force_add(&mut self, qp: &DenseQp, ip: usize, x: &mut [f64], r_norm: &mut f64) -> bool {
        let n = self.n;
        let q = self.active.len();
        let znp = self.directions(qp, ip, q);
        if znp.abs() <= self.settings.pivot_tol {
            return false;
        }
        let t = -Self::slack(qp, ip, x) / znp;
        for k in 0..n {
            x[k] += t * self.z[k];
        }
        for k in 0..q {
            self.u[k] -= t * self.rv[k];
        }
        let uq = t;
        if !self.add(r_norm) {
            return false;
        }
        self.active.push(ip);
        self.u[q] = uq;
        self.is_active[ip] = true;
        true
    }

    /// For constraint `ip` (normal `n_p = −g_ip`) with `q` active: `d = Jᵀ n_p`, the primal
    /// direction `z` and the dual direction `r`; returns `zᵀ n_p`.
    fn directions(&mut self, qp: &DenseQp, ip: usize, q: usize) -> f64 {
        let n = self.n;
        let row = qp.row(ip);
        for i in 0..n {
            self.d[i] = -(0..n).map(|k| self.j[k * n + i] * row[k]).sum::<f64>();
        }
        self.primal_direction(q);
        self.dual_direction(q);
        -(0..n).map(|k| self.z[k] * row[k]).sum::<f64>()
    }

    /// `z = J[:, q..] d[q..]`.
    fn primal_direction(&mut self, q: usize) {
        let n = self.n;
        for i in 0..n {
            self.z[i] = (q..n).map(|k| self.j[i * n + k] * self.d[k]).sum();
        }
    }

    /// `r = R[..q, ..q]⁻¹ d[..q]` by back substitution.
    fn dual_direction(&mut self, q: usize) {
        let n = self.n;
        for i in (0..q).rev() {
            let mut sum = self.d[i];
            for k in i + 1..q {
                sum -= self.r[i * n + k] * self.rv[k];
            }
            self.rv[i] = sum / self.r[i * n + i];
        }
    }

    /// Updates `J` and `R` for a new active constraint with `d = Jᵀ n_p`; false when dependent.
    fn add(&mut self, r_norm: &mut f64) -> bool {
        let n = self.n;
        let q = self.active.len();
        if q >= n {
            return false;
        }
        for jj in (q + 1..n).rev() {
            let Some((rot, h)) = Givens::zeroing(self.d[jj - 1], self.d[jj]) else {
                continue;
            };
            self.d[jj - 1] = h;
            self.d[jj] = 0.0;
            self.rotate_j_columns(&rot, jj - 1);
        }
        for i in 0..=q {
            self.r[i * n + q] = self.d[i];
        }
        if self.d[q].abs() <= self.settings.pivot_tol * *r_norm {
            for i in 0..=q {
                self.r[i * n + q] = 0.0;
            }
            return false;
        }
        *r_norm = r_norm.max(self.d[q].abs());
        true
    }

    /// Removes the active constraint at position `k` (its multiplier with it), restoring the
    /// triangular `R` by Givens rotations; the pending multiplier `u[q]` shifts down with it.
    fn delete(&mut self, k: usize) {
        let n = self.n;
        let q = self.active.len();
        let removed = self.active.remove(k);
        self.is_active[removed] = false;
        for i in k..q {
            self.u[i] = self.u[i + 1];
        }
        for i in k..q - 1 {
            for row in 0..n {
                self.r[row * n + i] = self.r[row * n + i + 1];
            }
        }
        for row in 0..n {
            self.r[row * n + q - 1] = 0.0;
        }
        let q = q - 1;
        for jj in k..q {
            let Some((rot, h)) = Givens::zeroing(self.r[jj * n + jj], self.r[(jj + 1) * n + jj])
            else {
                continue;
            };
            self.r[jj * n + jj] = h;
            self.r[(jj + 1) * n + jj] = 0.0;
            for c in jj + 1..q {
                let (top, bottom) = pair_mut(&mut self.r, jj * n + c, (jj + 1) * n + c);
                rot.apply(top, bottom);
            }
            self.rotate_j_columns(&rot, jj);
        }
    }

    /// Rotates columns `c` and `c + 1` of `J`.
    fn rotate_j_columns(&mut self, rot: &Givens, c: usize) {
        let n = self.n;
        for row in 0..n {
            let (left, right) = pair_mut(&mut self.j, row * n + c, row * n + c + 1);
            rot.apply(left, right);
        }
    }
}

/// How one pass of the dual iteration ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Run {
    Done(QpStatus),
    /// The previous active set does not fit this problem: start cold.
    WarmStartRejected,
}

/// Two distinct entries of a slice, mutably (`i < j`).
#[inline]
fn pair_mut(v: &mut [f64], i: usize, j: usize) -> (&mut f64, &mut f64) {
    let (a, b) = v.split_at_mut(j);
    (&mut a[i], &mut b[0])
}

#[cfg(test)]
mod tests;
