//! The reference QP solver: Clarabel's interior-point method on the same dense problem.

use super::problem::check_len;
use super::{DenseQp, QpError, QpSolution, QpStatus};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Solves the QP with Clarabel into `x` (an error when `x` does not have `n` entries).
/// Allocates: the reference, not the hot path.
pub fn solve_with_clarabel(qp: &DenseQp, x: &mut [f64]) -> Result<QpSolution, QpError> {
    let (n, m) = (qp.n(), qp.m());
    check_len("z", x.len(), n)?;
    let (h, g) = (qp.h(), qp.g());
    // P: upper triangle of H, column by column
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for c in 0..n {
        for r in 0..=c {
            let v = 0.5 * (h[r * n + c] + h[c * n + r]);
            if v != 0.0 {
                rowval.push(r);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    let p = CscMatrix::new(n, n, colptr, rowval, nzval);
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for c in 0..n {
        for r in 0..m {
            let v = g[r * n + c];
            if v != 0.0 {
                rowval.push(r);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    let a = CscMatrix::new(m, n, colptr, rowval, nzval);
    let cones = [SupportedConeT::NonnegativeConeT(m)];
    let settings = DefaultSettings {
        verbose: false,
        tol_gap_abs: 1e-12,
        tol_gap_rel: 1e-12,
        tol_feas: 1e-12,
        tol_ktratio: 1e-10,
        max_iter: 400,
        ..DefaultSettings::default()
    };
    let failed = QpSolution {
        status: QpStatus::NumericalError,
        iterations: 0,
    };
    // the data were checked by `DenseQp::new`: a refusal is Clarabel's numerical judgement
    crate::blas::single_threaded();
    let Ok(mut solver) = DefaultSolver::new(&p, qp.f(), &a, qp.b(), &cones, settings) else {
        return Ok(failed);
    };
    solver.solve();
    let status = match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            x.copy_from_slice(&solver.solution.x);
            QpStatus::Optimal
        }
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            QpStatus::Infeasible
        }
        SolverStatus::MaxIterations => QpStatus::MaxIterations,
        _ => QpStatus::NumericalError,
    };
    Ok(QpSolution {
        status,
        iterations: solver.info.iterations as usize,
    })
}
