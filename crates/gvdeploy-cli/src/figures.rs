//! The paper's run figures: Fig. 3 (trajectories, nominal paths, Chebyshev centres, final cells
//! and tightened sets) and Fig. 4 (distances against time).

use crate::plot::{self, Figure, TimeSeries};
use anyhow::Result;
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::sim::StepRecord;

/// Fig. 3 from the run's records; `s_sums[i]` is agent i's `S̃ ⊕ S`.
pub fn fig3(
    workspace: &ConvexPolygon,
    records: &[StepRecord],
    s_sums: &[ConvexPolygon],
    title: &str,
) -> Figure {
    let mut fig = Figure::new(workspace, title);
    fig.polygon_outline(workspace, &plot::BLACK, 2);
    let Some(last) = records.last() else {
        return fig;
    };
    for (i, a) in last.agents.iter().enumerate() {
        let c = plot::palette(i);
        let cell = ConvexPolygon::from_points(&a.cell).unwrap_or_default();
        fig.polygon_filled(&cell, c, 0.12);
        if let Some(s) = s_sums.get(i) {
            fig.polygon_dashed(&cell.pontryagin_difference(s), c);
        }
    }
    for i in 0..last.agents.len() {
        let c = plot::palette(i);
        let real: Vec<Vec2> = records.iter().map(|r| r.agents[i].real).collect();
        let nominal: Vec<Vec2> = records.iter().map(|r| r.agents[i].nominal).collect();
        let centres: Vec<Vec2> = records
            .iter()
            .filter_map(|r| r.agents[i].chebyshev)
            .collect();
        fig.dashed_line(&nominal, c);
        fig.line(&real, c, 2);
        fig.dotted(&centres, c);
        if let Some(p) = real.first() {
            fig.circle_marker(*p, c);
        }
        if let Some(p) = centres.last() {
            fig.marker(*p, c);
        }
        fig.legend(&format!("agent {}", i + 1), c);
    }
    fig
}

/// Fig. 4: `|x − x̄|` and `|x̄ − x_cheb|` against time for `agents` (0-based).
pub fn fig4(records: &[StepRecord], agents: &[usize]) -> TimeSeries {
    let mut ts = TimeSeries::new(
        "Distances to the nominal and to the Chebyshev centre (Fig. 4)",
        2,
    );
    for &i in agents {
        let c = plot::palette(i);
        let real_nominal: Vec<(f64, f64)> = records
            .iter()
            .map(|r| (r.t, (r.agents[i].real - r.agents[i].nominal).norm()))
            .collect();
        let nominal_centre: Vec<(f64, f64)> = records
            .iter()
            .filter_map(|r| {
                r.agents[i]
                    .chebyshev
                    .map(|ch| (r.t, (r.agents[i].nominal - ch).norm()))
            })
            .collect();
        ts.series(
            0,
            &format!("agent {}: real − nominal", i + 1),
            c,
            real_nominal,
        );
        ts.series(
            1,
            &format!("agent {}: nominal − Chebyshev centre", i + 1),
            c,
            nominal_centre,
        );
    }
    ts.y_label(0, "real − nominal [m]");
    ts.y_label(1, "nominal − Chebyshev [m]");
    ts
}

/// The agents Fig. 4 shows: the paper's 2 and 4 when present, else the first two.
pub fn fig4_agents(n: usize) -> Vec<usize> {
    if n >= 4 {
        vec![1, 3]
    } else {
        (0..n.min(2)).collect()
    }
}

/// Writes a figure as SVG and PNG into the staging directory.
pub fn write_both(
    staging: &mut crate::outputs::Staging,
    stem: &str,
    svg: Result<String>,
    png: impl FnOnce(&std::path::Path) -> Result<()>,
) -> Result<()> {
    staging.write(&format!("{stem}.svg"), svg?.as_bytes())?;
    let path = staging.path(&format!("{stem}.png"));
    png(&path)
}
