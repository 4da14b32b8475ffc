//! The responses of the lifted cascade that its report is made of: peaks of step responses,
//! ℓ1 norms of impulse responses, on the duty cycles and on the lag `x − x̄`.

use super::{Lifted, State};

/// Per motor, the largest |duty deviation| along the response to `z(0) = 0`, `r` a unit step in
/// direction `b` (so `z⁺ = A z + b`), over enough periods to settle (or to diverge).
pub(super) fn step_response_peak(sys: &Lifted, b: &State, periods: usize) -> [f64; 4] {
    let mut z = State::zeros();
    let mut peak = [0.0f64; 4];
    for _ in 0..periods {
        z = sys.a * z + b;
        for cj in &sys.c {
            let u = cj * z;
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
pub(super) fn impulse_l1(sys: &Lifted, b: &State, periods: usize) -> [f64; 4] {
    let mut z = *b;
    let mut sums = vec![[0.0f64; 4]; sys.c.len()];
    for _ in 0..periods {
        for (cj, sum) in sys.c.iter().zip(sums.iter_mut()) {
            let u = cj * z;
            for (s, v) in sum.iter_mut().zip(u.iter()) {
                *s += v.abs();
            }
        }
        z = sys.a * z;
    }
    let mut worst = [0.0f64; 4];
    for sum in &sums {
        for (w, s) in worst.iter_mut().zip(sum) {
            *w = w.max(*s);
        }
    }
    worst
}

/// [`CascadeReport`]'s lag figures.
pub(super) struct LagGains {
    pub(super) step_peak: [[f64; 2]; 2],
    pub(super) noise_gain: [[f64; 2]; 2],
    pub(super) per_speed: [[f64; 2]; 2],
}

impl LagGains {
    pub(super) fn unbounded() -> Self {
        let inf = [[f64::INFINITY; 2]; 2];
        Self {
            step_peak: inf,
            noise_gain: inf,
            per_speed: inf,
        }
    }
}

/// The lag `e = (z[0], z[4])` at the control steps: peaks of the responses to unit steps of `r`
/// and of `v̄`, and the ℓ1 norm of the impulse response of `r`, over `periods`.
pub(super) fn lag_gains(sys: &Lifted, periods: usize) -> LagGains {
    let mut out = LagGains {
        step_peak: [[0.0; 2]; 2],
        noise_gain: [[0.0; 2]; 2],
        per_speed: [[0.0; 2]; 2],
    };
    for j in 0..2 {
        let (br, bv): (State, State) = (
            sys.b_r.column(j).into_owned(),
            sys.b_v.column(j).into_owned(),
        );
        let (mut step, mut impulse, mut speed) = (State::zeros(), br, State::zeros());
        for _ in 0..periods {
            step = sys.a * step + br;
            speed = sys.a * speed + bv;
            for (i, e) in [0, 4].into_iter().enumerate() {
                out.step_peak[i][j] = out.step_peak[i][j].max(step[e].abs());
                out.per_speed[i][j] = out.per_speed[i][j].max(speed[e].abs());
                out.noise_gain[i][j] += impulse[e].abs();
            }
            impulse = sys.a * impulse;
        }
    }
    out
}

/// Along the response to `v̄ = 1` on `axis` from period 0 on (`z(0) = 0`), per motor: the ℓ1
/// norm `max_j Σ_k |u_j(k)|` (the response to one unit change of `v̄` is this step response, so
/// the ℓ1 norm bounds the duty for changes of unit bound at every period) and the peak
/// `max_{j,k} |u_j(k)|`.
pub(super) fn nominal_step(sys: &Lifted, axis: usize, periods: usize) -> ([f64; 4], [f64; 4]) {
    let bv: State = sys.b_v.column(axis).into_owned();
    let mut z = State::zeros();
    let mut sums = vec![[0.0f64; 4]; sys.c.len()];
    let mut peak = [0.0f64; 4];
    for _ in 0..periods {
        for ((cj, dj), sum) in sys.c.iter().zip(&sys.d_v).zip(sums.iter_mut()) {
            let u = cj * z + dj.column(axis);
            for ((s, p), v) in sum.iter_mut().zip(peak.iter_mut()).zip(u.iter()) {
                *s += v.abs();
                *p = p.max(v.abs());
            }
        }
        z = sys.a * z + bv;
    }
    let mut worst = [0.0f64; 4];
    for sum in &sums {
        for (w, s) in worst.iter_mut().zip(sum) {
            *w = w.max(*s);
        }
    }
    (worst, peak)
}

/// Inner steps evaluated per analysis at most (periods × inner steps per period): a bound on
/// its cost (about a second).
const BUDGET: usize = 4_000_000;

/// Periods after which `ρ^k` is below 1e-12, within the budget for `steps` inner steps per
/// period; `None` when the loop settles too slowly for that (or is unstable: 200 periods, enough
/// to see it grow).
pub(super) fn settle_periods(radius: f64, steps: usize) -> Option<usize> {
    if radius >= 1.0 {
        return Some(200);
    }
    let needed = (-12.0 * std::f64::consts::LN_10 / radius.max(1e-9).ln()).ceil();
    let cap = (BUDGET / steps.max(1)).max(10);
    (needed <= cap as f64).then(|| (needed as usize).max(10))
}
