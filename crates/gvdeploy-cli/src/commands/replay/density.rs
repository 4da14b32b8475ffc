//! The importance density under the cells of the page (issue 37): sampled on a
//! [`PIXELS`]-square grid over the workspace's box at key times (one for a density that does not
//! move, else [`KEY_TIMES`] spread over the run), each pixel a byte (its fraction of the largest
//! value over all key times, 0 outside the workspace), base64. The page shades each frame with
//! the key time nearest it, as Fig. 3 shades the last.

use crate::figures::coverage::samples;
use base64::Engine;
use gvdeploy::density::Density;
use gvdeploy::geometry::ConvexPolygon;
use serde_json::{json, Value};

/// Pixels per side of the workspace's box.
pub const PIXELS: usize = 48;
/// Key times of a moving density.
pub const KEY_TIMES: usize = 40;

/// The page's `density` entry for a run from `first` to `last` (s); `None` for the uniform one.
pub fn frames(
    workspace: &ConvexPolygon,
    density: &Density,
    first: f64,
    last: f64,
) -> Option<Value> {
    let moving = match density {
        Density::Gaussians { features, .. } => features.iter().any(|g| g.velocity.norm() > 0.0),
        _ => false,
    };
    let keys = if moving && last > first { KEY_TIMES } else { 1 };
    let times: Vec<f64> = (0..keys)
        .map(|k| first + (last - first) * k as f64 / (keys - 1).max(1) as f64)
        .collect();
    let grids = (times.iter())
        .map(|&t| samples(workspace, density, t, PIXELS))
        .collect::<Option<Vec<_>>>()?;
    let top =
        (grids.iter().flat_map(|g| g.values.iter().flatten())).fold(0.0, |a: f64, &b| a.max(b));
    if top <= 0.0 {
        return None;
    }
    let bytes: Vec<u8> = (grids.iter().flat_map(|g| g.values.iter()))
        .map(|v| v.map_or(0, |v| (255.0 * v / top).round() as u8))
        .collect();
    let (lo, size) = (grids[0].lo, grids[0].size);
    Some(json!({
        "lo": [lo.x, lo.y],
        "size": [size.x, size.y],
        "pixels": PIXELS,
        "times": times,
        "values": base64::engine::general_purpose::STANDARD.encode(bytes),
    }))
}

/// The page's line before which the density is drawn (the first of a frame's drawing).
pub const FRAME_STARTS: &str = "  const step = D.steps[frame];\n";

/// The drawing: the key time nearest the frame's, each pixel filled at its fraction of 0.55
/// (pixels under 5/255, Fig. 3's 2 %, left blank).
pub const DRAWN: &str = r#"  if (D.density) {
    const H = D.density, P = H.pixels;
    if (!H.bytes) { const bin = atob(H.values); H.bytes = Uint8Array.from(bin, c => c.charCodeAt(0)); }
    let key = 0;
    H.times.forEach((t, k) => { if (Math.abs(t - D.t[frame]) < Math.abs(H.times[key] - D.t[frame])) key = k; });
    // pixels snapped to the screen's, so that neighbours neither overlap nor leave a gap
    const X = i => Math.round(sx(H.lo[0] + i * H.size[0])), Y = j => Math.round(sy(H.lo[1] + j * H.size[1]));
    for (let i = 0; i < P; i++) for (let j = 0; j < P; j++) {
      const v = H.bytes[(key * P + i) * P + j];
      if (v < 5) continue;
      ctx.fillStyle = "rgba(214, 120, 20, " + (0.55 * v / 255).toFixed(3) + ")";
      ctx.fillRect(X(i), Y(j + 1), X(i + 1) - X(i), Y(j) - Y(j + 1));
    }
  }
"#;
