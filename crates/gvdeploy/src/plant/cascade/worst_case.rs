//! The admissible measurement-error sequence that maximises an agent's own `|x − x̄|`: on each
//! axis `i`, with `h_i(k)` the impulse response from `r_i` to `e_i = x_i − x̄_i` at the phase
//! where its ℓ1 norm is largest, the block `r_i(k) = a_i sign(h_i(n − 1 − k))`, `k = 0..n`,
//! drives `e_i` at the end of the block to `a_i Σ_k |h_i(k)|` (the ℓ1 bound, to the tail left
//! out). `n` holds 99.9 % of the ℓ1 norm; repeated, every block ends near the worst case.

use super::certify::PlanarLoop;
use super::responses::settle_periods;
use crate::plant::quadrotor::{InnerLoopGains, QuadrotorParams};
use nalgebra::{Matrix2, Matrix4, Vector4};

/// The share of the ℓ1 norm a block holds.
const HELD: f64 = 0.999;

/// The most periods a block may last.
const MAX_BLOCK: usize = 100_000;

/// Per axis, one block of worst-case errors (m, one value a period) for a quadrotor's loop.
pub fn worst_case_errors(
    p: &QuadrotorParams,
    gains: &InnerLoopGains,
    ts: f64,
    k: &Matrix2<f64>,
    l: &Matrix2<f64>,
    half_extent: [f64; 2],
) -> [Vec<f64>; 2] {
    let planar = PlanarLoop::new(p, gains, ts, k, l);
    let radius = planar.spectral_radius();
    let periods = settle_periods(radius.min(0.999_999), planar.steps())
        .unwrap_or(MAX_BLOCK / 10)
        .min(MAX_BLOCK);
    [0, 1].map(|i| block(&planar.error_response(i, periods), half_extent[i]))
}

/// The same for model (1): `e⁺ = e + Ts K ê`, `ê⁺ = (I + Ts K − L) ê + L e + L r`.
pub fn worst_case_errors_point_mass(
    ts: f64,
    k: &Matrix2<f64>,
    l: &Matrix2<f64>,
    half_extent: [f64; 2],
) -> [Vec<f64>; 2] {
    let mut a = Matrix4::identity();
    let obs = Matrix2::identity() + k * ts - l;
    for i in 0..2 {
        for j in 0..2 {
            a[(i, 2 + j)] = ts * k[(i, j)];
            a[(2 + i, 2 + j)] = obs[(i, j)];
            a[(2 + i, j)] = l[(i, j)];
        }
    }
    [0, 1].map(|axis| {
        let mut z = Vector4::zeros();
        for j in 0..2 {
            z[2 + j] = l[(j, axis)];
        }
        let mut h = vec![0.0];
        let (mut total, mut peak) = (0.0f64, 0.0f64);
        while h.len() < MAX_BLOCK {
            h.push(z[axis]);
            total += z[axis].abs();
            peak = peak.max(z.amax());
            if h.len() > 10 && z.amax() < 1e-15 * peak.max(1e-300) {
                break;
            }
            z = a * z;
        }
        let _ = total;
        block(&[h], half_extent[axis])
    })
}

/// The block of one axis from its responses `h[phase][k]`.
fn block(h: &[Vec<f64>], a: f64) -> Vec<f64> {
    let l1 = |v: &Vec<f64>| v.iter().map(|x| x.abs()).sum::<f64>();
    let Some(worst) = h.iter().max_by(|x, y| l1(x).total_cmp(&l1(y))) else {
        return vec![0.0];
    };
    let total = l1(worst);
    let mut held = 0.0;
    let mut n = worst.len();
    for (k, x) in worst.iter().enumerate() {
        held += x.abs();
        if held >= HELD * total {
            n = k + 1;
            break;
        }
    }
    (0..n.max(1))
        .map(|k| {
            let x = worst.get(n - 1 - k).copied().unwrap_or(0.0);
            if x < 0.0 {
                -a
            } else {
                a
            }
        })
        .collect()
}
