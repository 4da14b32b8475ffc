//! What the fleet campaigns share: random workspaces and the number of scenarios
//! (`GVDEPLOY_CAMPAIGN`).

#![allow(dead_code)] // each campaign uses its own share of the helpers

use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::rng::SplitMix64;

/// A random convex 5–8-gon: vertices on a circle of radius in `[r_lo, r_hi]`, angles jittered.
pub fn random_workspace(rng: &mut SplitMix64, r_lo: f64, r_hi: f64) -> ConvexPolygon {
    let r = rng.range(r_lo, r_hi);
    let n = 5 + (rng.next_u64() % 4) as usize;
    let pts: Vec<Vec2> = (0..n)
        .map(|i| {
            let t = std::f64::consts::TAU * (i as f64 + rng.range(-0.2, 0.2)) / n as f64;
            Vec2::new(r * t.cos(), r * t.sin())
        })
        .collect();
    ConvexPolygon::from_points(&pts).unwrap()
}

/// `GVDEPLOY_CAMPAIGN`, else `default`.
pub fn cases(default: usize) -> usize {
    std::env::var("GVDEPLOY_CAMPAIGN")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}
