//! The responses of the lifted cascade that its report is made of: peaks of step responses,
//! ℓ1 norms of impulse responses, on the duty cycles and on the lag `x − x̄`.

use super::{Lifted, State};

/// One response of the lifted system followed by [`trace`]: from `z(0) = start`, the duties
/// `u_j = C_j z (+ D_j[:, axis] when feed is that axis)` at every inner step `j` of each
/// period, then `z⁺ = A z (+ add)`.
pub(super) struct Chain {
    pub(super) start: State,
    pub(super) add: Option<State>,
    pub(super) feed: Option<usize>,
}

impl Chain {
    /// The response to a unit step in direction `b` from `z = 0` (`z⁺ = A z + b`): its first
    /// duties are at `z = b`, as `A·0 + b = b` exactly.
    pub(super) fn step(b: State) -> Self {
        Self {
            start: b,
            add: Some(b),
            feed: None,
        }
    }

    /// The impulse response `C_j A^k b`.
    pub(super) fn impulse(b: State) -> Self {
        Self {
            start: b,
            add: None,
            feed: None,
        }
    }

    /// The response to `v̄ = 1` on `axis` from period 0 on (`z(0) = 0`), with the inner loops'
    /// direct reaction `D_j`.
    pub(super) fn nominal(sys: &Lifted, axis: usize) -> Self {
        Self {
            start: State::zeros(),
            add: Some(sys.b_v.column(axis).into_owned()),
            feed: Some(axis),
        }
    }
}

/// What [`trace`] found along one chain, per motor.
#[derive(Clone, Copy)]
pub(super) struct Traced {
    /// `max_j Σ_k |u_j(k)|`: the ℓ1 norm of the duty at inner step `j`, worst over `j`.
    pub(super) l1: [f64; 4],
    /// `max_{j,k} |u_j(k)|` (∞ for every motor once one is not finite: a diverging loop).
    pub(super) peak: [f64; 4],
}

/// Follows `M` responses of the lifted system for `periods` periods at once, each `C_j` loaded
/// once for all of them. Each chain's arithmetic is the same as alone.
pub(super) fn trace<const M: usize>(
    sys: &Lifted,
    chains: &[Chain; M],
    periods: usize,
) -> [Traced; M] {
    let mut z: [State; M] = std::array::from_fn(|m| chains[m].start);
    let mut sums = vec![[[0.0f64; 4]; M]; sys.c.len()];
    let mut peak = [[0.0f64; 4]; M];
    for _ in 0..periods {
        for ((cj, dj), sum) in sys.c.iter().zip(&sys.d_v).zip(sums.iter_mut()) {
            for m in 0..M {
                let mut u = cj * z[m];
                if let Some(axis) = chains[m].feed {
                    u += dj.column(axis);
                }
                for ((s, p), v) in sum[m].iter_mut().zip(peak[m].iter_mut()).zip(u.iter()) {
                    *s += v.abs();
                    *p = p.max(v.abs());
                }
            }
        }
        for m in 0..M {
            z[m] = match &chains[m].add {
                Some(b) => sys.a * z[m] + b,
                None => sys.a * z[m],
            };
        }
    }
    std::array::from_fn(|m| {
        let mut l1 = [0.0f64; 4];
        for sum in &sums {
            for (w, s) in l1.iter_mut().zip(&sum[m]) {
                *w = w.max(*s);
            }
        }
        let peak = if peak[m].iter().all(|p| p.is_finite()) {
            peak[m]
        } else {
            [f64::INFINITY; 4]
        };
        Traced { l1, peak }
    })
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
