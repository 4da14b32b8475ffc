//! The paper's run figures: Fig. 3 (trajectories, nominal paths, Chebyshev centres, final cells
//! and tightened sets) and Fig. 4 (distances against time).

pub mod coverage;
pub mod plot;
pub mod raster;

use gvdeploy::density::Density;
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::sim::{AgentRecord, StepRecord};
use plot::{palette, Entry, Figure, Glyph, TimeSeries};

/// Agent `id`'s record in a step that holds a subset of the agents, sorted by id.
fn agent(r: &StepRecord, id: usize) -> Option<&AgentRecord> {
    let k = r.agents.binary_search_by_key(&id, |a| a.id).ok()?;
    r.agents.get(k)
}

/// More agents than this: Fig. 3 draws the cells as thin outlines, without the tightened sets
/// and the legend, so that thousands of cells stay readable.
const CROWDED: usize = 100;

/// A breach of the guarantee to mark on Fig. 3: when, and which agent (0-based).
#[derive(Clone, Copy, Debug)]
pub struct Breach {
    pub t: f64,
    pub agent: usize,
}

/// Fig. 3: every agent's final cell (from `last`, the whole fleet's last step) with its
/// tightened set `S̃ ⊕ S` (`s_sums[i]`), the paths (real, nominal, Chebyshev centres) of the
/// agents that `tracks` holds (each step's record of those agents, sorted by id), the first
/// breach if there was one (framed in view, marked at the agent's real position), and a key
/// beside the plot: the agents' colours (numbers on the plot past the palette's twenty) and
/// what each line style means; under it all, the importance density at `last`'s time if the
/// scenario declares one.
pub fn fig3(
    (workspace, obstacles, density): (&ConvexPolygon, &[ConvexPolygon], Option<&Density>),
    last: &StepRecord,
    tracks: &[StepRecord],
    s_sums: &[ConvexPolygon],
    (title, breach): (&str, Option<Breach>),
) -> Figure {
    let mut fig = Figure::new(workspace, title);
    if let Some(d) = density {
        coverage::heat_map(&mut fig, workspace, d, last.t);
    }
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
    // the obstacles over the cells (which never meet them), filled
    for o in obstacles {
        fig.polygon_filled(o, &plot::BLACK, 0.45);
        fig.polygon_outline(o, &plot::BLACK, 1);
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
        // what the objective moved towards: the Chebyshev centres, or the centroids aimed at
        let centres = path(AgentRecord::target);
        fig.dashed_line(&nominal, c);
        fig.line(&real, c, 2);
        fig.dotted(&centres, c);
        if let Some(p) = real.first() {
            fig.circle_marker(*p, c);
        }
        if let Some(p) = centres.last() {
            fig.marker(*p, c);
        }
        fig.include(&real);
        if ids.len() <= CROWDED && !palette::needs_labels(last.agents.len()) {
            fig.legend(Entry::new(format!("agent {}", i + 1), *c, Glyph::Swatch));
        }
        if let (true, Some(p)) = (palette::needs_labels(last.agents.len()), real.last()) {
            fig.label(*p, &(i + 1).to_string(), c);
        }
    }
    if let Some(b) = breach {
        mark_breach(&mut fig, tracks, b);
    }
    let centroids = (tracks.iter()).any(|r| r.agents.iter().any(|a| a.centroid.is_some()));
    if crowded {
        crowded_key(
            &mut fig,
            !obstacles.is_empty(),
            (!ids.is_empty()).then_some(centroids),
        );
    } else {
        style_key(
            &mut fig,
            s_sums.is_empty(),
            !obstacles.is_empty(),
            centroids,
        );
    }
    fig
}

/// What a crowded fleet's Fig. 3 draws: each cell's edge and last real position in the agent's
/// colour, and the paths of the agents recorded in full (`paths`: whether they aim at centroids).
fn crowded_key(fig: &mut Figure, obstacles: bool, paths: Option<bool>) {
    let k = plot::BLACK;
    fig.legend(Entry::new("final cell", k, Glyph::Outline));
    fig.legend(Entry::new("last real position", k, Glyph::Dot));
    if obstacles {
        fig.legend(Entry::new("obstacle", k, Glyph::Obstacle));
    }
    if let Some(centroids) = paths {
        path_key(fig, centroids);
    }
}

/// The breach at the agent's real position at the breach's step (the last recorded before it).
fn mark_breach(fig: &mut Figure, tracks: &[StepRecord], b: Breach) {
    let at = tracks
        .iter()
        .take_while(|r| r.t <= b.t + 1e-9)
        .filter_map(|r| agent(r, b.agent))
        .last()
        .map(|a| a.real);
    if let Some(p) = at.filter(|p| p.iter().all(|v| v.is_finite())) {
        fig.include(&[p]);
        let text = format!("breach: agent {} at t = {:.2} s", b.agent + 1, b.t);
        fig.breach(p, &plot::BREACH, &text);
        fig.legend(Entry::new(
            "breach of the cell",
            plot::BREACH,
            Glyph::Breach,
        ));
    }
}

/// What each line style of Fig. 3 means.
fn style_key(fig: &mut Figure, no_tightened: bool, obstacles: bool, centroids: bool) {
    let k = plot::BLACK;
    fig.legend(Entry::new("", k, Glyph::Blank));
    fig.legend(Entry::new("final cell", k, Glyph::Cell));
    if obstacles {
        fig.legend(Entry::new("obstacle", k, Glyph::Obstacle));
    }
    if !no_tightened {
        fig.legend(Entry::new(
            "tightened cell (cell ⊖ tube)",
            k,
            Glyph::DashedBox,
        ));
    }
    path_key(fig, centroids);
}

/// The key of an agent's paths (`centroids`: the objective aims at centroids).
fn path_key(fig: &mut Figure, centroids: bool) {
    let k = plot::BLACK;
    fig.legend(Entry::new("real path", k, Glyph::Solid));
    fig.legend(Entry::new("nominal path", k, Glyph::Dashed));
    let (aims, last) = match centroids {
        true => ("centroids aimed at", "last centroid aimed at"),
        false => ("Chebyshev centres", "last Chebyshev centre"),
    };
    fig.legend(Entry::new(aims, k, Glyph::Dots));
    fig.legend(Entry::new("start", k, Glyph::Ring));
    fig.legend(Entry::new(last, k, Glyph::Cross));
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
        ts.series(0, c, real_nominal);
        ts.series(1, c, nominal_centre);
        ts.legend(&format!("agent {}", i + 1), c);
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
