//! One run of a sweep: its flight and its row (in `sweep.csv`, `sweep.parquet` and a shard's
//! `shard.json`, where its numbers are kept exactly so that a merge summarises as one machine).

use super::draws::{describe_draws, draw};
use crate::outputs::summary::Progress;
use gvdeploy::geometry::Vec2;
use gvdeploy::plant::Vehicle;
use gvdeploy::sim::{Scenario, Simulation};
use gvdeploy_scenario::ScenarioFile;
use serde::{Deserialize, Serialize};

/// `sweep.csv`'s header.
pub(super) const CSV_HEADER: &str = "seed,status,min_cell_margin,fallback_steps,clamped_steps,time_to_converge_s,max_altitude_error,max_model_deviation,covering_radius,draws,reason";

/// `--keep`: which runs get their scenario, exactly as flown, in `runs/seed-S.toml`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum Keep {
    /// The unsafe runs.
    Unsafe,
    /// Every run.
    All,
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum Status {
    Safe,
    Unsafe,
    /// Refused by `validate` (the row's `reason` says why).
    Refused,
}

/// One run's figures.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(super) struct Row {
    pub seed: u64,
    pub status: Status,
    /// Why `validate` refused the run.
    pub reason: Option<String>,
    /// Whether its first breach was by an agent flying a fault declared beyond its rectangle
    /// (outside the guarantees, as declared).
    pub breach_beyond: bool,
    /// `None` when refused.
    pub min_cell_margin: Option<f64>,
    pub fallback_steps: usize,
    pub clamped_steps: usize,
    pub time_to_converge: Option<f64>,
    pub max_altitude_error: Option<f64>,
    /// `None` when refused.
    pub max_model_deviation: Option<f64>,
    /// The covering radius at the end (m).
    pub covering_radius: Option<f64>,
    /// What was drawn beyond the seed, `key=value` separated by `;`.
    pub draws: String,
    /// Whether its scenario was written as `runs/seed-S.toml`.
    pub kept: bool,
    /// The scenario as flown, for `runs/seed-S.toml` (kept per `--keep`).
    #[serde(skip)]
    pub scenario: Option<String>,
}

/// A number as `sweep.csv` writes it (six decimals; `NaN` for a refused run's margin).
pub(super) fn fixed(v: f64) -> String {
    format!("{v:.6}")
}

impl Row {
    /// Its line in `sweep.csv`.
    pub fn csv(&self) -> String {
        let opt = |v: Option<f64>| v.map_or(String::new(), fixed);
        let nan = |v: Option<f64>| fixed(v.unwrap_or(f64::NAN));
        let (status, reason) = match self.status {
            Status::Safe => ("safe", String::new()),
            Status::Unsafe => ("unsafe", String::new()),
            Status::Refused => {
                let r = self.reason.as_deref().unwrap_or_default();
                ("refused", format!("\"{}\"", r.replace('"', "'")))
            }
        };
        format!(
            "{},{status},{},{},{},{},{},{},{},\"{}\",{reason}",
            self.seed,
            nan(self.min_cell_margin),
            self.fallback_steps,
            self.clamped_steps,
            opt(self.time_to_converge),
            opt(self.max_altitude_error),
            nan(self.max_model_deviation),
            opt(self.covering_radius),
            self.draws
        )
    }

    fn refused(seed: u64, reason: String) -> Self {
        Row {
            seed,
            status: Status::Refused,
            reason: Some(reason),
            breach_beyond: false,
            min_cell_margin: None,
            fallback_steps: 0,
            clamped_steps: 0,
            time_to_converge: None,
            max_altitude_error: None,
            max_model_deviation: None,
            covering_radius: None,
            draws: String::new(),
            kept: false,
            scenario: None,
        }
    }
}

/// Runs a validated simulation to its end; the row of its figures.
fn simulate(mut sim: Simulation<Vehicle>, seed: u64) -> Row {
    // convergence as summary.json has it (every nominal within 5 cm of its centre from then on)
    let mut progress = Progress::new(sim.scenario().controller.ts());
    let mut real: Vec<Vec2> = Vec::new();
    while !sim.finished() {
        let step = sim.step();
        progress.observe(step);
        real.clear();
        real.extend(step.agents.iter().map(|a| a.real));
    }
    let sc = sim.scenario();
    let covering = gvdeploy::voronoi::covering_radius_free(&sc.workspace, &sc.obstacles, &real);
    let m = sim.monitor();
    let beyond = |agent: usize| (sc.faults.iter()).any(|f| f.beyond_rectangle && f.agent == agent);
    Row {
        seed,
        status: if m.safe() {
            Status::Safe
        } else {
            Status::Unsafe
        },
        reason: None,
        breach_beyond: m.first_violation.as_ref().is_some_and(|v| beyond(v.agent)),
        min_cell_margin: Some(m.min_cell_margin),
        fallback_steps: m.fallback_steps,
        clamped_steps: sim.plants().iter().map(Vehicle::clamped_steps).sum(),
        time_to_converge: progress.converged_at(),
        max_altitude_error: m.max_altitude_error,
        max_model_deviation: Some(m.max_model_deviation.iter().copied().fold(0.0, f64::max)),
        covering_radius: covering,
        draws: String::new(),
        kept: false,
        scenario: None,
    }
}

/// Run `seed` of the sweep of `file`: drawn, flown, and its scenario kept per `keep`.
pub(super) fn one_run(file: &ScenarioFile, seed: u64, keep: Keep) -> Row {
    let sc = draw(file, seed);
    let draws = describe_draws(file, &sc);
    // the scenario exactly as flown: the draws in place, no [sweep] left to redraw them
    let mut flown = file.clone();
    flown.scenario = sc.clone();
    flown.sweep = Default::default();
    let mut row = flight(sc, seed);
    if keep == Keep::All || row.status == Status::Unsafe {
        row.scenario = gvdeploy_scenario::to_toml(&flown).ok();
        row.kept = row.scenario.is_some();
    }
    row.draws = draws;
    row
}

fn flight(sc: Scenario, seed: u64) -> Row {
    let plan = match sc.clone().plan() {
        Ok(plan) => plan,
        Err(e) => return Row::refused(seed, e.to_string()),
    };
    let result = Simulation::flown(plan, |_| 0).map(|sim| simulate(sim, seed));
    result.unwrap_or_else(|e| Row::refused(seed, e.to_string()))
}
