//! Errors of the QP layer: malformed problem data, found before any solve.

use thiserror::Error;

/// What is wrong with a QP's data.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum QpError {
    /// A buffer has the wrong length for the problem's dimensions.
    #[error("{what} has {got} entries; the problem's dimensions need {expected}")]
    Dimension {
        /// Which buffer (`"H"`, `"f"`, `"G"`, `"b"`, `"z"`).
        what: &'static str,
        /// Entries expected.
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// The problem has no variable.
    #[error("a QP needs at least one variable")]
    NoVariables,
    /// The Hessian is not (numerically) positive definite.
    #[error("the Hessian is not positive definite (pivot {pivot} of its Cholesky factor)")]
    NotPositiveDefinite {
        /// The 0-based pivot where the factorisation broke down.
        pivot: usize,
    },
}
