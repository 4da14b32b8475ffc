//! What the fleet campaigns share: random workspaces and the number of scenarios
//! (`GVDEPLOY_CAMPAIGN`).

#![allow(dead_code)] // each campaign uses its own share of the helpers

use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::rng::SplitMix64;
use gvdeploy::sim::StepRecord;
use gvdeploy::voronoi::UncertainRect;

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

/// An oracle that shares no code with the cells: whether some real position of `step` is
/// outside its exact GV cell, the inequality (6) with (9)–(10) against the rectangles (of
/// half-extents `halves`) that the others broadcast at this step, or outside `workspace`.
pub fn outside_exact_cells(step: &StepRecord, halves: &[Vec2], workspace: &ConvexPolygon) -> bool {
    let rects: Vec<UncertainRect> = (step.agents.iter().zip(halves))
        .map(|(a, &h)| UncertainRect::new(a.nominal, h).unwrap())
        .collect();
    step.agents.iter().enumerate().any(|(i, a)| {
        let in_w = workspace.margin(a.real) >= -1e-9;
        let in_h = (rects.iter().enumerate())
            .all(|(j, r)| j == i || rects[i].gv_slack(r, a.real) >= -1e-9);
        !(in_w && in_h)
    })
}
