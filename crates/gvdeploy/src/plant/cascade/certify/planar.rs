//! The horizontal cascade at 1 ms, periodic with `Ts`, and its worst-case gains.
//!
//! State `w` (14): per axis `[e, v, tilt, rate]` (x: `[e_x, vx, θ, ωy]`, y: `[e_y, vy, φ, ωx]`),
//! then `ê` (2), `v̄` (2), the held reference `v̄ + K ê` (2). At the start of a period the map
//! `J` takes the new input and updates the observer:
//!
//! ```text
//! v̄ ← v̄ + Δ,   ref ← v̄ + K ê,   ê ← (I + Ts K − L) ê + L e + L r      (11), (12) minus x̄
//! ```
//!
//! then `N = Ts / Ts'` inner steps `M` hold the reference: the 1 ms ZOH of the rigid body with
//! the LQR (28), `e` measured from the interpolated nominal (`e ← … − Ts' v̄`).

use super::abs_hold;
use crate::plant::quadrotor::{zero_order_hold, InnerLoopGains, QuadrotorParams};
use nalgebra::{DMatrix, Matrix2, SMatrix, SVector};

pub(super) const N: usize = 14;
/// Outputs: `e_x, e_y, θ, φ, ωy, ωx`, the four duties (horizontal part), their sum,
/// `vx − v̄x, vy − v̄y`.
pub(super) const OUTS: usize = 13;
type Square = SMatrix<f64, N, N>;
type Vector = SVector<f64, N>;
type Output = SMatrix<f64, OUTS, N>;
type Values = SVector<f64, OUTS>;

const E: usize = 0;
const TILT: usize = 2;
const RATE: usize = 4;
const DUTY: usize = 6;
const DUTY_SUM: usize = 10;
const VDEV: usize = 11;
const EST: usize = 8;
const NOMINAL: usize = 10;
const REF: usize = 12;

pub(in crate::plant::cascade) struct PlanarLoop {
    step: Square,
    start: Square,
    b_r: SMatrix<f64, N, 2>,
    b_d: SMatrix<f64, N, 2>,
    out: Output,
    /// Per axis: `∫ e^{|A| s} ds` of the rigid body's `[e, v, tilt, rate]`.
    inject: [SMatrix<f64, 4, 4>; 2],
    steps: usize,
}

/// The gains of the horizontal loop.
pub(super) struct PlanarGains {
    /// Per output: the worst case of the linear inputs (`r`, `Δ`, `e(0)`) together.
    linear: Values,
    /// Per axis: the part of `e`'s bound due to `r` and `e(0)`, and to `Δ`.
    pub(super) e_errors: [f64; 2],
    pub(super) e_change: [f64; 2],
    pub(super) error_gain: [[f64; 2]; 2],
    pub(super) change_gain: [[f64; 2]; 2],
    /// `|v − v̄|`'s linear bound per axis.
    pub(super) v_linear: [f64; 2],
    /// Per residual channel (x: `v̇x, θ̇, ω̇y`; y: `v̇y, φ̇, ω̇x`): the outputs' bound per unit.
    residual: [Values; 6],
}

/// The horizontal outputs with a residual bound added.
pub(super) struct PlanarBounds {
    /// Pitch θ, roll φ (total).
    pub(super) tilt: [f64; 2],
    /// ωy, ωx (total).
    pub(super) rate: [f64; 2],
    /// Horizontal duty parts per motor (total).
    pub(super) duty: [f64; 4],
    /// Their sum (total).
    pub(super) duty_sum: f64,
    /// The residual's part of `e` and of `v − v̄`.
    pub(super) e: [f64; 2],
    pub(super) v: [f64; 2],
}

/// One axis's inner loop at 1 ms: `(A_cl, B_cl)` on `[e, v, tilt, rate]` with the reference,
/// the duty rows `(−K̃, K_ref)`, and the continuous `A`.
struct Axis {
    a_cl: SMatrix<f64, 4, 4>,
    b_cl: SVector<f64, 4>,
    duty_state: SMatrix<f64, 4, 4>,
    duty_ref: SVector<f64, 4>,
    a: DMatrix<f64>,
}

fn axis(a3: &DMatrix<f64>, b3: &DMatrix<f64>, gain: &SMatrix<f64, 4, 3>, h: f64) -> Axis {
    let (a, b) = crate::plant::cascade::rigid_axis(a3, b3);
    let (ad, bd) = zero_order_hold(&a, &b, h);
    let mut k_tilde = SMatrix::<f64, 4, 4>::zeros();
    k_tilde.fixed_view_mut::<4, 3>(0, 1).copy_from(gain);
    let k_ref: SVector<f64, 4> = gain.column(0).into_owned();
    let ad = SMatrix::<f64, 4, 4>::from_fn(|i, j| ad[(i, j)]);
    let bd = SMatrix::<f64, 4, 4>::from_fn(|i, j| bd[(i, j)]);
    Axis {
        a_cl: ad - bd * k_tilde,
        b_cl: bd * k_ref,
        duty_state: -k_tilde,
        duty_ref: k_ref,
        a,
    }
}

impl PlanarLoop {
    pub(in crate::plant::cascade) fn new(
        p: &QuadrotorParams,
        gains: &InnerLoopGains,
        ts: f64,
        k: &Matrix2<f64>,
        l: &Matrix2<f64>,
    ) -> Self {
        let h = p.inner_dt;
        let steps = ((ts / h).round() as usize).max(1);
        let [pitch, roll, _, _] = p.subsystems();
        let axes = [
            axis(&pitch.0, &pitch.1, &gains.pitch, h),
            axis(&roll.0, &roll.1, &gains.roll, h),
        ];
        let mut step = Square::identity();
        let mut out = Output::zeros();
        for (i, ax) in axes.iter().enumerate() {
            let o = 4 * i;
            step.fixed_view_mut::<4, 4>(o, o).copy_from(&ax.a_cl);
            step.fixed_view_mut::<4, 1>(o, REF + i).copy_from(&ax.b_cl);
            step[(o, NOMINAL + i)] -= h;
            out[(E + i, o)] = 1.0;
            out[(TILT + i, o + 2)] = 1.0;
            out[(RATE + i, o + 3)] = 1.0;
            out[(VDEV + i, o + 1)] = 1.0;
            out[(VDEV + i, NOMINAL + i)] = -1.0;
            for m in 0..4 {
                for c in 0..4 {
                    out[(DUTY + m, o + c)] += ax.duty_state[(m, c)];
                }
                out[(DUTY + m, REF + i)] += ax.duty_ref[m];
            }
        }
        for c in 0..N {
            out[(DUTY_SUM, c)] = (0..4).map(|m| out[(DUTY + m, c)]).sum();
        }
        let mut start = Square::identity();
        let obs = Matrix2::identity() + k * ts - l;
        for i in 0..2 {
            start[(REF + i, REF + i)] = 0.0;
            start[(REF + i, NOMINAL + i)] = 1.0;
            for j in 0..2 {
                start[(REF + i, EST + j)] = k[(i, j)];
                start[(EST + i, EST + j)] = obs[(i, j)];
                start[(EST + i, 4 * j)] = l[(i, j)];
            }
        }
        let mut b_r = SMatrix::<f64, N, 2>::zeros();
        let mut b_d = SMatrix::<f64, N, 2>::zeros();
        for i in 0..2 {
            for j in 0..2 {
                b_r[(EST + i, j)] = l[(i, j)];
            }
            b_d[(NOMINAL + i, i)] = 1.0;
            b_d[(REF + i, i)] = 1.0;
        }
        let inject = axes
            .each_ref()
            .map(|ax| SMatrix::<f64, 4, 4>::from_fn(|i, j| abs_hold(&ax.a, h)[(i, j)]));
        Self {
            step,
            start,
            b_r,
            b_d,
            out,
            inject,
            steps,
        }
    }

    pub(in crate::plant::cascade) fn steps(&self) -> usize {
        self.steps
    }

    /// The period map `J M^N`, less the nominal input's states (an integrator of `Δ`, which
    /// nothing else feeds back into): the radius of the loop.
    pub(in crate::plant::cascade) fn spectral_radius(&self) -> f64 {
        let phi = self.start * self.step.pow(self.steps as u32);
        let keep: Vec<usize> = (0..N)
            .filter(|&i| i != NOMINAL && i != NOMINAL + 1)
            .collect();
        let m = DMatrix::from_fn(keep.len(), keep.len(), |i, j| phi[(keep[i], keep[j])]);
        crate::riccati::spectral_radius(&m)
    }

    /// The response of `e_axis` to a unit `r_axis` at period 0, per inner step of a period
    /// (`[phase][period]`), over `periods` periods.
    pub(in crate::plant::cascade) fn error_response(
        &self,
        axis: usize,
        periods: usize,
    ) -> Vec<Vec<f64>> {
        let n = self.steps;
        let mut rows = Vec::with_capacity(n);
        let mut power = Square::identity();
        for _ in 0..n {
            rows.push(self.out.row(E + axis) * power);
            power = self.step * power;
        }
        let period = self.start * power;
        let mut x: Vector = self.b_r.column(axis).into_owned();
        let mut h = vec![Vec::with_capacity(periods); n];
        for _ in 0..periods {
            for (j, row) in rows.iter().enumerate() {
                h[j].push((row * x)[0]);
            }
            x = period * x;
        }
        h
    }

    /// Follows the impulse responses for `periods` periods and sums them up.
    pub(super) fn gains(&self, periods: usize, a: [f64; 2], delta: [f64; 2]) -> PlanarGains {
        let n = self.steps;
        // C_j = O M^j: the outputs at inner step j of a period from the state after J
        let mut c = Vec::with_capacity(n);
        let mut power = Square::identity();
        let mut powers = Vec::with_capacity(n);
        for _ in 0..n {
            c.push(self.out * power);
            powers.push(power);
            power = self.step * power;
        }
        let period = self.start * power;
        // chains: r_x, r_y, Δ_x, Δ_y, e0_x, e0_y, then a unit state in each physical component
        let unit = |i: usize| Vector::from_fn(|r, _| if r == i { 1.0 } else { 0.0 });
        let mut x: Vec<Vector> = vec![
            self.b_r.column(0).into_owned(),
            self.b_r.column(1).into_owned(),
            self.b_d.column(0).into_owned(),
            self.b_d.column(1).into_owned(),
            self.start * unit(0),
            self.start * unit(4),
        ];
        x.extend((0..8).map(|i| self.start * unit(i)));
        let chains = x.len();
        let mut cum = vec![vec![Values::zeros(); n]; chains];
        let mut linear = Values::zeros();
        let (mut e_errors, mut e_change) = ([0.0f64; 2], [0.0f64; 2]);
        for _ in 0..periods {
            for j in 0..n {
                let mut now = [Values::zeros(); 2];
                for (m, xm) in x.iter().enumerate() {
                    let y = (c[j] * xm).abs();
                    match m {
                        4 | 5 => now[m - 4] = y,
                        _ => cum[m][j] += y,
                    }
                }
                let errors = cum[0][j] * a[0] + cum[1][j] * a[1] + now[0] * a[0] + now[1] * a[1];
                let change = cum[2][j] * delta[0] + cum[3][j] * delta[1];
                linear = linear.sup(&(errors + change));
                for i in 0..2 {
                    e_errors[i] = e_errors[i].max(errors[E + i]);
                    e_change[i] = e_change[i].max(change[E + i]);
                }
            }
            for xm in x.iter_mut() {
                *xm = period * *xm;
            }
        }
        let best = |m: usize, o: usize| cum[m].iter().map(|v| v[o]).fold(0.0, f64::max);
        let error_gain = [0, 1].map(|i| [best(0, E + i), best(1, E + i)]);
        let change_gain = [0, 1].map(|i| [best(2, E + i), best(3, E + i)]);
        let residual = std::array::from_fn(|ch| {
            let (ax, comp) = (ch / 3, 1 + ch % 3);
            let gamma = Vector::from_fn(|r, _| {
                if r / 4 == ax && r < 8 {
                    self.inject[ax][(r % 4, comp)]
                } else {
                    0.0
                }
            });
            // the end of a period from the injections inside it, and the outputs inside it
            let mut end = Vector::zeros();
            let mut intra = vec![Values::zeros(); n];
            for j in 0..n {
                end += powers[j].abs() * gamma;
                if j + 1 < n {
                    intra[j + 1] = intra[j] + (self.out * powers[j]).abs() * gamma;
                }
            }
            let mut worst = Values::zeros();
            for (j, inside) in intra.iter().enumerate() {
                let mut total = *inside;
                for comp in 0..8 {
                    total += cum[6 + comp][j] * end[comp];
                }
                worst = worst.sup(&total);
            }
            worst
        });
        PlanarGains {
            v_linear: [linear[VDEV], linear[VDEV + 1]],
            linear,
            e_errors,
            e_change,
            error_gain,
            change_gain,
            residual,
        }
    }
}

impl PlanarGains {
    /// The envelope of the linear inputs alone (no residual).
    pub(super) fn linear_envelope(&self) -> super::Envelope {
        let l = &self.linear;
        super::Envelope {
            roll: l[TILT + 1],
            pitch: l[TILT],
            yaw: 0.0,
            rates: [l[RATE + 1], l[RATE], 0.0],
            thrust_sum: l[DUTY_SUM],
            duty: (0..4).map(|m| l[DUTY + m]).fold(0.0, f64::max),
        }
    }

    /// The bounds with residuals of bounds `eps` on the six horizontal channels.
    pub(super) fn with_residual(&self, eps: &super::Residuals) -> PlanarBounds {
        let channels = [
            eps.vx,
            eps.pitch,
            eps.rate[1],
            eps.vy,
            eps.roll,
            eps.rate[0],
        ];
        let mut res = Values::zeros();
        for (g, e) in self.residual.iter().zip(channels) {
            res += g * e;
        }
        let total = self.linear + res;
        PlanarBounds {
            tilt: [total[TILT], total[TILT + 1]],
            rate: [total[RATE], total[RATE + 1]],
            duty: std::array::from_fn(|m| total[DUTY + m]),
            duty_sum: total[DUTY_SUM],
            e: [res[E], res[E + 1]],
            v: [res[VDEV], res[VDEV + 1]],
        }
    }
}
