//! Warnings (issue 21): what a scenario asks for that it probably does not mean — on standard
//! error, never a refusal.

use gvdeploy::sim::{FaultKind, PlantModel, Scenario};
use gvdeploy_scenario::{OutputSpec, SweepSpec};

/// Bytes a row of `trajectory.csv` takes, rounded up (the paper's file: docs/benchmarks.md).
const TRAJECTORY_ROW_BYTES: f64 = 160.0;

/// Output larger than this is worth a word.
const LARGE_OUTPUT_BYTES: f64 = 1e9;

/// What is worth saying about a run of `sc` with outputs `output`, one line each.
pub fn run_warnings(sc: &Scenario, output: &OutputSpec) -> Vec<String> {
    let mut out = Vec::new();
    for (k, f) in sc.faults.iter().enumerate() {
        if f.start >= sc.duration {
            out.push(format!(
                "faults[{}] starts at {} s, not before the run's end ({} s): it never acts",
                k + 1,
                f.start,
                sc.duration
            ));
        }
    }
    if let (PlantModel::Quadrotor(q), true) = (&sc.plant, output.trajectory) {
        let agents = output.detail(sc.agents.len()).len() as f64;
        let rows = agents * sc.duration / q.inner_dt / output.decimation.max(1) as f64;
        let bytes = rows * TRAJECTORY_ROW_BYTES;
        if bytes > LARGE_OUTPUT_BYTES {
            out.push(format!(
                "trajectory.csv will be about {:.1} GB ({rows:.3e} rows of 1 ms samples); raise --decimation or set [output] trajectory = false",
                bytes / 1e9
            ));
        }
    }
    out
}

/// What is worth saying about a sweep: runs that would all be the same.
pub fn sweep_warnings(sc: &Scenario, sweep: &SweepSpec) -> Vec<String> {
    let drawn = sweep.fault_start.is_some()
        || sweep.fault_magnitude.is_some()
        || sweep.workspace_jitter.is_some();
    let seeded = sc.agents.iter().any(|a| a.initial.is_none())
        || sc
            .faults
            .iter()
            .any(|f| matches!(f.kind, FaultKind::UniformNoise { .. }));
    if drawn || seeded {
        return Vec::new();
    }
    vec!["every run of this sweep is the same: every start is given, no fault is noise and [sweep] draws nothing".into()]
}

/// Prints `lines` as warnings on standard error.
pub fn print(lines: &[String]) {
    for l in lines {
        eprintln!("gvdeploy: warning: {l}");
    }
}
