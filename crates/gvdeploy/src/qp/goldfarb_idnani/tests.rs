//! The add and drop steps keep the factor invariants, and solves agree with a brute force over
//! active sets on random small QPs.

use super::*;

/// A random positive definite Hessian `A Aᵀ + I` and random rows, seeded.
fn random_qp(seed: u64, n: usize, m: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let a: Vec<f64> = (0..n * n).map(|_| next()).collect();
    let mut h = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            h[i * n + j] = (0..n).map(|k| a[i * n + k] * a[j * n + k]).sum::<f64>();
        }
        h[i * n + i] += 1.0;
    }
    let f = (0..n).map(|_| 3.0 * next()).collect();
    let g = (0..m * n).map(|_| next()).collect();
    let b = (0..m).map(|_| next()).collect();
    (h, f, g, b)
}

/// `Jᵀ (−g_i)` for the active rows is `[R; 0]`, upper triangular, and `J Jᵀ = H⁻¹`.
fn check_invariants(s: &GoldfarbIdnani, h: &[f64], g: &[f64]) {
    let n = s.n;
    // J Jᵀ H = I
    for i in 0..n {
        for c in 0..n {
            let v: f64 = (0..n)
                .map(|k| {
                    let jjt: f64 = (0..n).map(|l| s.j[i * n + l] * s.j[k * n + l]).sum();
                    jjt * h[k * n + c]
                })
                .sum();
            let want = if i == c { 1.0 } else { 0.0 };
            assert!((v - want).abs() < 1e-9, "J Jᵀ H at ({i}, {c}) = {v}");
        }
    }
    for (col, &row) in s.active.iter().enumerate() {
        for i in 0..n {
            let d: f64 = -(0..n).map(|k| s.j[k * n + i] * g[row * n + k]).sum::<f64>();
            let want = if i <= col { s.r[i * n + col] } else { 0.0 };
            assert!((d - want).abs() < 1e-9, "Jᵀ n_{row} at {i}: {d} vs {want}");
        }
    }
}

#[test]
fn adding_and_dropping_constraints_keeps_the_factors() {
    for seed in 0..40 {
        let (n, m) = (4, 4);
        let (h, f, g, b) = random_qp(seed, n, m);
        let qp = DenseQp::new(n, m, &h, &f, &g, &b).unwrap();
        let mut s = GoldfarbIdnani::new(n, &h, QpSettings::default()).unwrap();
        s.ensure(m);
        s.j.copy_from_slice(&s.j0);
        let mut x = vec![0.0; n];
        let mut r_norm = 1.0;
        for ip in 0..m {
            assert!(
                s.force_add(&qp, ip, &mut x, &mut r_norm),
                "seed {seed}: add {ip}"
            );
            check_invariants(&s, &h, &g);
        }
        // drop from the middle, then the front, then the end
        for k in [1, 0, 1] {
            s.delete(k);
            check_invariants(&s, &h, &g);
        }
        assert_eq!(s.active.len(), 1);
    }
}

/// The optimum by brute force: for every subset of rows taken as equalities, the KKT point, kept
/// when primal and dual feasible.
fn brute_force(n: usize, m: usize, h: &[f64], f: &[f64], g: &[f64], b: &[f64]) -> Option<Vec<f64>> {
    use nalgebra::{DMatrix, DVector};
    let hm = DMatrix::from_row_slice(n, n, h);
    let mut best: Option<(f64, Vec<f64>)> = None;
    for mask in 0u32..(1 << m) {
        let rows: Vec<usize> = (0..m).filter(|i| mask & (1 << i) != 0).collect();
        let k = rows.len();
        let mut kkt = DMatrix::zeros(n + k, n + k);
        let mut rhs = DVector::zeros(n + k);
        kkt.view_mut((0, 0), (n, n)).copy_from(&hm);
        for i in 0..n {
            rhs[i] = -f[i];
        }
        for (c, &r) in rows.iter().enumerate() {
            for i in 0..n {
                kkt[(i, n + c)] = g[r * n + i];
                kkt[(n + c, i)] = g[r * n + i];
            }
            rhs[n + c] = b[r];
        }
        let Some(sol) = kkt.lu().solve(&rhs) else {
            continue;
        };
        let z: Vec<f64> = (0..n).map(|i| sol[i]).collect();
        let primal =
            (0..m).all(|r| (0..n).map(|i| g[r * n + i] * z[i]).sum::<f64>() <= b[r] + 1e-9);
        let dual = (0..k).all(|c| sol[n + c] >= -1e-9);
        if primal && dual {
            let cost: f64 = (0..n)
                .map(|i| {
                    0.5 * z[i] * (0..n).map(|j| h[i * n + j] * z[j]).sum::<f64>() + f[i] * z[i]
                })
                .sum();
            if best.as_ref().is_none_or(|(c, _)| cost < *c) {
                best = Some((cost, z));
            }
        }
    }
    best.map(|(_, z)| z)
}

#[test]
fn random_small_qps_match_the_brute_force() {
    let mut optimal = 0;
    for seed in 0..300 {
        let n = 2 + (seed as usize % 3);
        let m = 1 + (seed as usize % 7);
        let (h, f, g, b) = random_qp(1000 + seed, n, m);
        let qp = DenseQp::new(n, m, &h, &f, &g, &b).unwrap();
        let mut s = GoldfarbIdnani::new(n, &h, QpSettings::default()).unwrap();
        let mut z = vec![0.0; n];
        let sol = s.solve(&qp, &mut z).unwrap();
        match (sol.status, brute_force(n, m, &h, &f, &g, &b)) {
            (QpStatus::Optimal, Some(want)) => {
                optimal += 1;
                for i in 0..n {
                    assert!(
                        (z[i] - want[i]).abs() < 1e-7,
                        "seed {seed}: {z:?} vs {want:?}"
                    );
                }
            }
            (QpStatus::Infeasible, None) => {}
            (status, want) => panic!("seed {seed}: {status:?} but brute force {want:?}"),
        }
    }
    assert!(optimal > 150, "{optimal} optimal cases");
}

#[test]
fn mismatched_dimensions_are_errors() {
    let h = [1.0, 0.0, 0.0, 1.0];
    assert_eq!(
        GoldfarbIdnani::new(3, &h, QpSettings::default()).unwrap_err(),
        QpError::Dimension {
            what: "H",
            expected: 9,
            got: 4
        }
    );
    assert!(matches!(
        GoldfarbIdnani::new(2, &[1.0, 0.0, 0.0, -1.0], QpSettings::default()),
        Err(QpError::NotPositiveDefinite { pivot: 1 })
    ));
    assert!(DenseQp::new(2, 2, &h, &[0.0; 2], &[1.0; 3], &[0.0; 2]).is_err());
    let mut s = GoldfarbIdnani::new(2, &h, QpSettings::default()).unwrap();
    let qp = DenseQp::new(2, 1, &h, &[0.0; 2], &[1.0; 2], &[0.0]).unwrap();
    assert!(s.solve(&qp, &mut [0.0; 3]).is_err());
}
