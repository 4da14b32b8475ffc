//! `gvdeploy design`: the tube of the paper's data (Section III, Fig. 2).

use crate::figures::plot::{self, Entry, Figure, Glyph};
use crate::outputs::files::{print_stdout, write_atomic};
use anyhow::Result;
use gvdeploy::design::TubeDesign;
use gvdeploy::geometry::ConvexPolygon;
use nalgebra::Matrix2;
use plotters::style::RGBColor;
use serde::Serialize;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct DesignArgs {
    /// A scenario file: design for its data instead of the paper's.
    #[arg(long)]
    scenario: Option<std::path::PathBuf>,
    /// Which agent's tube to print (1-based; agents differ by their rectangles).
    #[arg(long, default_value_t = 1)]
    agent: usize,
    /// Draw the paper's Fig. 2 to this SVG file: S̃, S and S̃ ⊕ S in metres, and beside them U,
    /// K S and U ⊖ K S in m/s (each on its own axes; the paper draws 0.5 K S on the first).
    #[arg(long)]
    svg: Option<PathBuf>,
}

#[derive(Debug, Serialize)]
#[allow(non_snake_case)]
pub struct DesignOutput {
    Ts: f64,
    L: [[f64; 2]; 2],
    K: [[f64; 2]; 2],
    P: [[f64; 2]; 2],
    S_tilde: Vec<[f64; 2]>,
    S: Vec<[f64; 2]>,
    S_sum: Vec<[f64; 2]>,
    KS: Vec<[f64; 2]>,
    U_tightened: Vec<[f64; 2]>,
    W_tightened: Vec<[f64; 2]>,
    rpi: RpiOutput,
}

#[derive(Debug, Serialize)]
struct RpiOutput {
    s: usize,
    alpha: f64,
    epsilon: f64,
}

fn rows(m: &Matrix2<f64>) -> [[f64; 2]; 2] {
    [[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]]
}

pub fn vertices(p: &ConvexPolygon) -> Vec<[f64; 2]> {
    p.vertices().iter().map(|v| [v.x, v.y]).collect()
}

impl DesignOutput {
    pub fn new(d: &TubeDesign) -> Self {
        Self {
            Ts: d.params().settings.ts,
            L: rows(&d.params().settings.l),
            K: rows(&d.k()),
            P: rows(&d.p()),
            S_tilde: vertices(d.s_tilde()),
            S: vertices(d.s()),
            S_sum: vertices(d.s_sum()),
            KS: vertices(d.ks()),
            U_tightened: vertices(d.u_tightened()),
            W_tightened: vertices(d.w_tightened()),
            rpi: RpiOutput {
                s: d.rpi().s,
                alpha: d.rpi().alpha,
                epsilon: d.rpi().epsilon,
            },
        }
    }
}

pub fn run(args: &DesignArgs) -> Result<()> {
    let design = match &args.scenario {
        None => TubeDesign::paper()?,
        Some(path) => {
            let file = gvdeploy_scenario::load(path)?;
            let sc = &file.scenario;
            let n = sc.agents.len();
            if args.agent < 1 || args.agent > n {
                anyhow::bail!(
                    "--agent {} is not an agent of {}; allowed: 1 to {n}",
                    args.agent,
                    path.display()
                );
            }
            let half = sc.agents[args.agent - 1].half_extent;
            // said as `validate` says it: the file, the key and its line
            TubeDesign::new(sc.controller.design_params(half, &sc.workspace)).map_err(|source| {
                file.explain(&gvdeploy::sim::ScenarioError::Design {
                    agent: args.agent - 1,
                    source,
                })
            })?
        }
    };
    if let Some(path) = &args.svg {
        write_atomic(path, fig2(&design)?.as_bytes())?;
    }
    print_stdout(&serde_json::to_string(&DesignOutput::new(&design))?)
}

/// The paper's Fig. 2, each kind of set on its own axes: the position sets `S̃`, `S`, `S̃ ⊕ S`
/// in metres; the feedback's inputs `K S` within `U` and the nominal inputs' `U ⊖ K S`, in m/s.
pub fn fig2(d: &TubeDesign) -> Result<String> {
    let mut position = Figure::new(d.s_sum(), "Tube sets: errors (Fig. 2)");
    let sets = [
        (d.s_sum(), "S̃ ⊕ S (tube)", plot::palette(2)),
        (d.s(), "S (tracking error)", plot::palette(1)),
        (d.s_tilde(), "S̃ (observer error)", plot::palette(0)),
    ];
    nested_sets(&mut position, &sets);
    let mut input = Figure::new(d.u(), "Tube sets: inputs");
    input.units("v_x [m/s]", "v_y [m/s]");
    let sets = [
        (d.u(), "U", plot::palette(8)),
        (d.ks(), "K S (feedback inputs)", plot::palette(3)),
        (
            d.u_tightened(),
            "U ⊖ K S (nominal inputs)",
            plot::palette(4),
        ),
    ];
    nested_sets(&mut input, &sets);
    plot::side_by_side(vec![position, input], (1440, 620))
}

/// Fig. 2's sets on one axes, each in the colour of its key entry.
fn nested_sets(fig: &mut Figure, sets: &[(&ConvexPolygon, &str, &RGBColor)]) {
    let drawn: Vec<_> = sets.iter().map(|(p, _, c)| (*p, *c)).collect();
    fig.sets_tinted(&drawn);
    for (_, label, colour) in sets {
        fig.legend(Entry::new(*label, **colour, Glyph::Tint));
    }
}
