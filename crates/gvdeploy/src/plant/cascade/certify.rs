//! The certificate of a quadrotor's loop for **every** measurement error its rectangle allows
//! and every nominal input the MPC can issue: a proved bound on `|x(t) − x̄(t)|` at every 1 ms
//! instant, on every duty cycle, on the altitude, for the nonlinear rigid body. The derivation
//! is in `docs/trust.md` ("The rectangle as the error model").
//!
//! 1. **Linear part.** The hover-linearised cascade at 1 ms, periodic with the position layer's
//!    `Ts` (`PlanarLoop`): per axis `[e, v, tilt, rate]` with `e = x − x̄` measured from the
//!    nominal *interpolated* inside the period (`x̄(k) + t v̄(k)`: both ends lie in the tightened
//!    cell, which is convex), the observer error `ê = x̂ − x̄`, the nominal input `v̄` and the
//!    held reference `v̄ + K ê`. Inputs: `r(k) ∈ R0` at every period (any sequence), the
//!    change `Δ(k) = v̄(k) − v̄(k−1)` with `|Δ_i| ≤ δ_i` (any sequence: the MPC's rows and its
//!    fallbacks), and the first estimate's error `e(0) = −r(0)`. The worst case over all such
//!    sequences of each output at each instant is the finite-horizon ℓ1 sum of its impulse
//!    responses, maximised over the instant.
//! 2. **Nonlinear residual.** `Ẋ = f(X, U)` is written as the linear model plus a residual
//!    `d(X, U)` (the trigonometric terms, the gyroscopic terms, the thrust compensation (29));
//!    on a box envelope of the tilts, yaw, rates and duty cycles each residual is bounded in
//!    closed form ([`residual_bounds`]). Its effect over one 1 ms step is bounded by the
//!    zero-order hold of `(|A|, I)` (`|e^{As}| ≤ e^{|A|s}` entrywise), and then through the loop
//!    by ℓ1 sums, per state component (conservative: the triangle inequality).
//! 3. **Closing the envelope.** With `E` the envelope assumed, the bounds found are
//!    `B_lin + G ε(E)` at the samples, plus what can change inside a 1 ms step. If that is
//!    strictly inside `E`, the state can never reach the boundary of `E` (at the first instant
//!    it would, the residual had been bounded by `ε(E)` all along, so the bounds held and the
//!    state was strictly inside): the envelope is invariant, and every bound in it is proved.
//!
//! What is not covered: the RK4 integration error of the simulator (`O(h⁴)` per step, far below
//! the 1e-6 inflation of the envelope), and the QP's constraint tolerance (`δ` is certified
//! with a relative margin of 1e-6).

use super::responses::settle_periods;
use crate::plant::quadrotor::{zero_order_hold, InnerLoopGains, QuadrotorParams};
use nalgebra::{DMatrix, Matrix2, SMatrix, SVector};

mod planar;
mod residual;

use planar::PlanarGains;
pub(super) use planar::PlanarLoop;
pub use residual::{residual_bounds, Envelope, Residuals};

/// What a certificate is asked for: the loop's data and the assumption set.
#[derive(Debug, Clone, PartialEq)]
pub struct CertificateInput {
    /// Position layer's period `Ts` (s).
    pub ts: f64,
    /// Tube gain `K` of (11).
    pub k: Matrix2<f64>,
    /// Observer gain `L` of (12).
    pub l: Matrix2<f64>,
    /// Half-extents of the rectangle `R0` (m): `|r_i(k)| ≤ a_i` at every step, any sequence.
    pub half_extent: [f64; 2],
    /// Bound on the change of the nominal input per period and axis, `|v̄(k) − v̄(k−1)| ≤ δ`.
    pub input_change: [f64; 2],
    /// The largest altitude error allowed (m): the safety monitor's bound.
    pub altitude_bound: f64,
}

/// A proved bound on one quadrotor's loop, for every sequence of the assumption set.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct QuadrotorCertificate {
    /// `max_t |x_i(t) − x̄_i(t)|` per axis (m), at every instant: the box the cells are
    /// tightened by.
    pub deviation: [f64; 2],
    /// The part of `deviation` due to the measurement errors `r` (and the first estimate).
    pub from_errors: [f64; 2],
    /// The part due to the changes of the nominal input.
    pub from_input_change: [f64; 2],
    /// The part due to the nonlinear residual (and the motion inside a 1 ms step).
    pub from_residual: [f64; 2],
    /// ℓ1 gains `r_j → e_i` (m per m), worst over the phase in a period.
    pub error_gain: [[f64; 2]; 2],
    /// ℓ1 gains `Δ_j → e_i` (m per m/s of change per period).
    pub input_change_gain: [[f64; 2]; 2],
    /// The largest duty-cycle deviation from hover of any motor, the thrust compensation
    /// included.
    pub duty: f64,
    /// The room: `min(U_eq, 1 − U_eq)`.
    pub headroom: f64,
    /// The largest altitude error (m).
    pub altitude_error: f64,
    /// The invariant envelope: roll, pitch, yaw (rad), body rates (rad/s).
    pub envelope: Envelope,
}

/// Why a loop cannot be certified.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CertificateFailure {
    /// The linearised loop is not Schur stable at `Ts` (or settles too slowly to bound).
    #[error("the linearised cascade is unstable or too slow to bound (spectral radius {spectral_radius:.4})")]
    Unstable {
        /// Spectral radius of the period map.
        spectral_radius: f64,
    },
    /// The nonlinear envelope does not close: the residual's bound grows the envelope without
    /// limit, or past a tilt of 1 rad.
    #[error("the bound on the nonlinear residual does not close (the tilt bound grows to {tilt:.3} rad)")]
    EnvelopeOpen {
        /// The tilt reached when the iteration stopped (rad).
        tilt: f64,
    },
    /// A duty cycle can leave `[0, 1]`.
    #[error("a duty cycle can move by {duty:.3} from hover, the room is {headroom:.3}")]
    Saturates {
        /// The bound on the deviation from hover.
        duty: f64,
        /// The room.
        headroom: f64,
    },
    /// The certified box leaves no tightened workspace.
    #[error("the certified box ±[{:.3}, {:.3}] m leaves no room in the workspace", deviation[0], deviation[1])]
    DoesNotFit {
        /// The certified deviation per axis (m).
        deviation: [f64; 2],
    },
    /// The altitude can leave the monitor's bound.
    #[error("the altitude can stray by {error:.3} m, the monitor allows {bound} m")]
    Altitude {
        /// The bound found (m).
        error: f64,
        /// The bound allowed (m).
        bound: f64,
    },
}

/// The relative inflation of the envelope at which its invariance is checked.
const INFLATION: f64 = 1e-6;

/// Certifies one quadrotor's loop (see the module's documentation).
pub fn certify_quadrotor(
    p: &QuadrotorParams,
    gains: &InnerLoopGains,
    input: &CertificateInput,
) -> Result<QuadrotorCertificate, CertificateFailure> {
    let delta = input.input_change.map(|d| d * (1.0 + INFLATION));
    let planar = PlanarLoop::new(p, gains, input.ts, &input.k, &input.l);
    let radius = planar.spectral_radius();
    let periods = settle_periods(radius, planar.steps())
        .filter(|_| radius < 1.0)
        .ok_or(CertificateFailure::Unstable {
            spectral_radius: radius,
        })?;
    let pg = planar.gains(periods, input.half_extent, delta);
    let [_, _, alt, yaw] = p.subsystems();
    let alt = InnerLoop::new(&alt, &gains.altitude_dyn(), p.inner_dt, &[1]);
    let yaw = InnerLoop::new(&yaw, &gains.yaw_dyn(), p.inner_dt, &[0, 1]);
    let bounds = close_envelope(p, &pg, &alt, &yaw)?;
    let hover = p.hover_duty();
    let headroom = hover.min(1.0 - hover);
    let mg = p.mass * p.gravity;
    let compensation = mg * (1.0 - bounds.sample_tilt[0].cos() * bounds.sample_tilt[1].cos())
        / (4.0 * p.motor_gain);
    let duty = bounds.duty + compensation;
    if !(bounds.duty < hover && hover + duty < 1.0) {
        return Err(CertificateFailure::Saturates { duty, headroom });
    }
    if bounds.altitude.partial_cmp(&input.altitude_bound) != Some(std::cmp::Ordering::Less) {
        return Err(CertificateFailure::Altitude {
            error: bounds.altitude,
            bound: input.altitude_bound,
        });
    }
    let deviation = [0, 1].map(|i| pg.e_errors[i] + pg.e_change[i] + bounds.e_residual[i]);
    Ok(QuadrotorCertificate {
        deviation,
        from_errors: pg.e_errors,
        from_input_change: pg.e_change,
        from_residual: bounds.e_residual,
        error_gain: pg.error_gain,
        input_change_gain: pg.change_gain,
        duty,
        headroom,
        altitude_error: bounds.altitude,
        envelope: bounds.envelope,
    })
}

/// The altitude or yaw loop at 1 ms: `s⁺ = (A_d − B_d G) s + injection`, duties `−G s`. Its
/// gains from a residual of unit bound on each of `channels` (state components) to its
/// outputs `[s_0, s_1, u_1..u_4, Σu]`.
struct InnerLoop {
    gains: Vec<[f64; 7]>,
}

impl InnerLoop {
    fn new(
        (a, b): &(DMatrix<f64>, DMatrix<f64>),
        g: &DMatrix<f64>,
        h: f64,
        channels: &[usize],
    ) -> Self {
        let (ad, bd) = zero_order_hold(a, b, h);
        let a_cl = SMatrix::<f64, 2, 2>::from_fn(|i, j| (&ad - &bd * g)[(i, j)]);
        let mut out = SMatrix::<f64, 7, 2>::zeros();
        out[(0, 0)] = 1.0;
        out[(1, 1)] = 1.0;
        for m in 0..4 {
            for j in 0..2 {
                out[(2 + m, j)] = -g[(m, j)];
                out[(6, j)] -= g[(m, j)];
            }
        }
        let inject = abs_hold(a, h);
        let radius =
            crate::riccati::spectral_radius(&DMatrix::from_column_slice(2, 2, a_cl.as_slice()));
        let n = ((-28.0 / radius.max(1e-9).ln()).ceil() as usize).clamp(10, 2_000_000);
        let mut sum = SMatrix::<f64, 7, 2>::zeros();
        let mut power = SMatrix::<f64, 2, 2>::identity();
        for _ in 0..n {
            sum += (out * power).abs();
            power = a_cl * power;
        }
        let gains = channels
            .iter()
            .map(|&c| {
                let box_ = SVector::<f64, 2>::new(inject[(0, c)], inject[(1, c)]);
                let g = sum * box_;
                std::array::from_fn(|o| g[o])
            })
            .collect();
        Self { gains }
    }
}

/// `∫₀ʰ e^{|A| s} ds` (entrywise absolute `A`): bounds the effect over one step of a
/// residual of unit bound in each state component (`|e^{A s}| ≤ e^{|A| s}` entrywise).
fn abs_hold(a: &DMatrix<f64>, h: f64) -> DMatrix<f64> {
    let n = a.nrows();
    zero_order_hold(&a.abs(), &DMatrix::identity(n, n), h).1
}

/// The bounds of a closed envelope.
struct Closed {
    envelope: Envelope,
    sample_tilt: [f64; 2],
    duty: f64,
    altitude: f64,
    e_residual: [f64; 2],
}

/// Iterates the envelope map to its least fixed point `E*`, then to the fixed point `Z` of the
/// map pushed outwards by `η E*` (so that `F(Z) = Z − η E* < Z` where the iteration converged),
/// and checks that `F(Z)` lies strictly inside `Z`: the proof's condition, checked on the
/// numbers, whatever the iterations did.
fn close_envelope(
    p: &QuadrotorParams,
    pg: &PlanarGains,
    alt: &InnerLoop,
    yaw: &InnerLoop,
) -> Result<Closed, CertificateFailure> {
    let map = |e: &Envelope| envelope_map(p, pg, alt, yaw, e).0;
    let least = iterate(&map, pg.linear_envelope(), None)?;
    let assumed = iterate(&map, least, Some(least.scaled(INFLATION)))?;
    let (image, closed) = envelope_map(p, pg, alt, yaw, &assumed);
    if !image.strictly_inside(&assumed) {
        let tilt = image.roll.max(image.pitch);
        return Err(CertificateFailure::EnvelopeOpen { tilt });
    }
    Ok(Closed {
        envelope: assumed,
        ..closed
    })
}

/// `e ← F(e) + push` until it settles; open when it passes a tilt of 1 rad or 1000 rounds.
fn iterate(
    map: &impl Fn(&Envelope) -> Envelope,
    mut env: Envelope,
    push: Option<Envelope>,
) -> Result<Envelope, CertificateFailure> {
    for _ in 0..1000 {
        let mut next = map(&env);
        if let Some(push) = &push {
            next = next.plus(push);
        }
        let tilt = next.roll.max(next.pitch);
        if !(tilt < 1.0 && next.is_finite()) {
            return Err(CertificateFailure::EnvelopeOpen { tilt });
        }
        let converged = next.max_relative_change(&env) < 1e-12;
        env = next;
        if converged {
            return Ok(env);
        }
    }
    let tilt = env.roll.max(env.pitch);
    Err(CertificateFailure::EnvelopeOpen { tilt })
}

/// One application of the envelope map: the residual bounds on `e`, then the sample bounds
/// they imply, then what can change inside one inner step.
fn envelope_map(
    p: &QuadrotorParams,
    pg: &PlanarGains,
    alt: &InnerLoop,
    yaw: &InnerLoop,
    e: &Envelope,
) -> (Envelope, Closed) {
    let eps = residual_bounds(p, e);
    let planar = pg.with_residual(&eps);
    let add = |loop_: &InnerLoop, eps: &[f64]| -> [f64; 7] {
        let mut out = [0.0; 7];
        for (g, &e) in loop_.gains.iter().zip(eps) {
            for (o, gi) in out.iter_mut().zip(g) {
                *o += gi * e;
            }
        }
        out
    };
    let a = add(alt, &[eps.vz]);
    let y = add(yaw, &[eps.yaw, eps.rate[2]]);
    let duty = (0..4)
        .map(|m| planar.duty[m] + a[2 + m] + y[2 + m])
        .fold(0.0, f64::max);
    let thrust_sum = planar.duty_sum + a[6] + y[6];
    let sample = Envelope {
        roll: planar.tilt[1],
        pitch: planar.tilt[0],
        yaw: y[0],
        rates: [planar.rate[1], planar.rate[0], y[1]],
        thrust_sum,
        duty,
    };
    let h = p.inner_dt;
    let [ix, iy, iz] = p.inertia;
    let (k, arm, c) = (p.motor_gain, p.arm, p.moment_coeff);
    let [wx, wy, wz] = e.rates;
    let tan = e.pitch.tan();
    let next = Envelope {
        roll: sample.roll + h * (wx + tan * (wy + wz)),
        pitch: sample.pitch + h * (wy + wz),
        yaw: sample.yaw + h * (wy + wz) / e.pitch.cos(),
        rates: [
            sample.rates[0] + h * ((iy - iz).abs() * wy * wz + 2.0 * k * arm * e.duty) / ix,
            sample.rates[1] + h * ((iz - ix).abs() * wx * wz + 2.0 * k * arm * e.duty) / iy,
            sample.rates[2] + h * ((ix - iy).abs() * wx * wy + 4.0 * k * c * e.duty) / iz,
        ],
        thrust_sum,
        duty,
    };
    // inside a step the position moves from the interpolated nominal at |v − v̄|, which moves
    // by at most the acceleration's bound over the step
    let accel = (p.gravity + eps.thrust) * (e.pitch.sin() + e.roll.sin());
    let e_residual = [0, 1].map(|i| planar.e[i] + h * (pg.v_linear[i] + planar.v[i] + h * accel));
    let closed = Closed {
        envelope: next,
        sample_tilt: [sample.pitch, sample.roll],
        duty,
        altitude: a[0] + h * a[1],
        e_residual,
    };
    (next, closed)
}

impl InnerLoopGains {
    fn altitude_dyn(&self) -> DMatrix<f64> {
        DMatrix::from_fn(4, 2, |i, j| self.altitude[(i, j)])
    }

    fn yaw_dyn(&self) -> DMatrix<f64> {
        DMatrix::from_fn(4, 2, |i, j| self.yaw[(i, j)])
    }
}

#[cfg(test)]
mod tests;
