//! A run's `summary.json` and its table on the terminal, and the error that makes an unsafe run
//! exit with code 3.

pub use gvdeploy_scenario::summary::{nearest_rank, Progress, Summary};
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

/// `2.86e-2`, and `0` for zero (not `0.00e0`).
fn sci(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else {
        format!("{v:.2e}")
    }
}

/// Fleets up to this size get a row per agent; larger ones the median and the worst.
const TABLE_UP_TO: usize = 40;

/// The median and the worst agent of each column (summary.json has every agent).
fn fleet_table(s: &Summary) -> String {
    let column = |f: &dyn Fn(&gvdeploy_scenario::summary::FinalAgent) -> Option<f64>| {
        let mut v: Vec<(f64, usize)> = (s.final_agents.iter())
            .filter_map(|a| f(a).filter(|x| x.is_finite()).map(|x| (x, a.id)))
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        match (v.get(v.len() / 2), v.last()) {
            (Some(m), Some(w)) => {
                format!("median {}, worst {} (agent {})", sci(m.0), sci(w.0), w.1)
            }
            _ => "-".into(),
        }
    };
    let mut t = format!(
        "\n{} agents (each in summary.json):\n",
        s.final_agents.len()
    );
    t += &format!(
        "  |x − x̄| [m]          {}\n",
        column(&|a| Some(a.dist_real_nominal))
    );
    t += &format!(
        "  |x̄ − cheb| [m]       {}\n",
        column(&|a| a.dist_nominal_chebyshev)
    );
    t += &format!(
        "  off model (1) [m]    {}\n",
        column(&|a| Some(a.max_model_deviation))
    );
    t
}

/// `n` things, the noun in the plural unless there is one ("1 agent", "4 agents", "0 faults").
pub fn counted(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

/// The plant's name as the run's texts say it: `point-mass` (model (1)) or `quadrotor`.
pub fn plant_words(name: &str) -> &str {
    match name {
        "integrator" => "point-mass",
        other => other,
    }
}

/// Why the MPC fell back, when it did: by the fallback used (each keeps the guarantee).
fn fallback_line(s: &Summary) -> String {
    // an older summary.json has no breakdown
    if s.fallback_steps == 0 || s.fallbacks == Default::default() {
        return String::new();
    }
    let f = &s.fallbacks;
    let parts: Vec<String> = [
        (f.plan_tail, "kept the previous plan"),
        (f.hold, "held the nominal"),
        (f.recover, "steered the nominal back into the cell"),
    ]
    .iter()
    .filter(|(n, _)| *n > 0)
    .map(|(n, what)| format!("{n} {what}"))
    .collect();
    format!(
        "fallbacks: in {} the MPC had no solution (that step's constraints admitted no plan from the nominal): {} (each keeps the guarantee)\n",
        counted(s.fallback_steps, "agent-step"),
        parts.join(", ")
    )
}

/// Whether the fleet deployed: from when every nominal stayed within
/// [`Progress::CONVERGED`](gvdeploy_scenario::summary::Progress::CONVERGED) of its target (its
/// Chebyshev centre, or under the centroid objective the projected centroid it aims at), or how
/// far the farthest one still was at the end.
fn deployment_line(s: &Summary) -> String {
    let tol = gvdeploy_scenario::summary::Progress::CONVERGED;
    let centroids = s.final_agents.iter().any(|f| f.centroid.is_some());
    let target = if centroids {
        "target (the projected centroid it aims at)"
    } else {
        "Chebyshev centre"
    };
    match s.time_to_converge_s {
        Some(t) => {
            format!("deployed: every nominal within {tol} m of its {target} from t = {t:.1} s on\n")
        }
        None => {
            let far = (s.final_agents.iter())
                .map(|f| {
                    (f.dist_nominal_centroid.or(f.dist_nominal_chebyshev)).unwrap_or(f64::INFINITY)
                })
                .fold(0.0_f64, f64::max);
            format!("not deployed: at the end the farthest nominal is {far:.3} m from its {target} (deployed: all within {tol} m)\n")
        }
    }
}

/// What the links did to a run with a transport or injected faults: the faults, the broadcasts
/// its agents went without (and why fallbacks ran), the leash or the brakes, and the agents lost.
fn transport_lines(s: &Summary) -> String {
    let Some(tr) = &s.transport else {
        return String::new();
    };
    let mut faults = Vec::new();
    if tr.loss > 0.0 {
        faults.push(format!("{:.0} % loss", tr.loss * 100.0));
    }
    if tr.delay_ms > 0 {
        faults.push(format!("{} ms delay", tr.delay_ms));
    }
    if tr.jitter_ms > 0 {
        faults.push(format!("{} ms jitter", tr.jitter_ms));
    }
    let faults = match faults.is_empty() {
        _ if tr.clock == gvdeploy_scenario::summary::UNKNOWN_CLOCK => {
            "faults injected by the agents' options, if any, not recorded".to_string()
        }
        true => "no injected fault".to_string(),
        false => format!("{} (fault seed {})", faults.join(", "), tr.fault_seed),
    };
    let restraint = match tr.leash_m {
        Some(l) => format!("every agent on a leash of at most {l:.2} m"),
        None => format!("{} agent-steps braked", tr.braked_steps),
    };
    let mut t = format!(
        "links ({}, {}): {faults}; {} neighbour-steps on a grown stale broadcast, {} held; {restraint}\n",
        tr.kind, tr.clock, tr.stale_broadcasts, tr.held_broadcasts
    );
    for a in &tr.lost_agents {
        t += &format!(
            "lost: agent {} at t = {:.1} s (its process ended; its row below is its last step, and its neighbours held it)\n",
            a.agent, a.last_t
        );
    }
    t
}

/// The table printed after a run.
pub fn table(s: &Summary, written: &[PathBuf]) -> String {
    let mut t = String::new();
    let plant = plant_words(&s.plant);
    t += &format!(
        "{}, {plant} plant, {} control steps over {:.1} s (simulated in {:.3} s)\n",
        counted(s.agents, "agent"),
        s.steps,
        s.duration_s,
        s.wall_time_s
    );
    let verdict = match &s.first_violation {
        None => "every real position stayed in its cell".to_string(),
        Some(v) => format!("UNSAFE: {}", v.describe()),
    };
    // one agent has no other to be near
    let apart = match s.min_pair_distance.is_finite() {
        true => format!(
            "smallest distance between agents {:.3} m",
            s.min_pair_distance
        ),
        false => "no other agent".to_string(),
    };
    t += &format!(
        "smallest cell margin {:.4} m ({verdict}), {apart}, fallbacks {}, clamped duty cycles {}\n",
        s.min_cell_margin, s.fallback_steps, s.clamped_steps
    );
    if let Some(a) = s.max_altitude_error {
        t += &format!("largest altitude error {a:.4} m\n");
    }
    t += &fallback_line(s);
    t += &deployment_line(s);
    t += &transport_lines(s);
    let declared: Vec<usize> = (s.final_agents.iter())
        .filter(|f| f.guarantee != "rectangle")
        .map(|f| f.id)
        .collect();
    t += &guarantee_line(&declared, s.final_agents.len());
    t.push('\n');
    if s.final_agents.len() > TABLE_UP_TO {
        t += &fleet_table(s);
    } else {
        t += "\nagent   real x   real y   |x − x̄| [m]   |x̄ − cheb| [m]   off model (1) [m]\n";
        let lost = |id: usize| {
            (s.transport.iter().flat_map(|tr| &tr.lost_agents))
                .find(|a| a.agent == id)
                .map_or(String::new(), |a| format!("   lost at {:.1} s", a.last_t))
        };
        for f in &s.final_agents {
            let cheb = f.dist_nominal_chebyshev.map_or("-".into(), sci);
            t += &format!(
                "{:>5} {:>8.3} {:>8.3} {:>13.4} {:>16} {:>19}{}\n",
                f.id,
                f.real[0],
                f.real[1],
                f.dist_real_nominal,
                cheb,
                sci(f.max_model_deviation),
                lost(f.id)
            );
        }
    }
    t += "\nwrote:";
    for w in written {
        t += &format!(" {}", w.display());
    }
    t
}

/// The fleet's guarantee in one line, from the agents (1-based) whose level is `declared`.
pub fn guarantee_line(declared: &[usize], agents: usize) -> String {
    let ids: Vec<String> = declared.iter().map(usize::to_string).collect();
    match declared.len() {
        0 => "guarantee: rectangle for every agent (proved for every error sequence in its R0, for the plant flown)".into(),
        n if n == agents => "guarantee: declared for every agent (only the declared faults were checked, not every error in R0)".into(),
        1 => format!("guarantee: rectangle, but declared for agent {} (a fault declared beyond its rectangle)", ids[0]),
        _ => format!("guarantee: rectangle, but declared for agents {} (faults declared beyond their rectangles)", ids.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A two-agent run over Zenoh whose agent 2 was lost at 10 s, as `summary.json` holds it.
    const LOST: &str = r#"{"plant": "integrator", "guarantee": "rectangle", "agents": 2, "steps": 101,
        "duration_s": 20.0, "seed": 1, "workspace": [[0, 0], [1, 0], [1, 1]],
        "half_extents": [[0.2, 0.2], [0.2, 0.2]], "safe": true, "beyond_guarantees": [],
        "first_violation": null, "min_cell_margin": 0.5, "min_pair_distance": 2.0,
        "fallback_steps": 7, "fallbacks": {"plan_tail": 5, "hold": 2, "recover": 0},
        "clamped_steps": 0, "max_altitude_error": null, "converged": false,
        "time_to_converge_s": null, "covering_radius": null, "chebyshev_radius_sum": 1.0,
        "min_chebyshev_radius_sum": 1.0, "wall_time_s": 3.0,
        "final": [
          {"id": 1, "real": [0, 0], "nominal": [0, 0], "chebyshev": [0, 0], "dist_real_nominal": 0,
           "dist_nominal_chebyshev": 0, "max_model_deviation": 0, "guarantee": "rectangle"},
          {"id": 2, "real": [1, 1], "nominal": [1, 1], "chebyshev": [1, 0], "dist_real_nominal": 0,
           "dist_nominal_chebyshev": 1, "max_model_deviation": 0, "guarantee": "rectangle"}],
        "transport": {"kind": "zenoh", "clock": "lockstep", "processes": 2, "loss": 0.1,
          "delay_ms": 0, "jitter_ms": 50, "fault_seed": 7,
          "lost_agents": [{"agent": 2, "last_step": 50, "last_t": 10.0}],
          "stale_broadcasts": 12, "held_broadcasts": 50, "step_ms_median": 1.0,
          "step_ms_p99": 2.0, "leash_m": 0.8}}"#;

    #[test]
    fn the_text_says_what_the_links_did_and_which_agent_was_lost_when() {
        let s = Summary::parse(LOST).unwrap();
        let text = table(&s, &[]);
        assert!(text.contains("links (zenoh, lockstep): 10 % loss, 50 ms jitter (fault seed 7); 12 neighbour-steps on a grown stale broadcast, 50 held; every agent on a leash of at most 0.80 m\n"), "{text}");
        assert!(
            text.contains("lost: agent 2 at t = 10.0 s (its process ended"),
            "{text}"
        );
        assert!(text.contains("fallbacks: in 7 agent-steps the MPC had no solution (that step's constraints admitted no plan from the nominal): 5 kept the previous plan, 2 held the nominal (each keeps the guarantee)\n"), "{text}");
        let row = text.lines().find(|l| l.starts_with("    2 ")).unwrap();
        assert!(row.ends_with("lost at 10.0 s"), "{row}");
        let alone = Summary {
            transport: None,
            ..s
        };
        assert!(!table(&alone, &[]).contains("links"));
    }
}
