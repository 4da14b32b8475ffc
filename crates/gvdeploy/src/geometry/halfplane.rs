//! The closed half-plane, the unit of every clip.

use super::{GeometryError, Vec2};

/// The closed half-plane `{ x : normal · x <= offset }`, with a unit normal (an invariant: the
/// fields are private, and every constructor normalises or checks).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfPlane {
    normal: Vec2,
    offset: f64,
}

impl HalfPlane {
    /// `{ x : n · x <= b }`, normalised so that `|n| = 1`; non-finite data and a zero normal are
    /// errors.
    pub fn new(n: Vec2, b: f64) -> Result<Self, GeometryError> {
        if let Some(&value) = n.iter().chain([b].iter()).find(|v| !v.is_finite()) {
            return Err(GeometryError::NotFinite { value });
        }
        let len = n.norm();
        if len == 0.0 {
            return Err(GeometryError::ZeroNormal);
        }
        Ok(Self {
            normal: n / len,
            offset: b / len,
        })
    }

    /// A half-plane from a normal the caller knows to be of unit length.
    #[inline]
    pub(crate) fn from_unit(normal: Vec2, offset: f64) -> Self {
        debug_assert!((normal.norm() - 1.0).abs() < 1e-9);
        Self { normal, offset }
    }

    /// The unit outward normal.
    #[inline]
    pub fn normal(&self) -> Vec2 {
        self.normal
    }

    /// The offset: the signed distance of the boundary line from the origin along the normal.
    #[inline]
    pub fn offset(&self) -> f64 {
        self.offset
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
