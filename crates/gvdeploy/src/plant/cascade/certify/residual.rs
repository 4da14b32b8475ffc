//! The nonlinear residual of the quadrotor against its hover linearisation (22)–(27), bounded
//! in closed form on a box envelope of its tilts, yaw, body rates and duty cycles.
//!
//! With `U = U_eq + u + u_c 1` (`u` the LQRs' duties, `u_c = m g (1 − cθ cφ) / (4K)` the
//! compensation (29)), the thrust is `F = m g (2 − cθ cφ) + K Σu`, and `Ẋ = A X + B u + d`:
//!
//! ```text
//! d_vx = (F/m)(cφ sθ cψ + sφ sψ) − g θ          d_φ = sφ tθ ωy + cφ tθ ωz
//! d_vy = (F/m)(cφ sθ sψ − sφ cψ) + g φ          d_θ = (cφ − 1) ωy − sφ ωz
//! d_vz = −g (1 − cθcφ)² − (K/m) Σu (1 − cθcφ)    d_ψ = (sφ ωy + cφ ωz)/cθ − ωz
//! d_ωx = (Iy − Iz) ωy ωz / Ix,  d_ωy = (Iz − Ix) ωx ωz / Iy,  d_ωz = (Ix − Iy) ωx ωy / Iz
//! ```
//!
//! (the compensation cancels in the torques). Each bound below uses only `|sin t| ≤ sin T`,
//! `cos t ≥ cos T`, `|t − sin t| ≤ T − sin T` and `|tan t| ≤ tan T` for `|t| ≤ T < π/2`.

use crate::plant::quadrotor::QuadrotorParams;

/// A box envelope of the states the residual depends on (continuous time), and of the duty
/// cycles (held over each inner step).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Envelope {
    /// `|φ|` (rad).
    pub roll: f64,
    /// `|θ|` (rad).
    pub pitch: f64,
    /// `|ψ|` (rad).
    pub yaw: f64,
    /// `|ωx|, |ωy|, |ωz|` (rad/s).
    pub rates: [f64; 3],
    /// `|Σ u|`, the LQRs' total duty deviation.
    pub thrust_sum: f64,
    /// `max_m |u_m|`, the LQRs' largest duty deviation.
    pub duty: f64,
}

/// Bounds on the residual of each state's derivative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Residuals {
    /// On `v̇x`, `v̇y`, `v̇z` (m/s²).
    pub vx: f64,
    /// See `vx`.
    pub vy: f64,
    /// See `vx`.
    pub vz: f64,
    /// On `φ̇`, `θ̇`, `ψ̇` (rad/s).
    pub roll: f64,
    /// See `roll`.
    pub pitch: f64,
    /// See `roll`.
    pub yaw: f64,
    /// On `ω̇x, ω̇y, ω̇z` (rad/s²).
    pub rate: [f64; 3],
    /// On `|F/m − g|` (m/s²).
    pub thrust: f64,
}

/// The residual bounds on envelope `e` (requires tilts below π/2).
pub fn residual_bounds(p: &QuadrotorParams, e: &Envelope) -> Residuals {
    let g = p.gravity;
    let (sp, cp) = e.roll.sin_cos();
    let (st, ct) = e.pitch.sin_cos();
    let (sy, cy) = e.yaw.min(std::f64::consts::FRAC_PI_2).sin_cos();
    let tt = e.pitch.tan();
    let km = p.motor_gain / p.mass;
    let cm = ct * cp;
    let thrust = km * e.thrust_sum + g * (1.0 - cm);
    let [ix, iy, iz] = p.inertia;
    let [wx, wy, wz] = e.rates;
    Residuals {
        vx: thrust * (st + sp * sy) + g * ((e.pitch - st) + (1.0 - cp * cy) * st + sp * sy),
        vy: thrust * (st * sy + sp) + g * ((e.roll - sp) + sp * (1.0 - cy) + st * sy),
        vz: g * (1.0 - cm).powi(2) + km * e.thrust_sum * (1.0 - cm),
        roll: tt * (sp * wy + wz),
        pitch: (1.0 - cp) * wy + sp * wz,
        yaw: sp * wy / ct + wz * (1.0 - cp).max(1.0 / ct - 1.0),
        rate: [
            (iy - iz).abs() * wy * wz / ix,
            (iz - ix).abs() * wx * wz / iy,
            (ix - iy).abs() * wx * wy / iz,
        ],
        thrust,
    }
}

impl Envelope {
    fn fields(&self) -> [f64; 8] {
        let [a, b, c] = self.rates;
        [
            self.roll,
            self.pitch,
            self.yaw,
            a,
            b,
            c,
            self.thrust_sum,
            self.duty,
        ]
    }

    pub(super) fn is_finite(&self) -> bool {
        self.fields().iter().all(|v| v.is_finite())
    }

    pub(super) fn max_relative_change(&self, before: &Self) -> f64 {
        let (a, b) = (self.fields(), before.fields());
        a.iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs() / x.abs().max(1e-300))
            .fold(0.0, f64::max)
    }

    fn from_fields(f: [f64; 8]) -> Self {
        Self {
            roll: f[0],
            pitch: f[1],
            yaw: f[2],
            rates: [f[3], f[4], f[5]],
            thrust_sum: f[6],
            duty: f[7],
        }
    }

    /// Every field times `eta`, plus `1e-12`.
    pub(super) fn scaled(&self, eta: f64) -> Self {
        Self::from_fields(self.fields().map(|v| v * eta + 1e-12))
    }

    /// The sum, field by field.
    pub(super) fn plus(&self, other: &Self) -> Self {
        let (a, b) = (self.fields(), other.fields());
        Self::from_fields(std::array::from_fn(|i| a[i] + b[i]))
    }

    /// Every field strictly below `other`'s.
    pub(super) fn strictly_inside(&self, other: &Self) -> bool {
        let (a, b) = (self.fields(), other.fields());
        a.iter().zip(&b).all(|(x, y)| x < y)
    }
}
