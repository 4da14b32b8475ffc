//! The reference QP solver: Clarabel's interior-point method on the same dense problem.

use super::{DenseQp, QpStatus};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

/// Solves the QP with Clarabel into `x`. Allocates: the reference, not the hot path.
pub fn solve_with_clarabel(qp: &DenseQp, x: &mut [f64]) -> QpStatus {
    let (n, m) = (qp.n, qp.m);
    // P: upper triangle of H, column by column
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for c in 0..n {
        for r in 0..=c {
            let v = 0.5 * (qp.h[r * n + c] + qp.h[c * n + r]);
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
            let v = qp.g[r * n + c];
            if v != 0.0 {
                rowval.push(r);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    let a = CscMatrix::new(m, n, colptr, rowval, nzval);
    let cones = [SupportedConeT::NonnegativeConeT(m)];
    let Ok(settings) = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-12)
        .tol_gap_rel(1e-12)
        .tol_feas(1e-12)
        .tol_ktratio(1e-10)
        .max_iter(400)
        .build()
    else {
        return QpStatus::Failed;
    };
    let Ok(mut solver) = DefaultSolver::new(&p, qp.f, &a, qp.b, &cones, settings) else {
        return QpStatus::Failed;
    };
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            x.copy_from_slice(&solver.solution.x);
            QpStatus::Optimal
        }
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            QpStatus::Infeasible
        }
        _ => QpStatus::Failed,
    }
}
