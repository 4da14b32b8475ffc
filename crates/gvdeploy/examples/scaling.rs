//! One line of the scaling table: `cargo run --release --example scaling -- N grid|random
//! [steps]` builds a fleet of N point-mass agents with the paper's tuning (`Scenario::grid_fleet`:
//! a jittered 3 m grid, or the random feasible start at a 4 m pitch), validates it, runs
//! `steps` control steps (default 10) and prints, as CSV, `n, start, setup_s, median_step_s,
//! min_step_s, peak_rss_mib, safe`. `scripts/scaling.py` runs it for every N and draws the curve.

use gvdeploy::plant::PointMass;
use gvdeploy::sim::{Scenario, Simulation};
use std::time::Instant;

/// The process's peak resident memory (MiB), from Linux's `/proc/self/status` (`VmHWM`).
fn peak_rss_mib() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let line = status.lines().find(|l| l.starts_with("VmHWM:"));
    let kib: f64 = line
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(f64::NAN);
    kib / 1024.0
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(1000);
    let grid = args.get(2).is_none_or(|a| a != "random");
    let steps: usize = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(10);
    let mut scenario = if grid {
        Scenario::grid_fleet(n, 3.0, Some(0.3), 1)
    } else {
        Scenario::grid_fleet(n, 4.0, None, 1)
    };
    scenario.duration = scenario.controller.ts() * (steps + 1) as f64;
    let started = Instant::now();
    let mut sim = match Simulation::new(scenario, PointMass::new) {
        Ok(sim) => sim,
        Err(e) => {
            eprintln!("scaling: {e}");
            std::process::exit(2);
        }
    };
    let setup = started.elapsed().as_secs_f64();
    let mut times: Vec<f64> = (0..steps)
        .map(|_| {
            let t = Instant::now();
            sim.step();
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let start = if grid { "grid" } else { "random" };
    println!(
        "{n},{start},{setup:.4},{:.6},{:.6},{:.1},{}",
        times[times.len() / 2],
        times[0],
        peak_rss_mib(),
        sim.monitor().safe()
    );
}
