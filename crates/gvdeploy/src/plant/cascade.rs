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
//! The nominal input `v̄` is reported the same way ([`CascadeReport::nominal_gain`]) but not
//! bounded by it in validation: an arbitrary `v̄ ∈ U ⊖ K S` at every step is far from what the
//! MPC commands (the paper's own run would be refused: 7.7 per m/s with `L = I`, against 3 m/s
//! of `v̄` and 0.29 of room), and a bound on how fast `v̄` can change is still to be derived.

use super::quadrotor::{zero_order_hold, InnerLoopGains, QuadrotorParams};
use nalgebra::{DMatrix, Matrix2};

/// The most inner steps per position period the analysis takes: `Ts` up to 2 s at the paper's
/// 1 ms inner loops.
pub const MAX_INNER_STEPS: usize = 2000;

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
    /// The duty-cycle room around hover: `min(U_eq, 1 − U_eq)`.
    pub headroom: f64,
    /// Whether the responses settled (to `ρ^k < 1e-12`) within the analysis's budget; when not,
    /// the gains are ∞ (a loop that slow cannot be bounded, and is refused).
    pub settled: bool,
}

/// Lifted system: `z⁺ = A z + B_r r + B_v v̄`, duties `u_j = C_j z + D_j v̄` at the inner steps.
struct Lifted {
    a: DMatrix<f64>,
    b_r: DMatrix<f64>,
    b_v: DMatrix<f64>,
    c: Vec<DMatrix<f64>>,
    d_v: Vec<DMatrix<f64>>,
}

const STATES: usize = 10; // [e_x, vx, θ, ωy, e_y, vy, φ, ωx, ê_x, ê_y]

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
    let spectral_radius = crate::riccati::spectral_radius(&sys.a);
    let periods = settle_periods(spectral_radius, sys.c.len());
    let mut step_peak = [[f64::INFINITY; 4]; 2];
    let mut noise_gain = [[f64::INFINITY; 4]; 2];
    let mut nominal_gain = [[f64::INFINITY; 4]; 2];
    for axis in 0..2 {
        let b = DMatrix::from_column_slice(STATES, 1, sys.b_r.column(axis).as_slice());
        let Some(periods) = periods else { break };
        step_peak[axis] = step_response_peak(&sys, &b, periods);
        if spectral_radius < 1.0 {
            noise_gain[axis] = impulse_l1(&sys, &b, periods);
            let bv = DMatrix::from_column_slice(STATES, 1, sys.b_v.column(axis).as_slice());
            let mut with_feedthrough = impulse_l1(&sys, &bv, periods);
            for (m, w) in with_feedthrough.iter_mut().enumerate() {
                let direct = sys
                    .d_v
                    .iter()
                    .map(|d| d[(m, axis)].abs())
                    .fold(0.0, f64::max);
                *w += direct;
            }
            nominal_gain[axis] = with_feedthrough;
        }
    }
    let hover = p.hover_duty();
    CascadeReport {
        spectral_radius,
        step_peak,
        noise_gain,
        nominal_gain,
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
    // position integrates velocity
    let mut a = DMatrix::zeros(4, 4);
    a[(0, 1)] = 1.0;
    a.view_mut((1, 1), (3, 3)).copy_from(a3);
    let mut b = DMatrix::zeros(4, 4);
    b.view_mut((1, 0), (3, 4)).copy_from(b3);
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
        a,
        b_r,
        b_v,
        c,
        d_v,
    }
}

/// Per motor, the largest |duty deviation| along the response to `z(0) = 0`, `r` a unit step in
/// direction `b` (so `z⁺ = A z + b`), over enough periods to settle (or to diverge).
fn step_response_peak(sys: &Lifted, b: &DMatrix<f64>, periods: usize) -> [f64; 4] {
    let mut z = DMatrix::zeros(STATES, 1);
    let mut peak = [0.0f64; 4];
    for _ in 0..periods {
        z = &sys.a * &z + b;
        for cj in &sys.c {
            let u = cj * &z;
            for (p, v) in peak.iter_mut().zip(u.iter()) {
                *p = p.max(v.abs());
            }
        }
        if peak.iter().any(|p| !p.is_finite()) {
            return [f64::INFINITY; 4];
        }
    }
    peak
}

/// Per motor, `max_j Σ_k |C_j A^k b|`: the ℓ1 norm of the impulse response of the duty at inner
/// step `j` of a period (the noise of every earlier period adds up there), worst over `j`.
fn impulse_l1(sys: &Lifted, b: &DMatrix<f64>, periods: usize) -> [f64; 4] {
    let mut z = b.clone();
    let mut sums = vec![[0.0f64; 4]; sys.c.len()];
    for _ in 0..periods {
        for (cj, sum) in sys.c.iter().zip(sums.iter_mut()) {
            let u = cj * &z;
            for (s, v) in sum.iter_mut().zip(u.iter()) {
                *s += v.abs();
            }
        }
        z = &sys.a * &z;
    }
    let mut worst = [0.0f64; 4];
    for sum in &sums {
        for (w, s) in worst.iter_mut().zip(sum) {
            *w = w.max(*s);
        }
    }
    worst
}

/// Inner steps evaluated per analysis at most (periods × inner steps per period): a bound on
/// its cost (about a second).
const BUDGET: usize = 4_000_000;

/// Periods after which `ρ^k` is below 1e-12, within the budget for `steps` inner steps per
/// period; `None` when the loop settles too slowly for that (or is unstable: 200 periods, enough
/// to see it grow).
fn settle_periods(radius: f64, steps: usize) -> Option<usize> {
    if radius >= 1.0 {
        return Some(200);
    }
    let needed = (-12.0 * std::f64::consts::LN_10 / radius.max(1e-9).ln()).ceil();
    let cap = (BUDGET / steps.max(1)).max(10);
    (needed <= cap as f64).then(|| (needed as usize).max(10))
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
        let deadbeat = report(1.0, -1.0 / 0.2);
        assert!(
            (deadbeat.spectral_radius - 1.03).abs() < 1e-3,
            "{deadbeat:?}"
        );
        assert_eq!(max(deadbeat.noise_gain[0]), f64::INFINITY);
    }
}
