//! The Rust side of the Python package's benchmark (`python/bench.py`): the paper's run
//! (validation, the quadrotor fleet, 151 steps) and the cells and Chebyshev centres of 1,000
//! agents, each the median of 7 runs in this process. Writes the 1,000 agents as JSON to the
//! path given, so that Python times the same input. `cargo run --release -p gvdeploy --example
//! python_baseline -- agents.json`.

use gvdeploy::chebyshev::chebyshev_center;
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::rng::SplitMix64;
use gvdeploy::sim::{Scenario, Simulation};
use gvdeploy::voronoi::{guaranteed_cells, CellApproximation, UncertainRect};
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn paper_run() -> f64 {
    let started = Instant::now();
    let sc = Scenario::paper();
    let plan = sc.clone().plan().expect("the paper's scenario is valid");
    let mut sim = Simulation::flown(plan, |_| 0).expect("a fleet");
    while !sim.finished() {
        sim.step();
    }
    let margin = sim.monitor().min_cell_margin;
    assert!(margin > 0.6);
    started.elapsed().as_secs_f64()
}

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "agents.json".into());
    // 1,000 agents on a jittered 32 x 32 grid in a 64 m square
    let mut rng = SplitMix64::new(11);
    let (cols, pitch) = (32usize, 2.0);
    let side = cols as f64 * pitch;
    let agents: Vec<UncertainRect> = (0..1000)
        .map(|k| {
            let c = Vec2::new((k % cols) as f64 + 0.5, (k / cols) as f64 + 0.5) * pitch;
            let c = c + Vec2::new(rng.range(-0.3, 0.3), rng.range(-0.3, 0.3));
            let h = Vec2::new(rng.range(0.0, 0.15), rng.range(0.0, 0.15));
            UncertainRect::new(c, h).expect("a rectangle")
        })
        .collect();
    let w = ConvexPolygon::rectangle(Vec2::zeros(), Vec2::repeat(side)).expect("a square");
    let json = format!(
        "{{\"workspace\": [[0.0, 0.0], [{side:?}, 0.0], [{side:?}, {side:?}], [0.0, {side:?}]], \"centers\": [{}], \"half_extents\": [{}]}}",
        agents.iter().map(|a| format!("[{:?}, {:?}]", a.center().x, a.center().y)).collect::<Vec<_>>().join(", "),
        agents.iter().map(|a| format!("[{:?}, {:?}]", a.half_extent().x, a.half_extent().y)).collect::<Vec<_>>().join(", "),
    );
    std::fs::write(&path, json).expect("the agents' file");
    let cells = median(
        (0..7)
            .map(|_| {
                let started = Instant::now();
                let c = guaranteed_cells(&w, &agents, CellApproximation::PaperChords);
                let balls: Vec<_> = c.iter().map(chebyshev_center).collect();
                assert_eq!(balls.len(), 1000);
                started.elapsed().as_secs_f64()
            })
            .collect(),
    );
    let run = median((0..7).map(|_| paper_run()).collect());
    println!("{{\"paper_run_s\": {run}, \"cells_1000_s\": {cells}}}");
}
