//! A run's `summary.json` and its table on the terminal, and the error that makes an unsafe run
//! exit with code 3.

pub use gvdeploy_scenario::summary::{LostAgent, Progress, Summary, TransportOut};
use std::path::{Path, PathBuf};

/// The exit code of a run that broke its guarantee.
pub const UNSAFE_EXIT_CODE: u8 = 3;

/// A run that broke its guarantee: `main` prints it and exits with [`UNSAFE_EXIT_CODE`].
#[derive(Debug, thiserror::Error)]
#[error("the run was unsafe: {what}; its outputs are in {}", directory.display())]
pub struct UnsafeRun {
    what: String,
    directory: PathBuf,
}

impl UnsafeRun {
    /// `what` broke, the outputs in `directory`.
    pub fn new(what: String, directory: &Path) -> Self {
        Self {
            what,
            directory: directory.to_path_buf(),
        }
    }
}

/// The error to exit with when the run was unsafe.
pub fn unsafe_run(summary: &Summary, directory: &Path) -> Option<UnsafeRun> {
    let what = summary.verdict()?;
    Some(UnsafeRun {
        what,
        directory: directory.to_path_buf(),
    })
}

/// The table printed after a run.
pub fn table(s: &Summary, written: &[PathBuf]) -> String {
    let mut t = String::new();
    let plant = match s.plant {
        "integrator" => "point-mass",
        other => other,
    };
    t += &format!(
        "{} agents, {plant} plant, {} control steps over {:.1} s (simulated in {:.3} s)\n",
        s.agents, s.steps, s.duration_s, s.wall_time_s
    );
    let verdict = match &s.first_violation {
        None => "every real position stayed in its cell".to_string(),
        Some(v) => format!("UNSAFE: {}", v.describe()),
    };
    t += &format!(
        "smallest cell margin {:.4} m ({verdict}), smallest distance between agents {:.3} m, fallbacks {}, clamped duty cycles {}\n",
        s.min_cell_margin, s.min_pair_distance, s.fallback_steps, s.clamped_steps
    );
    if let Some(a) = s.max_altitude_error {
        t += &format!("largest altitude error {a:.4} m\n");
    }
    let declared: Vec<String> = (s.final_agents.iter())
        .filter(|f| f.guarantee != "rectangle")
        .map(|f| f.id.to_string())
        .collect();
    t += &match declared.len() {
        0 => "guarantee: rectangle for every agent (proved for every error sequence in its R0, for the plant flown)\n".to_string(),
        n if n == s.final_agents.len() => "guarantee: declared (only the declared faults were checked, not every error in R0)\n".to_string(),
        _ => format!("guarantee: rectangle, but declared for agents {}\n", declared.join(", ")),
    };
    t += "\nagent   real x   real y   |x − x̄| [m]   |x̄ − cheb| [m]   off model (1) [m]\n";
    for f in &s.final_agents {
        let cheb = f
            .dist_nominal_chebyshev
            .map_or("-".into(), |d| format!("{d:.2e}"));
        t += &format!(
            "{:>5} {:>8.3} {:>8.3} {:>13.4} {:>16} {:>19.2e}\n",
            f.id, f.real[0], f.real[1], f.dist_real_nominal, cheb, f.max_model_deviation
        );
    }
    t += "\nwrote:";
    for w in written {
        t += &format!(" {}", w.display());
    }
    t
}
