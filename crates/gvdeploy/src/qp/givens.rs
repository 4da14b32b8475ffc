//! The Givens rotation of the Goldfarb–Idnani factor updates, in the form of QuadProg++: one
//! helper instead of a copy per update.

/// A rotation that maps `(a, b)` to `(h, 0)` with `h = ±hypot(a, b)`, its cosine made
/// non-negative; `None` when `a = b = 0` (nothing to rotate).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Givens {
    c: f64,
    s: f64,
    /// `s / (1 + c)`, for the update in the form of Powell's implementation.
    xny: f64,
}

impl Givens {
    /// The rotation zeroing `b` against `a`, and the new value of `a`.
    pub(crate) fn zeroing(a: f64, b: f64) -> Option<(Self, f64)> {
        let h = a.hypot(b);
        if h == 0.0 {
            return None;
        }
        let (mut c, mut s) = (a / h, b / h);
        let mut new_a = h;
        if c < 0.0 {
            c = -c;
            s = -s;
            new_a = -h;
        }
        Some((
            Self {
                c,
                s,
                xny: s / (1.0 + c),
            },
            new_a,
        ))
    }

    /// Applies the rotation to the pair `(x, y)`.
    #[inline]
    pub(crate) fn apply(&self, x: &mut f64, y: &mut f64) {
        let (t1, t2) = (*x, *y);
        let a = t1 * self.c + t2 * self.s;
        *x = a;
        *y = self.xny * (t1 + a) - t2;
    }
}

#[cfg(test)]
mod tests {
    use super::Givens;

    #[test]
    fn zeroes_the_second_entry_and_preserves_norms() {
        for (a, b) in [(3.0, 4.0), (-3.0, 4.0), (0.0, -2.0), (1e-300, 1e-300)] {
            let (g, h) = Givens::zeroing(a, b).unwrap();
            let (mut x, mut y) = (a, b);
            g.apply(&mut x, &mut y);
            assert!((x - h).abs() <= 1e-12 * h.abs(), "{a} {b}: {x} vs {h}");
            assert!(y.abs() <= 1e-12 * h.abs(), "{a} {b}: {y}");
            // a second vector keeps its length
            let (mut u, mut v) = (0.3, -1.7);
            g.apply(&mut u, &mut v);
            assert!(((u * u + v * v).sqrt() - (0.09f64 + 2.89).sqrt()).abs() < 1e-12);
        }
        assert!(Givens::zeroing(0.0, 0.0).is_none());
    }
}
