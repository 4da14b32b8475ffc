//! The dense QP data, checked at construction.

use super::QpError;

/// A QP `min ½ zᵀHz + fᵀz  s.t.  G z <= b` in dense row-major storage: `H` is n×n, `G` is m×n.
/// The constructor checks every length, so a solver never indexes out of bounds.
#[derive(Debug, Clone, Copy)]
pub struct DenseQp<'a> {
    n: usize,
    m: usize,
    h: &'a [f64],
    f: &'a [f64],
    g: &'a [f64],
    b: &'a [f64],
}

impl<'a> DenseQp<'a> {
    /// The QP with `n` variables and `m` inequality rows; an error names the buffer whose length
    /// does not fit.
    pub fn new(
        n: usize,
        m: usize,
        h: &'a [f64],
        f: &'a [f64],
        g: &'a [f64],
        b: &'a [f64],
    ) -> Result<Self, QpError> {
        if n == 0 {
            return Err(QpError::NoVariables);
        }
        for (what, buf, expected) in [("H", h, n * n), ("f", f, n), ("G", g, m * n), ("b", b, m)] {
            check_len(what, buf.len(), expected)?;
        }
        Ok(Self { n, m, h, f, g, b })
    }

    /// Number of variables `n`.
    pub fn n(&self) -> usize {
        self.n
    }
    /// Number of inequality rows `m`.
    pub fn m(&self) -> usize {
        self.m
    }
    /// The Hessian, n×n row-major.
    pub fn h(&self) -> &'a [f64] {
        self.h
    }
    /// The linear term.
    pub fn f(&self) -> &'a [f64] {
        self.f
    }
    /// The constraint matrix, m×n row-major.
    pub fn g(&self) -> &'a [f64] {
        self.g
    }
    /// The right-hand side.
    pub fn b(&self) -> &'a [f64] {
        self.b
    }
    /// Row `i` of `G`.
    pub(crate) fn row(&self, i: usize) -> &'a [f64] {
        &self.g[i * self.n..(i + 1) * self.n]
    }
}

/// An error unless a buffer of `what` has `expected` entries.
pub(crate) fn check_len(what: &'static str, got: usize, expected: usize) -> Result<(), QpError> {
    if got == expected {
        Ok(())
    } else {
        Err(QpError::Dimension {
            what,
            expected,
            got,
        })
    }
}
