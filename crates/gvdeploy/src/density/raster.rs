//! A density given as a raster: a grid of constant values over a rectangle (a map of where
//! targets are likely), zero outside it. Its integrals over a convex polygon are exact: the
//! polygon clipped to each grid cell it meets, each piece's own moments times the cell's value.

use super::moments::{uniform, Moments};
use crate::geometry::{ConvexPolygon, Vec2};

/// `values[r * cols + c]` over the cell `[lo + (c, r)·size, lo + (c + 1, r + 1)·size]`, row 0
/// the southmost.
#[derive(Debug, Clone, PartialEq)]
pub struct Raster {
    /// The south-west corner of the grid (m).
    pub lo: Vec2,
    /// The north-east corner (m).
    pub hi: Vec2,
    /// Cells per row.
    pub cols: usize,
    /// Rows.
    pub rows: usize,
    /// The values (mass per m²), row by row from the south, each row from the west.
    pub values: Vec<f64>,
}

/// What is wrong with a raster.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RasterError {
    /// The extent is not a rectangle of positive size with finite corners.
    #[error("the extent must be [[xmin, ymin], [xmax, ymax]] with xmin < xmax and ymin < ymax")]
    Extent,
    /// The values do not fill `rows × cols`.
    #[error("{values} values for {rows} rows of {cols}")]
    Shape {
        /// Values given.
        values: usize,
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
    /// A value is negative or not finite.
    #[error("row {row}, column {col}: {value} is not a finite value ≥ 0")]
    Value {
        /// The row (from 1, the northmost first, as a file lists them).
        row: usize,
        /// The column (from 1).
        col: usize,
        /// The value.
        value: f64,
    },
    /// Every value is zero.
    #[error("every value is zero")]
    Zero,
}

impl Raster {
    fn size(&self) -> Vec2 {
        (self.hi - self.lo).component_div(&Vec2::new(self.cols as f64, self.rows as f64))
    }

    /// Checked: a proper extent, `rows × cols` values, each finite and ≥ 0, not all zero.
    pub fn validate(&self) -> Result<(), RasterError> {
        let finite = |v: Vec2| v.x.is_finite() && v.y.is_finite();
        if !(finite(self.lo) && finite(self.hi) && self.lo.x < self.hi.x && self.lo.y < self.hi.y) {
            return Err(RasterError::Extent);
        }
        if self.rows == 0 || self.cols == 0 || self.values.len() != self.rows * self.cols {
            let (values, rows, cols) = (self.values.len(), self.rows, self.cols);
            return Err(RasterError::Shape { values, rows, cols });
        }
        if let Some(k) = self
            .values
            .iter()
            .position(|v| !(v.is_finite() && *v >= 0.0))
        {
            let (r, c) = (k / self.cols, k % self.cols);
            let (row, col, value) = (self.rows - r, c + 1, self.values[k]);
            return Err(RasterError::Value { row, col, value });
        }
        if self.values.iter().all(|&v| v == 0.0) {
            return Err(RasterError::Zero);
        }
        Ok(())
    }

    /// The value at `q` (zero outside the grid).
    pub fn value(&self, q: Vec2) -> f64 {
        let s = self.size();
        let (c, r) = (
            ((q.x - self.lo.x) / s.x).floor(),
            ((q.y - self.lo.y) / s.y).floor(),
        );
        if c < 0.0 || r < 0.0 || c >= self.cols as f64 || r >= self.rows as f64 {
            return 0.0;
        }
        self.values[r as usize * self.cols + c as usize]
    }

    /// The moments about `o` over `poly`: exact, cell by cell.
    pub(super) fn moments(&self, poly: &ConvexPolygon, o: Vec2) -> Moments {
        let mut m = Moments::default();
        let (Some((lo, hi)), true) = (poly.bounding_box(), poly.len() >= 3) else {
            return m;
        };
        let s = self.size();
        let index = |x: f64, origin: f64, size: f64, n: usize| {
            (((x - origin) / size).floor().max(0.0) as usize).min(n)
        };
        let (c0, c1) = (
            index(lo.x, self.lo.x, s.x, self.cols),
            index(hi.x, self.lo.x, s.x, self.cols - 1) + 1,
        );
        let (r0, r1) = (
            index(lo.y, self.lo.y, s.y, self.rows),
            index(hi.y, self.lo.y, s.y, self.rows - 1) + 1,
        );
        for r in r0..r1.min(self.rows) {
            for c in c0..c1.min(self.cols) {
                let value = self.values[r * self.cols + c];
                if value == 0.0 {
                    continue;
                }
                let a = self.lo + Vec2::new(c as f64 * s.x, r as f64 * s.y);
                let Ok(cell) = ConvexPolygon::rectangle(a, a + s) else {
                    continue;
                };
                let piece = poly.intersection(&cell);
                m += uniform(piece.vertices(), o).scaled(value);
            }
        }
        m
    }
}
