//! `gvdeploy replay DIR --mcap FILE`: a run directory's `steps.jsonl` (and `trajectory.csv`,
//! for a fleet of quadrotors) as the MCAP recording `gvdeploy run --mcap` writes.

use crate::outputs::files::Partial;
use crate::outputs::recorder::{close_mcap, open_mcap, McapCompression};
use anyhow::{bail, Context, Result};
use gvdeploy_scenario::steps::StepsLine;
use gvdeploy_scenario::trajectory::TrajectoryRow;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

/// Writes the recording of the run in `dir` to `target`; returns the steps it holds.
pub fn write(dir: &Path, target: &Path, compression: McapCompression) -> Result<usize> {
    crate::outputs::files::check_target("--mcap", target)?;
    let file = gvdeploy_scenario::load(&super::scenario_path(dir)?)?;
    let plan = file.plan()?;
    let sc = &file.scenario;
    let tubes = plan.designs().iter().map(|d| d.tube().clone()).collect();
    let trajectory = dir.join("trajectory.csv");
    let flying = matches!(sc.plant, gvdeploy::sim::PlantModel::Quadrotor(_));
    let mut rows = if flying && trajectory.is_file() {
        Some(Rows::open(&trajectory)?)
    } else {
        None
    };
    let fleet = gvdeploy_mcap::Fleet {
        odometry: rows.is_some(),
        ..gvdeploy_mcap::Fleet::of(sc, tubes)
    };
    let partial = Partial::new(target)?;
    let mut mcap = open_mcap(partial.path(), fleet, compression)?;
    let steps = dir.join("steps.jsonl");
    let text = std::fs::read_to_string(&steps).with_context(|| {
        format!(
            "cannot read {} (the run must write steps.jsonl)",
            steps.display()
        )
    })?;
    let mut count = 0;
    let context = || format!("cannot write {}", target.display());
    for (k, line) in text.lines().enumerate() {
        let step = StepsLine::parse(line)
            .with_context(|| format!("{} line {}", steps.display(), k + 1))?;
        // the samples up to this step first, as the run sends them
        while let Some(r) = rows
            .as_mut()
            .map(|r| r.next_until(step.t))
            .transpose()?
            .flatten()
        {
            let state: [f64; 12] = std::array::from_fn(|j| r.values[j]);
            let i = r.agent.saturating_sub(1);
            mcap.odometry(i, r.t, &state).with_context(context)?;
        }
        mcap.step(&step).with_context(context)?;
        count += 1;
    }
    if count == 0 {
        bail!("{} has no step", steps.display());
    }
    close_mcap(mcap).with_context(context)?;
    partial.commit()?;
    Ok(count)
}

/// `trajectory.csv` read a row at a time.
struct Rows {
    path: PathBuf,
    lines: std::io::Lines<BufReader<std::fs::File>>,
    line: usize,
    ahead: Option<TrajectoryRow>,
}

impl Rows {
    fn open(path: &Path) -> Result<Self> {
        let f =
            std::fs::File::open(path).with_context(|| format!("cannot read {}", path.display()))?;
        let mut lines = BufReader::new(f).lines();
        // the header
        lines
            .next()
            .transpose()
            .with_context(|| format!("cannot read {}", path.display()))?;
        Ok(Self {
            path: path.to_path_buf(),
            lines,
            line: 1,
            ahead: None,
        })
    }

    /// The next row at or before `t`, if any.
    fn next_until(&mut self, t: f64) -> Result<Option<TrajectoryRow>> {
        if self.ahead.is_none() {
            let Some(text) = self
                .lines
                .next()
                .transpose()
                .with_context(|| format!("cannot read {}", self.path.display()))?
            else {
                return Ok(None);
            };
            self.line += 1;
            let row = TrajectoryRow::parse(&text)
                .map_err(|e| anyhow::anyhow!("{} line {}: {e}", self.path.display(), self.line))?;
            self.ahead = Some(row);
        }
        Ok(self.ahead.take_if(|r| r.t <= t + 1e-9))
    }
}
