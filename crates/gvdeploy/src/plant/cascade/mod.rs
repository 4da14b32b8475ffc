//! The quadrotor cascade, linearised at hover and sampled at the position layer's `Ts`: the tube
//! law (11) with `K`, the observer (12) with `L`, the velocity reference held for `Ts` over the
//! 1 ms LQR inner loops (28) and the rigid body (22)–(27). The guarantees are proved for model
//! (1); on a quadrotor they hold only while this loop is stable and keeps the motors out of
//! saturation, so a scenario is checked with it before flight.
//!
//! In error coordinates — `e = x − x̄` (real minus nominal), the inner states, `ê = x̂ − x̄` — the
//! nominal `x̄` drops out: per period, with `v = v̄ + K ê`,
//!
//! ```text
//! s⁺ = Φ s + Γ v − [Ts v̄, 0, 0, 0]    (inner loop over Ts: s = [e, v, tilt, rate] per axis)
//! ê⁺ = ê + Ts K ê + L (e + r − ê)      (observer (12) minus the nominal update)
//! ```
//!
//! and the duty-cycle deviations inside the period are linear in `(s, ê, v̄)`. From the
//! measurement error `r`: a bias that appears or changes (a fault's start) is a step, bounded by
//! the **peak of the step response**; noise, arbitrary within its bound at every step, is bounded
//! by the **peak-to-peak gain**, the ℓ1 norm of the impulse response. Both are computed on the
//! lifted 1 ms outputs, so peaks between samples count.
//!
//! The nominal input `v̄` is the inner loops' velocity reference too. Arbitrary at every step in
//! `U ⊖ K S` it would saturate the paper's own quadrotors ([`CascadeReport::nominal_gain`]: 7.7
//! per m/s with `L = I`, against 3 m/s of `v̄` and 0.29 of room), and so would arbitrary changes
//! of at most δ per period ([`CascadeReport::increment_gain`], 3.9 per m/s: the paper's run
//! changes `v̄` by up to 0.185 m/s in one period). What a quadrotor cannot survive is one large
//! jump of the reference — an MPC fallback that switches from cruising to full speed the other
//! way, 3 m/s in one period, saturates the motors and the saturated loop diverges — so the MPC
//! limits the change of `v̄` per period ([`MpcConfig::input_change`](crate::mpc::MpcConfig)) to
//! [`CascadeReport::input_change_limit`]: one change's peak response
//! ([`CascadeReport::increment_peak`], the LQR's direct reaction, 0.22 per m/s) within 90% of the
//! room, and changes sustained over periods asking at most the acceleration of a
//! [`MAX_TILT`] tilt, where the hover linearisation holds (sin θ within 1.2% of θ, cos θ within
//! 3.5% of 1; beyond it the altitude sags: six quadrotors accelerating at 5.8 m/s² lost 2.4 m).
//! This limits each change, it is not a worst-case bound over sequences of changes; the
//! campaigns (`docs/trust.md`) measure what it leaves.

use super::quadrotor::{zero_order_hold, InnerLoopGains, QuadrotorParams};
use nalgebra::{DMatrix, Matrix2, SMatrix, SVector};
use responses::{lag_gains, settle_periods, trace, Chain, LagGains, Traced};

mod certify;
mod responses;
mod worst_case;

pub use certify::{
    certify_quadrotor, residual_bounds, CertificateFailure, CertificateInput, Envelope,
    QuadrotorCertificate, Residuals,
};
pub use worst_case::{worst_case_errors, worst_case_errors_point_mass};

/// The most inner steps per position period the analysis takes: `Ts` up to 2 s at the paper's
/// 1 ms inner loops.
pub const MAX_INNER_STEPS: usize = 2000;

/// The largest tilt that changes of `v̄` sustained over periods may ask for: 15°.
pub const MAX_TILT: f64 = std::f64::consts::PI / 12.0;

/// The figures of one cascade.
#[derive(Debug, Clone, PartialEq)]
pub struct CascadeReport {
    /// Spectral radius of the sampled closed loop (< 1: stable).
    pub spectral_radius: f64,
    /// Per axis (x, y) and motor: the largest duty-cycle deviation of that motor, at any 1 ms
    /// step, after a unit step (1 m) of the measurement bias on that axis.
    pub step_peak: [[f64; 4]; 2],
    /// Per axis and motor: the largest duty-cycle deviation of that motor for measurement noise
    /// of unit bound (1 m) on that axis: the ℓ1 norm of its impulse response (∞ when unstable).
    pub noise_gain: [[f64; 4]; 2],
    /// Per axis and motor: the largest duty-cycle deviation of that motor for a nominal input
    /// `v̄` of unit bound (1 m/s) on that axis, arbitrary at every step: its ℓ1 gain.
    pub nominal_gain: [[f64; 4]; 2],
    /// Per axis and motor: the largest duty-cycle deviation of that motor when `v̄` changes by
    /// at most 1 m/s per period on that axis, arbitrarily at every period: the ℓ1 norm of the
    /// response to one unit change of `v̄` (its step response).
    pub increment_gain: [[f64; 4]; 2],
    /// Per axis and motor: the peak duty-cycle deviation of that motor after one change of `v̄`
    /// by 1 m/s on that axis (the peak of the step response of `v̄`).
    pub increment_peak: [[f64; 4]; 2],
    /// The real position's lag behind the nominal, `e = x − x̄` at the control steps (where the
    /// guarantee `e ∈ S̃ ⊕ S` is checked): per axis `i` of `e` and axis `j` of the input, its
    /// peak after a unit bias step on `r_j`.
    pub lag_step_peak: [[f64; 2]; 2],
    /// The same for noise of unit bound on `r_j`: the ℓ1 norm of `e_i`'s impulse response.
    pub lag_noise_gain: [[f64; 2]; 2],
    /// The same after a unit step of the nominal input `v̄_j` (m per m/s): how far the
    /// quadrotor falls behind model (1) when its nominal speeds up to a given speed.
    pub lag_per_speed: [[f64; 2]; 2],
    /// The change of `v̄` per period that, sustained, asks for the acceleration of a
    /// [`MAX_TILT`] tilt: `Ts g tan(MAX_TILT)` (m/s).
    pub tilt_change_limit: f64,
    /// The duty-cycle room around hover: `min(U_eq, 1 − U_eq)`.
    pub headroom: f64,
    /// Whether the responses settled (to `ρ^k < 1e-12`) within the analysis's budget; when not,
    /// the gains are ∞ (a loop that slow cannot be bounded, and is refused).
    pub settled: bool,
}

pub(super) const STATES: usize = 10; // [e_x, vx, θ, ωy, e_y, vy, φ, ωx, ê_x, ê_y]

/// A state of the lifted system.
pub(super) type State = SVector<f64, STATES>;

/// Lifted system: `z⁺ = A z + B_r r + B_v v̄`, duties `u_j = C_j z + D_j v̄` at the inner steps.
/// Fixed-size: the responses take hundreds of thousands of products per analysis, and a
/// validation (one per run of a sweep) should not spend them allocating.
pub(super) struct Lifted {
    a: SMatrix<f64, STATES, STATES>,
    b_r: SMatrix<f64, STATES, 2>,
    b_v: SMatrix<f64, STATES, 2>,
    c: Vec<SMatrix<f64, 4, STATES>>,
    d_v: Vec<SMatrix<f64, 4, 2>>,
}

/// The cascade of a quadrotor with inner gains `gains`, sampled at `ts`, with tube gain `k` and
/// observer gain `l`.
pub fn analyse_cascade(
    p: &QuadrotorParams,
    gains: &InnerLoopGains,
    ts: f64,
    k: &Matrix2<f64>,
    l: &Matrix2<f64>,
) -> CascadeReport {
    let sys = lift(p, gains, ts, k, l);
    let a = DMatrix::from_column_slice(STATES, STATES, sys.a.as_slice());
    let spectral_radius = crate::riccati::spectral_radius(&a);
    let periods = settle_periods(spectral_radius, sys.c.len());
    let mut step_peak = [[f64::INFINITY; 4]; 2];
    let mut noise_gain = [[f64::INFINITY; 4]; 2];
    let mut nominal_gain = [[f64::INFINITY; 4]; 2];
    let mut increment_gain = [[f64::INFINITY; 4]; 2];
    let mut increment_peak = [[f64::INFINITY; 4]; 2];
    let mut lag = LagGains::unbounded();
    let b_r = |axis: usize| -> State { sys.b_r.column(axis).into_owned() };
    let b_v = |axis: usize| -> State { sys.b_v.column(axis).into_owned() };
    match periods {
        Some(periods) if spectral_radius < 1.0 => {
            // the analysis is most of a quadrotor scenario's validation: its eight responses
            // on two threads where the pool has them (the same numbers either way)
            let (first, second) = rayon::join(
                || {
                    let chains = [
                        Chain::step(b_r(0)),
                        Chain::step(b_r(1)),
                        Chain::impulse(b_r(0)),
                        Chain::impulse(b_r(1)),
                    ];
                    trace(&sys, &chains, periods)
                },
                || {
                    let chains = [
                        Chain::impulse(b_v(0)),
                        Chain::impulse(b_v(1)),
                        Chain::nominal(&sys, 0),
                        Chain::nominal(&sys, 1),
                    ];
                    trace(&sys, &chains, periods)
                },
            );
            let t: Vec<Traced> = first.into_iter().chain(second).collect();
            for axis in 0..2 {
                step_peak[axis] = t[axis].peak;
                noise_gain[axis] = t[2 + axis].l1;
                let mut with_feedthrough = t[4 + axis].l1;
                for (m, w) in with_feedthrough.iter_mut().enumerate() {
                    let direct = sys
                        .d_v
                        .iter()
                        .map(|d| d[(m, axis)].abs())
                        .fold(0.0, f64::max);
                    *w += direct;
                }
                nominal_gain[axis] = with_feedthrough;
                (increment_gain[axis], increment_peak[axis]) = (t[6 + axis].l1, t[6 + axis].peak);
            }
        }
        // unstable: only the step responses, to show how far the motors go before it diverges
        Some(periods) => {
            let t = trace(&sys, &[Chain::step(b_r(0)), Chain::step(b_r(1))], periods);
            step_peak = [t[0].peak, t[1].peak];
        }
        None => {}
    }
    if let (Some(periods), true) = (periods, spectral_radius < 1.0) {
        lag = lag_gains(&sys, periods);
    }
    let hover = p.hover_duty();
    CascadeReport {
        spectral_radius,
        step_peak,
        noise_gain,
        nominal_gain,
        increment_gain,
        increment_peak,
        lag_step_peak: lag.step_peak,
        lag_noise_gain: lag.noise_gain,
        lag_per_speed: lag.per_speed,
        tilt_change_limit: ts * p.gravity * MAX_TILT.tan(),
        headroom: hover.min(1.0 - hover),
        settled: periods.is_some(),
    }
}

/// One axis's inner loop over the period: `s(k+1) = Φ s(k) + Γ v` and the duties `u_j = E_j s
/// + F_j v`, for `s = [position, velocity, tilt, rate]`.
fn inner_period(
    a3: &DMatrix<f64>,
    b3: &DMatrix<f64>,
    gain: &DMatrix<f64>,
    h: f64,
    steps: usize,
) -> InnerPeriod {
    let (a, b) = rigid_axis(a3, b3);
    let (ad, bd) = zero_order_hold(&a, &b, h);
    // u = −K [v − v_ref, tilt, rate] = −K̃ s + K[:, 0] v_ref
    let mut k_tilde = DMatrix::zeros(4, 4);
    k_tilde.view_mut((0, 1), (4, 3)).copy_from(gain);
    let k_ref = DMatrix::from_column_slice(4, 1, gain.column(0).as_slice());
    let a_cl = &ad - &bd * &k_tilde;
    let b_cl = &bd * &k_ref;
    let (mut phi, mut gamma) = (DMatrix::identity(4, 4), DMatrix::zeros(4, 1));
    let mut duties = Vec::with_capacity(steps);
    for _ in 0..steps {
        duties.push((-&k_tilde * &phi, -&k_tilde * &gamma + &k_ref));
        gamma = &a_cl * &gamma + &b_cl;
        phi = &a_cl * &phi;
    }
    InnerPeriod { phi, gamma, duties }
}

/// One horizontal axis of the rigid body, `[position, velocity, tilt, rate]`, from its
/// subsystem (24) or (25) `(A₃, B₃)`: the position integrates the velocity.
pub(in crate::plant::cascade) fn rigid_axis(
    a3: &DMatrix<f64>,
    b3: &DMatrix<f64>,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut a = DMatrix::zeros(4, 4);
    a[(0, 1)] = 1.0;
    a.view_mut((1, 1), (3, 3)).copy_from(a3);
    let mut b = DMatrix::zeros(4, 4);
    b.view_mut((1, 0), (3, 4)).copy_from(b3);
    (a, b)
}

/// One axis over one period: `s(k+1) = Φ s(k) + Γ v`, and per inner step `(E_j, F_j)`.
struct InnerPeriod {
    phi: DMatrix<f64>,
    gamma: DMatrix<f64>,
    duties: Vec<(DMatrix<f64>, DMatrix<f64>)>,
}

fn lift(
    p: &QuadrotorParams,
    gains: &InnerLoopGains,
    ts: f64,
    k: &Matrix2<f64>,
    l: &Matrix2<f64>,
) -> Lifted {
    let steps = ((ts / p.inner_dt).round() as usize).max(1);
    let [pitch, roll, _, _] = p.subsystems();
    let gain = |g: &[f64]| DMatrix::from_row_slice(4, 3, g);
    let (gp, gr) = (gains.pitch.transpose(), gains.roll.transpose());
    let x = inner_period(&pitch.0, &pitch.1, &gain(gp.as_slice()), p.inner_dt, steps);
    let y = inner_period(&roll.0, &roll.1, &gain(gr.as_slice()), p.inner_dt, steps);
    let mut a = DMatrix::zeros(STATES, STATES);
    let mut b_r = DMatrix::zeros(STATES, 2);
    let mut c: Vec<DMatrix<f64>> = vec![DMatrix::zeros(4, STATES); steps];
    let mut b_v = DMatrix::zeros(STATES, 2);
    let mut d_v: Vec<DMatrix<f64>> = vec![DMatrix::zeros(4, 2); steps];
    for (axis, InnerPeriod { phi, gamma, duties }) in [x, y].into_iter().enumerate() {
        let o = 4 * axis;
        a.view_mut((o, o), (4, 4)).copy_from(&phi);
        // v̄ is the inner loop's reference too, and moves the nominal by Ts v̄
        b_v.view_mut((o, axis), (4, 1)).copy_from(&gamma);
        b_v[(o, axis)] -= ts;
        for (dj, (_, f)) in d_v.iter_mut().zip(&duties) {
            dj.view_mut((0, axis), (4, 1)).copy_from(f);
        }
        // v_axis = (K ê)_axis: the inner loop's reference
        for j in 0..2 {
            let coupling = &gamma * k[(axis, j)];
            let mut col = a.view_mut((o, 8 + j), (4, 1));
            col += coupling;
        }
        for (cj, (e, f)) in c.iter_mut().zip(duties) {
            let mut block = cj.view_mut((0, o), (4, 4));
            block += e;
            for j in 0..2 {
                let mut col = cj.view_mut((0, 8 + j), (4, 1));
                col += &f * k[(axis, j)];
            }
        }
    }
    // ê⁺ = (I + Ts K − L) ê + L e + L r
    let eye = Matrix2::identity();
    let obs = eye + k * ts - l;
    for i in 0..2 {
        for j in 0..2 {
            a[(8 + i, 8 + j)] = obs[(i, j)];
            a[(8 + i, 4 * j)] = l[(i, j)];
            b_r[(8 + i, j)] = l[(i, j)];
        }
    }
    Lifted {
        a: SMatrix::from_column_slice(a.as_slice()),
        b_r: SMatrix::from_column_slice(b_r.as_slice()),
        b_v: SMatrix::from_column_slice(b_v.as_slice()),
        c: c.iter()
            .map(|m| SMatrix::from_column_slice(m.as_slice()))
            .collect(),
        d_v: d_v
            .iter()
            .map(|m| SMatrix::from_column_slice(m.as_slice()))
            .collect(),
    }
}

impl CascadeReport {
    /// The largest change of `v̄` per period and axis whose peak response alone stays within
    /// 90% of the room around hover and whose sustained acceleration tilts by at most
    /// [`MAX_TILT`]: `min(0.9 · headroom / max increment_peak, tilt_change_limit)` (m/s). `None`
    /// when the loop is unstable or unsettled (the cascade is refused then).
    pub fn input_change_limit(&self) -> Option<f64> {
        let peak = self
            .increment_peak
            .iter()
            .flatten()
            .fold(0.0f64, |m, &p| m.max(p));
        (self.spectral_radius < 1.0 && self.settled && peak.is_finite() && peak > 0.0)
            .then(|| (0.9 * self.headroom / peak).min(self.tilt_change_limit))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report(l: f64, k: f64) -> CascadeReport {
        let p = QuadrotorParams::default();
        let g = InnerLoopGains::design(&p).unwrap();
        let eye = Matrix2::identity();
        analyse_cascade(&p, &g, 0.2, &(eye * k), &(eye * l))
    }

    /// The paper's data, and the two variations of the issue that reported the divergence,
    /// against the figures of an independent computation of one channel: spectral radius 0.964,
    /// 1.28 per metre of bias step (`L = I`); 0.865, 0.52 and 2.3 per metre of noise
    /// (`L = 0.5 I`); 1.03 for the deadbeat `K = −I/Ts` with `L = I`. (That computation gave 34.5
    /// per metre of noise for `L = I` where this one, the ℓ1 norm over the 1 ms duties, gives
    /// 68.2; the simulation test in `tests/cascade.rs` checks this one.)
    #[test]
    fn the_papers_cascade_and_its_variations() {
        let paper = report(1.0, -4.681818);
        assert!((paper.spectral_radius - 0.964).abs() < 5e-4, "{paper:?}");
        let max = |v: [f64; 4]| v.iter().fold(0.0f64, |m, &x| m.max(x));
        assert!((max(paper.step_peak[0]) - 1.28).abs() < 5e-3, "{paper:?}");
        assert_eq!(max(paper.step_peak[0]), max(paper.step_peak[1]));
        // at hover x moves only the pitch motors (3, 4), y only the roll motors (1, 2)
        assert!(
            paper.step_peak[0][0] < 1e-9 && paper.step_peak[1][2] < 1e-9,
            "{paper:?}"
        );
        assert!((paper.headroom - 0.286125).abs() < 1e-9);
        let half = report(0.5, -4.681818);
        assert!((half.spectral_radius - 0.865).abs() < 5e-4, "{half:?}");
        assert!((max(half.step_peak[0]) - 0.52).abs() < 5e-3, "{half:?}");
        assert!((max(half.noise_gain[0]) - 2.3).abs() < 0.05, "{half:?}");
        // the nominal input is the inner loops' reference: it moves the motors of its axis
        assert!(paper.nominal_gain[0][0] < 1e-9 && paper.nominal_gain[0][2] > 1.0);
        // one change of v̄ moves the motors at once by the LQR's velocity gain (whatever L);
        // a sequence of changes adds up, and rings with L = I
        for r in [&paper, &half] {
            assert!((max(r.increment_peak[0]) - 0.222).abs() < 1e-3, "{r:?}");
        }
        assert!(
            (max(paper.increment_gain[0]) - 3.87).abs() < 0.01,
            "{paper:?}"
        );
        assert!(
            (max(half.increment_gain[0]) - 0.526).abs() < 0.01,
            "{half:?}"
        );
        // the room would allow 1.16 m/s per period, the 15° tilt 0.2 · 9.81 · tan 15° = 0.5257
        let limit = paper.input_change_limit().unwrap();
        assert!((0.9 * paper.headroom / max(paper.increment_peak[0]) - 1.160).abs() < 1e-3);
        assert!((limit - 0.5257).abs() < 1e-4, "{limit}");
        let deadbeat = report(1.0, -1.0 / 0.2);
        assert!(
            (deadbeat.spectral_radius - 1.03).abs() < 1e-3,
            "{deadbeat:?}"
        );
        assert_eq!(max(deadbeat.noise_gain[0]), f64::INFINITY);
        assert_eq!(deadbeat.input_change_limit(), None);
        assert_eq!(deadbeat.input_change_limit(), None);
    }
}
