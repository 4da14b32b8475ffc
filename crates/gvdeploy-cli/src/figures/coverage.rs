//! What Fig. 3 shows of an importance density (a heat map under the cells), and the coverage
//! figure: the locational cost of the real positions against time.

use super::plot::{self, Entry, Figure, Glyph, TimeSeries};
use gvdeploy::density::Density;
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::sim::StepRecord;

/// The heat map's pixels per side of the workspace's box.
const PIXELS: usize = 64;
/// Pixels below this fraction of the largest value are left blank.
const FAINT: f64 = 0.02;

/// The density at time `t` as a heat map over `workspace`, under whatever is drawn next: each
/// pixel whose centre is inside the workspace, its opacity the density's fraction of its
/// largest value there.
pub fn heat_map(fig: &mut Figure, workspace: &ConvexPolygon, density: &Density, t: f64) {
    if matches!(density, Density::Uniform) {
        return;
    }
    let Some((lo, hi)) = workspace.bounding_box() else {
        return;
    };
    let size = (hi - lo) / PIXELS as f64;
    let mut pixels = Vec::with_capacity(PIXELS * PIXELS);
    for i in 0..PIXELS {
        for j in 0..PIXELS {
            let a = lo + Vec2::new(i as f64 * size.x, j as f64 * size.y);
            let centre = a + size / 2.0;
            if workspace.contains(centre) {
                pixels.push((a, density.value(centre, t)));
            }
        }
    }
    let top = pixels.iter().map(|p| p.1).fold(0.0, f64::max);
    if top <= 0.0 {
        return;
    }
    for (a, value) in pixels {
        let f = value / top;
        if f >= FAINT {
            fig.square_filled(a, a + size, &plot::DENSITY, 0.55 * f);
        }
    }
    fig.legend(Entry::new(
        "importance density",
        plot::DENSITY,
        Glyph::Swatch,
    ));
}

/// The locational cost against time, when the run reported it.
pub fn cost_figure(tracks: &[StepRecord]) -> Option<TimeSeries> {
    let pts: Vec<(f64, f64)> = (tracks.iter())
        .filter_map(|r| r.coverage_cost.map(|c| (r.t, c)))
        .collect();
    if pts.is_empty() {
        return None;
    }
    let mut ts = TimeSeries::new("Coverage: the locational cost of the real positions", 1);
    ts.series(0, &plot::DENSITY, pts);
    ts.y_label(0, "H = ∫ min_i ‖q − x_i‖² φ(q, t) dq");
    Some(ts)
}
