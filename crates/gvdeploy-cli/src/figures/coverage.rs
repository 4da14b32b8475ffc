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

/// The density sampled on a `pixels × pixels` grid over `workspace`'s box: `lo`, the pixel's
/// size and the values column by column (`i` along x, then `j` along y), `None` for a pixel
/// whose centre is outside the workspace; `None` for the uniform density.
pub struct Samples {
    pub lo: Vec2,
    pub size: Vec2,
    pub values: Vec<Option<f64>>,
}

pub fn samples(
    workspace: &ConvexPolygon,
    density: &Density,
    t: f64,
    pixels: usize,
) -> Option<Samples> {
    if matches!(density, Density::Uniform) {
        return None;
    }
    let (lo, hi) = workspace.bounding_box()?;
    let size = (hi - lo) / pixels as f64;
    let mut values = Vec::with_capacity(pixels * pixels);
    for i in 0..pixels {
        for j in 0..pixels {
            let centre = lo + Vec2::new(i as f64 * size.x, j as f64 * size.y) + size / 2.0;
            values.push(workspace.contains(centre).then(|| density.value(centre, t)));
        }
    }
    Some(Samples { lo, size, values })
}

/// The density at time `t` as a heat map over `workspace`, under whatever is drawn next: each
/// pixel whose centre is inside the workspace, its opacity the density's fraction of its
/// largest value there.
pub fn heat_map(fig: &mut Figure, workspace: &ConvexPolygon, density: &Density, t: f64) {
    let Some(grid) = samples(workspace, density, t, PIXELS) else {
        return;
    };
    let top = grid
        .values
        .iter()
        .flatten()
        .fold(0.0, |a: f64, &b| a.max(b));
    if top <= 0.0 {
        return;
    }
    for (k, value) in grid.values.iter().enumerate() {
        let Some(f) = value.map(|v| v / top).filter(|&f| f >= FAINT) else {
            continue;
        };
        let a = grid.lo
            + Vec2::new(
                (k / PIXELS) as f64 * grid.size.x,
                (k % PIXELS) as f64 * grid.size.y,
            );
        fig.square_filled(a, a + grid.size, &plot::DENSITY, 0.55 * f);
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
