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

use super::{DenseQp, QpStatus};

const EPS: f64 = 1e-14;

/// Reusable solver state: the factor of a constant Hessian and the work buffers.
#[derive(Debug, Clone, Default)]
pub struct GoldfarbIdnani {
    n: usize,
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
    /// Iterations of the last solve.
    pub iterations: usize,
}

impl GoldfarbIdnani {
    /// Factors the Hessian (n×n, row-major). Returns `None` when it is not positive definite.
    pub fn new(n: usize, h: &[f64]) -> Option<Self> {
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
                        return None;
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
        Some(Self {
            n,
            j0,
            ..Self::default()
        })
    }

    /// Forgets the warm-start active set.
    pub fn reset_warm_start(&mut self) {
        self.prev_active.clear();
    }

    /// Solves `min ½ zᵀHz + fᵀz s.t. G z <= b` (H the factored Hessian) into `x`.
    pub fn solve(&mut self, qp: &DenseQp, x: &mut [f64]) -> QpStatus {
        debug_assert_eq!(qp.n, self.n);
        self.ensure(qp.m);
        if self.prev_active.iter().any(|&i| i >= qp.m) {
            self.prev_active.clear();
        }
        let warm = !self.prev_active.is_empty();
        let mut status = self.run(qp, x, warm);
        if status == QpStatus::Failed && warm {
            status = self.run(qp, x, false);
        }
        self.prev_active.clear();
        if status == QpStatus::Optimal {
            self.prev_active.extend_from_slice(&self.active);
        }
        status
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
        let row = &qp.g[i * qp.n..(i + 1) * qp.n];
        qp.b[i] - row.iter().zip(x).map(|(a, b)| a * b).sum::<f64>()
    }

    fn run(&mut self, qp: &DenseQp, x: &mut [f64], warm: bool) -> QpStatus {
        let (n, m) = (self.n, qp.m);
        self.j.copy_from_slice(&self.j0);
        self.r.iter_mut().for_each(|v| *v = 0.0);
        self.active.clear();
        self.is_active.iter_mut().for_each(|v| *v = false);
        let mut r_norm = 1.0;
        // unconstrained minimum x = −H⁻¹ f = −J0 J0ᵀ f
        for i in 0..n {
            self.d[i] = (0..n).map(|k| self.j0[k * n + i] * qp.f[k]).sum();
        }
        for i in 0..n {
            x[i] = -(0..n).map(|k| self.j0[i * n + k] * self.d[k]).sum::<f64>();
        }
        if warm {
            // re-impose the previous active set as equalities
            let prev = std::mem::take(&mut self.prev_active);
            let mut ok = true;
            for &ip in &prev {
                if !self.force_add(qp, ip, x, &mut r_norm) {
                    ok = false;
                    break;
                }
            }
            self.prev_active = prev;
            let q = self.active.len();
            if !ok || self.u[..q].iter().any(|&u| u < 0.0) {
                return QpStatus::Failed; // caller restarts cold
            }
        }
        let max_iter = 50 * (n + m) + 100;
        self.iterations = 0;
        // the constraint being added in an unfinished (partial or dual) step
        let mut pending: Option<usize> = None;
        loop {
            self.iterations += 1;
            if self.iterations > max_iter {
                return QpStatus::Failed;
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
                        let row_norm = 1.0 + qp.b[i].abs();
                        if s < worst && s < -1e-12 * scale * row_norm {
                            worst = s;
                            pick = Some(i);
                        }
                    }
                    let Some(ip) = pick else {
                        return QpStatus::Optimal;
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
                if self.rv[k] > EPS {
                    let t = self.u[k] / self.rv[k];
                    if t < t1 {
                        t1 = t;
                        drop = Some(k);
                    }
                }
            }
            let t2 = if self.z.iter().map(|v| v * v).sum::<f64>() > EPS {
                -self.s[ip] / znp
            } else {
                f64::INFINITY
            };
            let t = t1.min(t2);
            if t == f64::INFINITY {
                return QpStatus::Infeasible;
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
                    return QpStatus::Failed;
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
        if znp.abs() <= EPS {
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
        let row = &qp.g[ip * n..(ip + 1) * n];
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
            let (mut cc, mut ss) = (self.d[jj - 1], self.d[jj]);
            let h = cc.hypot(ss);
            if h == 0.0 {
                continue;
            }
            self.d[jj] = 0.0;
            ss /= h;
            cc /= h;
            if cc < 0.0 {
                cc = -cc;
                ss = -ss;
                self.d[jj - 1] = -h;
            } else {
                self.d[jj - 1] = h;
            }
            let xny = ss / (1.0 + cc);
            for k in 0..n {
                let t1 = self.j[k * n + jj - 1];
                let t2 = self.j[k * n + jj];
                let a = t1 * cc + t2 * ss;
                self.j[k * n + jj - 1] = a;
                self.j[k * n + jj] = xny * (t1 + a) - t2;
            }
        }
        for i in 0..=q {
            self.r[i * n + q] = self.d[i];
        }
        if self.d[q].abs() <= EPS * *r_norm {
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
            let (mut cc, mut ss) = (self.r[jj * n + jj], self.r[(jj + 1) * n + jj]);
            let h = cc.hypot(ss);
            if h == 0.0 {
                continue;
            }
            cc /= h;
            ss /= h;
            self.r[(jj + 1) * n + jj] = 0.0;
            if cc < 0.0 {
                self.r[jj * n + jj] = -h;
                cc = -cc;
                ss = -ss;
            } else {
                self.r[jj * n + jj] = h;
            }
            let xny = ss / (1.0 + cc);
            for c in jj + 1..q {
                let t1 = self.r[jj * n + c];
                let t2 = self.r[(jj + 1) * n + c];
                let a = t1 * cc + t2 * ss;
                self.r[jj * n + c] = a;
                self.r[(jj + 1) * n + c] = xny * (t1 + a) - t2;
            }
            for row in 0..n {
                let t1 = self.j[row * n + jj];
                let t2 = self.j[row * n + jj + 1];
                let a = t1 * cc + t2 * ss;
                self.j[row * n + jj] = a;
                self.j[row * n + jj + 1] = xny * (a + t1) - t2;
            }
        }
    }
}
