//! The nonlinear quadrotor of Section IV: a 12-state rigid body driven by four
//! motor duty cycles, stabilised by four discrete LQR inner loops at 1 ms (24)–(28) that track the
//! velocity reference of the position layer, altitude 5 m and yaw 0, with the thrust compensation
//! (29).

use super::Plant;
use crate::design::DesignError;
use crate::geometry::Vec2;
use crate::riccati::solve_dare;
use nalgebra::{DMatrix, SMatrix, SVector};

/// The 12-state vector `[x y z φ θ ψ vx vy vz ωx ωy ωz]`.
pub type State = SVector<f64, 12>;
/// The four duty cycles `[U1 U2 U3 U4]`.
pub type Inputs = SVector<f64, 4>;

/// Physical parameters and inner-loop tuning (Section IV, the paper's values by default).
#[derive(Debug, Clone, PartialEq)]
pub struct QuadrotorParams {
    /// Mass (kg).
    pub mass: f64,
    /// Motor gain: thrust `K U_i` (N per unit duty cycle).
    pub motor_gain: f64,
    /// Thrust-to-moment coefficient `C` (m).
    pub moment_coeff: f64,
    /// Arm length `L` (m).
    pub arm: f64,
    /// Inertia `Ix, Iy, Iz` (kg m²).
    pub inertia: [f64; 3],
    /// Gravity (m/s²).
    pub gravity: f64,
    /// Inner-loop period `Ts'` (s).
    pub inner_dt: f64,
    /// Altitude held (m).
    pub altitude: f64,
    /// LQR weights (28) of the altitude loop: `Q` diagonal.
    pub q_z: [f64; 2],
    /// LQR weight of the altitude loop: `R`.
    pub r_z: f64,
    /// LQR weights of the yaw loop: `Q` diagonal.
    pub q_yaw: [f64; 2],
    /// LQR weight of the yaw loop: `R`.
    pub r_yaw: f64,
    /// LQR weights of the pitch and roll loops: `Q` diagonal.
    pub q_tilt: [f64; 3],
    /// LQR weight of the pitch and roll loops: `R`.
    pub r_tilt: f64,
}

impl Default for QuadrotorParams {
    fn default() -> Self {
        Self {
            mass: 1.4,
            motor_gain: 12.0,
            moment_coeff: 4.0,
            arm: 0.2,
            inertia: [0.03, 0.03, 0.04],
            gravity: 9.81,
            inner_dt: 1e-3,
            altitude: 5.0,
            q_z: [1.0, 1.0],
            r_z: 1000.0,
            q_yaw: [1.0, 0.0],
            r_yaw: 100.0,
            q_tilt: [1.0, 1.0, 0.0],
            r_tilt: 10.0,
        }
    }
}

impl QuadrotorParams {
    /// Hover duty cycle `U_eq = m g / (4 K)`.
    pub fn hover_duty(&self) -> f64 {
        self.mass * self.gravity / (4.0 * self.motor_gain)
    }

    /// `Ẋ = f(X, U)`, the rigid-body model whose linearisation at hover is (22)–(27).
    pub fn dynamics(&self, x: &State, u: &Inputs) -> State {
        let (phi, theta, psi) = (x[3], x[4], x[5]);
        let (wx, wy, wz) = (x[9], x[10], x[11]);
        let [ix, iy, iz] = self.inertia;
        let k = self.motor_gain;
        let f = k * u.sum();
        let (sf, cf) = phi.sin_cos();
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = psi.sin_cos();
        let tt = st / ct;
        let mut d = State::zeros();
        d[0] = x[6];
        d[1] = x[7];
        d[2] = x[8];
        d[3] = wx + sf * tt * wy + cf * tt * wz;
        d[4] = cf * wy - sf * wz;
        d[5] = (sf * wy + cf * wz) / ct;
        d[6] = f / self.mass * (cf * st * cp + sf * sp);
        d[7] = f / self.mass * (cf * st * sp - sf * cp);
        d[8] = f / self.mass * cf * ct - self.gravity;
        d[9] = ((iy - iz) * wy * wz + k * self.arm * (u[0] - u[1])) / ix;
        d[10] = ((iz - ix) * wx * wz + k * self.arm * (u[2] - u[3])) / iy;
        d[11] = ((ix - iy) * wx * wy + k * self.moment_coeff * (-u[0] - u[1] + u[2] + u[3])) / iz;
        d
    }

    /// The continuous linear subsystems (24)–(27) as `(A, B)` with the four duty-cycle deviations
    /// as inputs: pitch `[vx θ ωy]`, roll `[vy φ ωx]`, altitude `[z vz]`, yaw `[ψ ωz]`.
    pub fn subsystems(&self) -> [(DMatrix<f64>, DMatrix<f64>); 4] {
        let g = self.gravity;
        let [ix, iy, iz] = self.inertia;
        let (k, l, c, m) = (self.motor_gain, self.arm, self.moment_coeff, self.mass);
        let pitch_a = DMatrix::from_row_slice(3, 3, &[0.0, g, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
        let pitch_b = DMatrix::from_row_slice(
            3,
            4,
            &[0.0; 8]
                .iter()
                .copied()
                .chain([0.0, 0.0, 1.0, -1.0].map(|v| v * k * l / iy))
                .collect::<Vec<_>>(),
        );
        let roll_a = DMatrix::from_row_slice(3, 3, &[0.0, -g, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
        let roll_b = DMatrix::from_row_slice(
            3,
            4,
            &[0.0; 8]
                .iter()
                .copied()
                .chain([1.0, -1.0, 0.0, 0.0].map(|v| v * k * l / ix))
                .collect::<Vec<_>>(),
        );
        let alt_a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let alt_b =
            DMatrix::from_row_slice(2, 4, &[0.0, 0.0, 0.0, 0.0, k / m, k / m, k / m, k / m]);
        let yaw_a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let s = k * c / iz;
        let yaw_b = DMatrix::from_row_slice(2, 4, &[0.0, 0.0, 0.0, 0.0, -s, -s, s, s]);
        [
            (pitch_a, pitch_b),
            (roll_a, roll_b),
            (alt_a, alt_b),
            (yaw_a, yaw_b),
        ]
    }
}

/// Zero-order-hold discretisation `(e^{A dt}, ∫₀^dt e^{As} ds B)` via the exponential of the
/// augmented matrix `[[A, B], [0, 0]] dt`.
pub fn zero_order_hold(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    dt: f64,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let (n, m) = (a.nrows(), b.ncols());
    let mut aug = DMatrix::zeros(n + m, n + m);
    aug.view_mut((0, 0), (n, n)).copy_from(&(a * dt));
    aug.view_mut((0, n), (n, m)).copy_from(&(b * dt));
    let e = aug.exp();
    (
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, m)).into_owned(),
    )
}

/// The four discrete LQR gains of (28) (each 4 × subsystem states, `u = −K (x − x_ref)`).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct InnerLoopGains {
    /// Pitch loop on `[vx − v_ref,x, θ, ωy]`.
    pub pitch: SMatrix<f64, 4, 3>,
    /// Roll loop on `[vy − v_ref,y, φ, ωx]`.
    pub roll: SMatrix<f64, 4, 3>,
    /// Altitude loop on `[z − z_ref, vz]`.
    pub altitude: SMatrix<f64, 4, 2>,
    /// Yaw loop on `[ψ, ωz]`.
    pub yaw: SMatrix<f64, 4, 2>,
    /// Spectral radius of each closed loop (pitch, roll, altitude, yaw).
    pub closed_loop_radius: [f64; 4],
}

impl InnerLoopGains {
    /// Discretises (24)–(27) at `inner_dt` and solves the four LQRs with the project's Riccati
    /// solver.
    pub fn design(p: &QuadrotorParams) -> Result<Self, DesignError> {
        let [pitch, roll, alt, yaw] = p.subsystems();
        let weights = |q: &[f64], r: f64| {
            (
                DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(q)),
                DMatrix::identity(4, 4) * r,
            )
        };
        let solve = |(a, b): &(DMatrix<f64>, DMatrix<f64>), q: &[f64], r: f64| {
            let (ad, bd) = zero_order_hold(a, b, p.inner_dt);
            let (qm, rm) = weights(q, r);
            solve_dare(&ad, &bd, &qm, &rm)
        };
        let lp = solve(&pitch, &p.q_tilt, p.r_tilt)?;
        let lr = solve(&roll, &p.q_tilt, p.r_tilt)?;
        let la = solve(&alt, &p.q_z, p.r_z)?;
        let ly = solve(&yaw, &p.q_yaw, p.r_yaw)?;
        Ok(Self {
            pitch: SMatrix::from_fn(|i, j| lp.gain[(i, j)]),
            roll: SMatrix::from_fn(|i, j| lr.gain[(i, j)]),
            altitude: SMatrix::from_fn(|i, j| la.gain[(i, j)]),
            yaw: SMatrix::from_fn(|i, j| ly.gain[(i, j)]),
            closed_loop_radius: [
                lp.closed_loop_radius,
                lr.closed_loop_radius,
                la.closed_loop_radius,
                ly.closed_loop_radius,
            ],
        })
    }
}

/// One logged sample of a quadrotor: time, state, duty cycles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadrotorSample {
    /// Time (s).
    pub t: f64,
    /// The state.
    pub state: State,
    /// The duty cycles applied over the inner step that ended at `t`.
    pub duty: Inputs,
}

/// A quadrotor with its inner loops: a [`Plant`] driven by velocity references.
#[derive(Debug, Clone)]
pub struct Quadrotor {
    params: QuadrotorParams,
    gains: InnerLoopGains,
    state: State,
    t: f64,
    clamped: usize,
    log_every: usize,
    inner_steps: usize,
    log: Vec<QuadrotorSample>,
}

impl Quadrotor {
    /// A quadrotor hovering at the held altitude above `position`, with its gains designed.
    pub fn new(params: QuadrotorParams, position: Vec2) -> Result<Self, DesignError> {
        let gains = InnerLoopGains::design(&params)?;
        Ok(Self::with_gains(params, gains, position))
    }

    /// The same with gains already designed (they depend only on the parameters).
    pub fn with_gains(params: QuadrotorParams, gains: InnerLoopGains, position: Vec2) -> Self {
        let mut state = State::zeros();
        state[0] = position.x;
        state[1] = position.y;
        state[2] = params.altitude;
        Self {
            params,
            gains,
            state,
            t: 0.0,
            clamped: 0,
            log_every: 0,
            inner_steps: 0,
            log: Vec::new(),
        }
    }

    /// Logs every `every`-th inner step (0: no log).
    pub fn log_every(mut self, every: usize) -> Self {
        self.log_every = every;
        if every > 0 {
            self.log.push(QuadrotorSample {
                t: 0.0,
                state: self.state,
                duty: Inputs::repeat(self.params.hover_duty()),
            });
        }
        self
    }

    /// The full state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The logged samples not yet taken by [`Quadrotor::take_samples`].
    pub fn samples(&self) -> &[QuadrotorSample] {
        &self.log
    }

    /// Hands over the samples logged since the last call (all of them at the first): a run that
    /// writes its log as it goes keeps one control period's samples in memory, not the whole
    /// flight's (136 bytes a millisecond an agent).
    pub fn take_samples(&mut self) -> Vec<QuadrotorSample> {
        let room = self.log.len();
        std::mem::replace(&mut self.log, Vec::with_capacity(room))
    }

    /// Inner steps whose duty cycles were clamped to `[0, 1]` (actuator saturation) so far.
    pub fn clamped_steps(&self) -> usize {
        self.clamped
    }

    /// Its parameters.
    pub fn params(&self) -> &QuadrotorParams {
        &self.params
    }

    /// The inner loops' duty cycles (29) for the velocity reference `v_ref`, before clamping.
    pub fn inner_control(&self, v_ref: Vec2) -> Inputs {
        let x = &self.state;
        let p = &self.params;
        let pitch = SVector::<f64, 3>::new(x[6] - v_ref.x, x[4], x[10]);
        let roll = SVector::<f64, 3>::new(x[7] - v_ref.y, x[3], x[9]);
        let alt = SVector::<f64, 2>::new(x[2] - p.altitude, x[8]);
        let yaw = SVector::<f64, 2>::new(x[5], x[11]);
        let u = -(self.gains.pitch * pitch
            + self.gains.roll * roll
            + self.gains.altitude * alt
            + self.gains.yaw * yaw);
        // (29): T + 4 K u_angle = m g with T = m g cos θ cos φ
        let mg = p.mass * p.gravity;
        let u_angle = (mg - mg * x[4].cos() * x[3].cos()) / (4.0 * p.motor_gain);
        u.add_scalar(p.hover_duty() + u_angle)
    }

    fn rk4(&self, x: &State, u: &Inputs, h: f64) -> State {
        let p = &self.params;
        let k1 = p.dynamics(x, u);
        let k2 = p.dynamics(&(x + k1 * (h / 2.0)), u);
        let k3 = p.dynamics(&(x + k2 * (h / 2.0)), u);
        let k4 = p.dynamics(&(x + k3 * h), u);
        x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
    }
}

impl Plant for Quadrotor {
    fn position(&self) -> Vec2 {
        Vec2::new(self.state[0], self.state[1])
    }

    fn advance(&mut self, command: Vec2, dt: f64) {
        let h = self.params.inner_dt;
        let n = (dt / h).round().max(1.0) as usize;
        for _ in 0..n {
            let raw = self.inner_control(command);
            let duty = raw.map(|v| {
                if v.is_finite() {
                    v.clamp(0.0, 1.0)
                } else {
                    0.0
                }
            });
            if duty != raw {
                self.clamped += 1;
            }
            self.state = self.rk4(&self.state, &duty, h);
            self.t += h;
            self.inner_steps += 1;
            if self.log_every > 0 && self.inner_steps % self.log_every == 0 {
                self.log.push(QuadrotorSample {
                    t: self.t,
                    state: self.state,
                    duty,
                });
            }
        }
    }

    fn altitude_error(&self) -> Option<f64> {
        Some((self.state[2] - self.params.altitude).abs())
    }
}
