use super::hull::{clean_ring, convex_hull, scale_of};
use super::GeometryError;
use super::{cross, HalfPlane, Vec2, LINEAR_TOL};

/// A convex polygon of the plane: vertices in counter-clockwise order, no duplicates, no collinear
/// leftovers. Degenerate polygons are values too: no vertex (the empty set), one (a point) or two
/// (a segment).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ConvexPolygon {
    pub(crate) vertices: Vec<Vec2>,
}

impl ConvexPolygon {
    /// The empty polygon.
    pub fn empty() -> Self {
        Self {
            vertices: Vec::new(),
        }
    }

    /// The convex hull of the points, in any order. Non-finite coordinates are an error.
    pub fn from_points(points: &[Vec2]) -> Result<Self, GeometryError> {
        check_coordinates(points)?;
        Ok(Self {
            vertices: convex_hull(points),
        })
    }

    /// A convex polygon from its boundary vertices (any order, collinear points on edges
    /// allowed). Unlike [`from_points`](Self::from_points), a point strictly inside the hull of the
    /// others is an error ([`GeometryError::NonConvex`]), and fewer than three non-collinear
    /// vertices is [`GeometryError::DegeneratePolygon`]: this is the check for a user-given
    /// workspace.
    pub fn from_boundary(points: &[Vec2]) -> Result<Self, GeometryError> {
        check_coordinates(points)?;
        let hull = Self {
            vertices: convex_hull(points),
        };
        if hull.vertices.len() < 3 {
            return Err(GeometryError::DegeneratePolygon {
                vertices: hull.vertices.len(),
            });
        }
        let tol = 1e-9 * scale_of(points);
        if let Some(index) = points.iter().position(|&p| hull.margin(p) > tol) {
            return Err(GeometryError::NonConvex { index });
        }
        Ok(hull)
    }

    /// The axis-aligned rectangle with corners `lo <= hi` (componentwise); non-finite or inverted
    /// corners are errors.
    pub fn rectangle(lo: Vec2, hi: Vec2) -> Result<Self, GeometryError> {
        check_coordinates(&[lo, hi])?;
        if lo.x > hi.x || lo.y > hi.y {
            return Err(GeometryError::InvertedCorners {
                lo_x: lo.x,
                lo_y: lo.y,
                hi_x: hi.x,
                hi_y: hi.y,
            });
        }
        Ok(Self::box_unchecked(lo, hi))
    }

    /// The box `{ x : |x - c| <= r }` (componentwise) of centre `c` and half-extents `r >= 0`;
    /// non-finite values and negative half-extents are errors.
    pub fn centered_box(c: Vec2, r: Vec2) -> Result<Self, GeometryError> {
        check_coordinates(&[c, r])?;
        if let Some(&value) = r.iter().find(|v| **v < 0.0) {
            return Err(GeometryError::NegativeHalfExtent { value });
        }
        Ok(Self::box_unchecked(c - r, c + r))
    }

    /// The rectangle of corners `lo <= hi`, for data the caller has checked.
    pub(crate) fn box_unchecked(lo: Vec2, hi: Vec2) -> Self {
        let v = [lo, Vec2::new(hi.x, lo.y), hi, Vec2::new(lo.x, hi.y)];
        Self {
            vertices: convex_hull(&v),
        }
    }

    /// The bounded intersection of half-planes; [`GeometryError::Unbounded`] when it is not
    /// bounded.
    pub fn from_halfplanes(hps: &[HalfPlane]) -> Result<Self, GeometryError> {
        if !positively_spanning(hps) {
            return Err(GeometryError::Unbounded);
        }
        // Every vertex of the intersection is the crossing of two boundary lines: collect the
        // crossings that satisfy all constraints (O(n^3), fine for the tens of constraints here)
        // and take their hull. Robust where angle-sorted sweeps need special cases.
        let scale = hps.iter().fold(1.0_f64, |s, h| s.max(h.offset().abs()));
        let tol = 1e-9 * scale;
        let mut pts = Vec::new();
        for i in 0..hps.len() {
            for j in (i + 1)..hps.len() {
                if let Some(p) = line_crossing(&hps[i], &hps[j]) {
                    if hps.iter().all(|h| h.value(p) <= tol) {
                        pts.push(p);
                    }
                }
            }
        }
        Ok(Self {
            vertices: convex_hull(&pts),
        })
    }

    /// Vertices in counter-clockwise order.
    pub fn vertices(&self) -> &[Vec2] {
        &self.vertices
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// Whether the polygon is the empty set.
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// Whether the polygon has a non-zero area (at least three vertices).
    pub fn is_full_dimensional(&self) -> bool {
        self.vertices.len() >= 3
    }

    /// Area (zero for degenerate polygons).
    pub fn area(&self) -> f64 {
        let n = self.vertices.len();
        if n < 3 {
            return 0.0;
        }
        let o = self.vertices[0];
        (1..n - 1)
            .map(|i| cross(self.vertices[i] - o, self.vertices[i + 1] - o))
            .sum::<f64>()
            / 2.0
    }

    /// Centroid of the area (vertex mean for degenerate polygons); `None` when empty.
    pub fn centroid(&self) -> Option<Vec2> {
        let n = self.vertices.len();
        if n == 0 {
            return None;
        }
        let mean = self.vertices.iter().sum::<Vec2>() / n as f64;
        let a = self.area();
        if n < 3 || a <= 0.0 {
            return Some(mean);
        }
        let o = self.vertices[0];
        let mut c = Vec2::zeros();
        for i in 1..n - 1 {
            let (p, q) = (self.vertices[i] - o, self.vertices[i + 1] - o);
            c += (p + q) * cross(p, q);
        }
        Some(o + c / (6.0 * a))
    }

    /// The edges as half-planes `{ n_i · x <= θ_i }` (unit outward normals), edge `i` from vertex
    /// `i` to vertex `i + 1`. Empty for degenerate polygons.
    pub fn halfplanes(&self) -> impl Iterator<Item = HalfPlane> + '_ {
        let n = if self.is_full_dimensional() {
            self.vertices.len()
        } else {
            0
        };
        (0..n).map(move |i| {
            let a = self.vertices[i];
            let b = self.vertices[(i + 1) % n];
            let e = b - a;
            let normal = Vec2::new(e.y, -e.x) / e.norm();
            HalfPlane::from_unit(normal, normal.dot(&a))
        })
    }

    /// Signed distance from `p` to the boundary: positive inside (the depth), negative outside
    /// (minus the Euclidean distance to the polygon). `-inf` for the empty polygon.
    pub fn margin(&self, p: Vec2) -> f64 {
        let n = self.vertices.len();
        match n {
            0 => f64::NEG_INFINITY,
            1 => -(p - self.vertices[0]).norm(),
            2 => -segment_distance(p, self.vertices[0], self.vertices[1]),
            _ => {
                let depth = self
                    .halfplanes()
                    .map(|h| -h.value(p))
                    .fold(f64::INFINITY, f64::min);
                if depth >= 0.0 {
                    depth
                } else {
                    let d = (0..n)
                        .map(|i| segment_distance(p, self.vertices[i], self.vertices[(i + 1) % n]))
                        .fold(f64::INFINITY, f64::min);
                    -d
                }
            }
        }
    }

    /// Whether the closed polygon contains `p` (within the relative tolerance).
    pub fn contains(&self, p: Vec2) -> bool {
        self.margin(p) >= -LINEAR_TOL * self.scale().max(p.x.abs()).max(p.y.abs())
    }

    /// Support function `h(d) = max_{x in P} d · x`; `-inf` for the empty polygon.
    pub fn support(&self, d: Vec2) -> f64 {
        self.vertices
            .iter()
            .map(|v| d.dot(v))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The polygon translated by `d`.
    pub fn translated(&self, d: Vec2) -> Self {
        Self {
            vertices: self.vertices.iter().map(|v| v + d).collect(),
        }
    }

    /// [`translated`](Self::translated) into `out`, reusing its buffer.
    pub fn translated_into(&self, d: Vec2, out: &mut ConvexPolygon) {
        out.vertices.clear();
        out.vertices.extend(self.vertices.iter().map(|v| v + d));
    }

    /// The image under `x -> c + s (x - c)`, `s >= 0` (a point when `s = 0`).
    pub fn scaled_about(&self, c: Vec2, s: f64) -> Self {
        if s == 0.0 {
            return if self.is_empty() {
                Self::empty()
            } else {
                Self { vertices: vec![c] }
            };
        }
        let s = s.abs();
        let mut vertices: Vec<Vec2> = self.vertices.iter().map(|v| c + (v - c) * s).collect();
        let tol = LINEAR_TOL * scale_of(&vertices);
        clean_ring(&mut vertices, tol);
        Self { vertices }
    }

    /// [`scaled_about`](Self::scaled_about) into `out` without allocating once it has grown.
    pub fn scaled_about_into(&self, c: Vec2, s: f64, out: &mut ConvexPolygon) {
        out.vertices.clear();
        if self.is_empty() {
            return;
        }
        if s == 0.0 {
            out.vertices.push(c);
            return;
        }
        let s = s.abs();
        out.vertices
            .extend(self.vertices.iter().map(|v| c + (v - c) * s));
        let tol = LINEAR_TOL * scale_of(&out.vertices);
        clean_ring(&mut out.vertices, tol);
    }

    /// The image under a linear map `x -> M x` (the hull of the mapped vertices).
    pub fn linear_image(&self, m: &nalgebra::Matrix2<f64>) -> Self {
        let pts: Vec<Vec2> = self.vertices.iter().map(|v| m * v).collect();
        Self {
            vertices: convex_hull(&pts),
        }
    }

    /// Axis-aligned bounding box `(lo, hi)`; `None` when empty.
    pub fn bounding_box(&self) -> Option<(Vec2, Vec2)> {
        let first = *self.vertices.first()?;
        Some(
            self.vertices
                .iter()
                .fold((first, first), |(lo, hi), v| (lo.inf(v), hi.sup(v))),
        )
    }

    /// Whether every vertex of `self` lies in `other` (within `tol`): `self ⊆ other`.
    pub fn is_subset_of(&self, other: &Self, tol: f64) -> bool {
        self.vertices.iter().all(|&v| other.margin(v) >= -tol)
    }

    /// Scale of the coordinates used by the relative tolerance.
    pub(crate) fn scale(&self) -> f64 {
        scale_of(&self.vertices)
    }
}

/// Every coordinate finite and within [`MAX_COORDINATE`](super::MAX_COORDINATE).
pub(crate) fn check_coordinates(points: &[Vec2]) -> Result<(), GeometryError> {
    for &value in points.iter().flat_map(|p| p.iter()) {
        if !value.is_finite() {
            return Err(GeometryError::NotFinite { value });
        }
        if value.abs() > super::MAX_COORDINATE {
            let max = super::MAX_COORDINATE;
            return Err(GeometryError::OutOfScale { value, max });
        }
    }
    Ok(())
}

/// The point of segment `[a, b]` nearest `p`.
pub(crate) fn nearest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let e = b - a;
    let l2 = e.norm_squared();
    let t = if l2 > 0.0 {
        ((p - a).dot(&e) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    a + e * t
}

/// Distance from `p` to the segment `[a, b]`.
pub(crate) fn segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    (p - nearest_on_segment(p, a, b)).norm()
}

/// Where segments `[a, b]` and `[c, d]` cross (ends included), if they do; `None` for parallel
/// ones.
pub(crate) fn segment_crossing(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> Option<Vec2> {
    let (r, s) = (b - a, d - c);
    let den = r.x * s.y - r.y * s.x;
    if den == 0.0 {
        return None;
    }
    let q = c - a;
    let t = (q.x * s.y - q.y * s.x) / den;
    let u = (q.x * r.y - q.y * r.x) / den;
    ((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u)).then(|| a + r * t)
}

/// The crossing point of the boundary lines of two half-planes; `None` when (nearly) parallel.
fn line_crossing(h: &HalfPlane, k: &HalfPlane) -> Option<Vec2> {
    let (hn, kn) = (h.normal(), k.normal());
    let det = cross(hn, kn);
    if det.abs() < 1e-14 {
        return None;
    }
    Some(Vec2::new(
        (h.offset() * kn.y - k.offset() * hn.y) / det,
        (hn.x * k.offset() - kn.x * h.offset()) / det,
    ))
}

/// Whether the normals positively span the plane, i.e. the intersection is bounded (or empty):
/// the largest angular gap between consecutive normals is below pi.
fn positively_spanning(hps: &[HalfPlane]) -> bool {
    if hps.len() < 3 {
        return false;
    }
    let mut angles: Vec<f64> = hps
        .iter()
        .map(|h| h.normal().y.atan2(h.normal().x))
        .collect();
    angles.sort_by(f64::total_cmp);
    let n = angles.len();
    let max_gap = (0..n)
        .map(|i| {
            if i + 1 < n {
                angles[i + 1] - angles[i]
            } else {
                angles[0] + std::f64::consts::TAU - angles[n - 1]
            }
        })
        .fold(0.0, f64::max);
    max_gap < std::f64::consts::PI - 1e-12
}
