//! `[[obstacles]]`: each table's vertices as a convex polygon, with the key and line of any
//! refusal (the rules on the obstacles as a whole are the library's, `Scenario::plan`).

use crate::error::Refused as Result;
use crate::keys::KeyLines;
use crate::schema::ObstacleToml;
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use toml::Spanned;

/// `[[obstacles]]` number `k + 1`: its vertices as a convex polygon (any orientation).
pub(crate) fn obstacle(
    k: usize,
    o: Spanned<ObstacleToml>,
    keys: &mut KeyLines,
) -> Result<ConvexPolygon> {
    let key = format!("obstacles[{}]", k + 1);
    let o = keys.take(&key, o);
    let vertices = format!("{key}.vertices");
    let pts: Vec<Vec2> = keys
        .take(&vertices, o.vertices)
        .iter()
        .map(|p| Vec2::new(p[0], p[1]))
        .collect();
    if pts.len() > gvdeploy::voronoi::MAX_OBSTACLE_VERTICES {
        let msg = format!(
            "{} vertices; allowed: at most {} in all",
            pts.len(),
            gvdeploy::voronoi::MAX_OBSTACLE_VERTICES
        );
        return Err(keys.err(&vertices, msg));
    }
    ConvexPolygon::from_boundary(&pts).map_err(|e| {
        let what = crate::explain::geometry(&e).replacen("the workspace", "the obstacle", 1);
        keys.err(&vertices, what)
    })
}
