//! A [`ConvexPolygon`] as the list of its vertices (feature `serde`), read back exactly as it
//! was written — no re-hulling, which could start the ring at another vertex — once the list is
//! checked to be what a polygon holds: finite coordinates, counter-clockwise, convex, winding
//! once.

use super::hull::{convex_hull, scale_of};
use super::{cross, ConvexPolygon, Vec2, LINEAR_TOL};

impl serde::Serialize for ConvexPolygon {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.vertices.serialize(s)
    }
}

impl<'de> serde::Deserialize<'de> for ConvexPolygon {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let vertices = Vec::<Vec2>::deserialize(d)?;
        ConvexPolygon::from_ring(vertices).map_err(serde::de::Error::custom)
    }
}

impl ConvexPolygon {
    /// The polygon of an already convex counter-clockwise ring, kept as given; `Err` says why
    /// the ring is not one.
    fn from_ring(vertices: Vec<Vec2>) -> Result<Self, &'static str> {
        if vertices
            .iter()
            .any(|v| !(v.x.is_finite() && v.y.is_finite()))
        {
            return Err("a polygon's vertex is not finite");
        }
        let n = vertices.len();
        if n < 3 {
            // a point or a segment: what the hull of those points is
            return match convex_hull(&vertices) == vertices {
                true => Ok(Self { vertices }),
                false => Err("a polygon of fewer than 3 vertices is not a point or a segment"),
            };
        }
        let tol = LINEAR_TOL * scale_of(&vertices).powi(2);
        let edge = |i: usize| vertices[(i + 1) % n] - vertices[i % n];
        let mut wraps = 0;
        for i in 0..n {
            let (e, f) = (edge(i), edge(i + 1));
            if cross(e, f) < -tol || e.norm() == 0.0 {
                return Err("a polygon's vertices do not turn left at every vertex");
            }
            if f.y.atan2(f.x) < e.y.atan2(e.x) {
                wraps += 1;
            }
        }
        // the edges of a convex ring turn through one full turn: their angles wrap once
        match wraps {
            1 => Ok(Self { vertices }),
            _ => Err("a polygon's vertices wind more than once"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(json: &str) -> Result<ConvexPolygon, serde_json::Error> {
        serde_json::from_str(json)
    }

    #[test]
    fn a_polygon_reads_back_as_written_and_a_ring_that_is_not_one_is_refused() {
        let p = ConvexPolygon::from_points(&[
            Vec2::new(0.1, 0.2),
            Vec2::new(3.0, 0.0),
            Vec2::new(2.0, 2.5),
            Vec2::new(-1.0, 1.0),
        ])
        .unwrap();
        let text = serde_json::to_string(&p).unwrap();
        assert_eq!(read(&text).unwrap(), p);
        assert!(
            read("[[0.0,0.0],[0.0,1.0],[1.0,0.0]]").is_err(),
            "clockwise"
        );
        assert!(read("[[0,0],[2,0],[1,1],[2,2],[0,2]]").is_err(), "reflex");
        // a pentagram's points: every turn left, but winding twice
        let star = "[[1.0,0.0],[-0.809,0.588],[0.309,-0.951],[0.309,0.951],[-0.809,-0.588]]";
        assert!(read(star).is_err());
        assert!(read("[[0.0,0.0],[1.0,1.0]]").is_ok() && read("[]").is_ok());
    }
}
