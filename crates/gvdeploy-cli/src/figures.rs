//! The paper's run figures: Fig. 3 (trajectories, nominal paths, Chebyshev centres, final cells
//! and tightened sets) and Fig. 4 (distances against time).

use crate::plot::{self, Figure, TimeSeries};
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::sim::{AgentRecord, StepRecord};

/// Agent `id`'s record in a step that holds a subset of the agents, sorted by id.
fn agent(r: &StepRecord, id: usize) -> Option<&AgentRecord> {
    let k = r.agents.binary_search_by_key(&id, |a| a.id).ok()?;
    r.agents.get(k)
}

/// More agents than this: Fig. 3 draws the cells as thin outlines, without the tightened sets
/// and the legend, so that thousands of cells stay readable.
const CROWDED: usize = 100;

/// Fig. 3: every agent's final cell (from `last`, the whole fleet's last step) with its
/// tightened set `S̃ ⊕ S` (`s_sums[i]`), and the paths (real, nominal, Chebyshev centres) of the
/// agents that `tracks` holds (each step's record of those agents, sorted by id).
pub fn fig3(
    workspace: &ConvexPolygon,
    last: &StepRecord,
    tracks: &[StepRecord],
    s_sums: &[ConvexPolygon],
    title: &str,
) -> Figure {
    let mut fig = Figure::new(workspace, title);
    fig.polygon_outline(workspace, &plot::BLACK, 2);
    let crowded = last.agents.len() > CROWDED;
    for a in &last.agents {
        let c = plot::palette(a.id);
        let cell = ConvexPolygon::from_points(&a.cell).unwrap_or_default();
        if crowded {
            fig.polygon_outline(&cell, c, 1);
            fig.dotted(&[a.real], c);
            continue;
        }
        fig.polygon_filled(&cell, c, 0.12);
        if let Some(s) = s_sums.get(a.id) {
            fig.polygon_dashed(&cell.pontryagin_difference(s), c);
        }
    }
    let ids: Vec<usize> = tracks
        .first()
        .map_or(Vec::new(), |r| r.agents.iter().map(|a| a.id).collect());
    for &i in &ids {
        let c = plot::palette(i);
        let path = |f: fn(&AgentRecord) -> Option<Vec2>| -> Vec<Vec2> {
            tracks
                .iter()
                .filter_map(|r| agent(r, i).and_then(f))
                .collect()
        };
        let real = path(|a| Some(a.real));
        let nominal = path(|a| Some(a.nominal));
        let centres = path(|a| a.chebyshev);
        fig.dashed_line(&nominal, c);
        fig.line(&real, c, 2);
        fig.dotted(&centres, c);
        if let Some(p) = real.first() {
            fig.circle_marker(*p, c);
        }
        if let Some(p) = centres.last() {
            fig.marker(*p, c);
        }
        if ids.len() <= CROWDED {
            fig.legend(&format!("agent {}", i + 1), c);
        }
    }
    fig
}

/// Fig. 4: `|x − x̄|` and `|x̄ − x_cheb|` against time for `agents` (0-based), from `tracks`.
pub fn fig4(tracks: &[StepRecord], agents: &[usize]) -> TimeSeries {
    let mut ts = TimeSeries::new(
        "Distances to the nominal and to the Chebyshev centre (Fig. 4)",
        2,
    );
    for &i in agents {
        let c = plot::palette(i);
        let real_nominal: Vec<(f64, f64)> = tracks
            .iter()
            .filter_map(|r| agent(r, i).map(|a| (r.t, (a.real - a.nominal).norm())))
            .collect();
        let nominal_centre: Vec<(f64, f64)> = tracks
            .iter()
            .filter_map(|r| {
                let a = agent(r, i)?;
                a.chebyshev.map(|ch| (r.t, (a.nominal - ch).norm()))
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

/// The agents Fig. 4 shows (0-based): `[output] fig4_agents` when given; else the agents with
/// faults (at most four, in fleet order); else the first two recorded in full (`detail`), else
/// the first two.
pub fn fig4_agents(
    n: usize,
    detail: &[usize],
    given: Option<&[usize]>,
    faulted: &[usize],
) -> Vec<usize> {
    if let Some(g) = given {
        return g.iter().copied().filter(|&i| i < n).collect();
    }
    let mut f: Vec<usize> = faulted.iter().copied().filter(|&i| i < n).collect();
    f.sort_unstable();
    f.dedup();
    if !f.is_empty() {
        f.truncate(4);
        return f;
    }
    if !detail.is_empty() {
        return detail.iter().take(2).copied().collect();
    }
    (0..n.min(2)).collect()
}
