use super::Vec2;
use crate::Error;

/// The closed half-plane `{ x : normal · x <= offset }`, with a unit normal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfPlane {
    /// Unit outward normal.
    pub normal: Vec2,
    /// Offset: the signed distance of the boundary line from the origin along `normal`.
    pub offset: f64,
}

impl HalfPlane {
    /// `{ x : n · x <= b }`, normalised so that `|n| = 1`.
    pub fn new(n: Vec2, b: f64) -> Result<Self, Error> {
        let len = n.norm();
        if !(len.is_finite() && b.is_finite()) {
            return Err(Error::NotFinite {
                what: "half-plane".into(),
                value: len + b,
            });
        }
        if len == 0.0 {
            return Err(Error::ZeroNormal);
        }
        Ok(Self {
            normal: n / len,
            offset: b / len,
        })
    }

    /// Signed distance of `p` to the boundary line: negative inside, positive outside.
    #[inline]
    pub fn value(&self, p: Vec2) -> f64 {
        self.normal.dot(&p) - self.offset
    }

    /// Whether `p` lies in the closed half-plane.
    #[inline]
    pub fn contains(&self, p: Vec2) -> bool {
        self.value(p) <= 0.0
    }

    /// The same half-plane moved inwards by `d` (outwards when `d < 0`).
    #[inline]
    pub fn shrunk(&self, d: f64) -> Self {
        Self {
            normal: self.normal,
            offset: self.offset - d,
        }
    }
}
