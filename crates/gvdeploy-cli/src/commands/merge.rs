//! `gvdeploy merge`: the records of agent processes started by hand (`gvdeploy agent … --out DIR`
//! on each vehicle, `agent-N.jsonl` copied into one directory) merged into the outputs of a run:
//! the same merge, monitor and files as `gvdeploy run --transport zenoh`.

use crate::outputs::files::check_input_dir;
use crate::outputs::fleet_run::{execute, Shown};
use crate::outputs::Staging;
use anyhow::{bail, Result};
use gvdeploy_fleet::merge::Merged;
use gvdeploy_scenario::record::{agent_record_path, vehicle_record_path};
use gvdeploy_scenario::summary::{TransportOut, UNKNOWN_CLOCK};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The directory holding agent-1.jsonl … agent-N.jsonl (and vehicle-N.jsonl over ROS 2).
    dir: PathBuf,
    /// The scenario the agents flew (default: DIR/scenario.toml, as the launcher leaves it).
    #[arg(long, value_name = "FILE")]
    scenario: Option<PathBuf>,
    /// Where the outputs go (default: DIR, beside the records).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also write replay.html.
    #[arg(long)]
    replay: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Print the summary as JSON instead of a table.
    #[arg(long)]
    json: bool,
}

impl MergeArgs {
    /// Whether the answer, error included, is JSON.
    pub fn json(&self) -> bool {
        self.json
    }
}

pub fn run(args: &MergeArgs) -> Result<()> {
    let dir = &args.dir;
    check_input_dir(dir, "a directory of agent records (agent-N.jsonl)")?;
    let path = args
        .scenario
        .clone()
        .unwrap_or_else(|| dir.join("scenario.toml"));
    if args.scenario.is_none() && !path.is_file() {
        bail!(
            "{} holds no scenario.toml; allowed: --scenario FILE, the file the agents flew",
            dir.display()
        );
    }
    let mut file = gvdeploy_scenario::load(&path)?;
    file.output.directory = args.out.clone().unwrap_or_else(|| dir.clone());
    let n = file.scenario.agents.len();
    if let Some(missing) = (1..=n).find(|&id| !agent_record_path(dir, id).is_file()) {
        bail!(
            "{} has no agent-{missing}.jsonl; allowed: the records of all {n} agents of {} \
             (agent-1.jsonl to agent-{n}.jsonl, as gvdeploy agent --out writes them)",
            dir.display(),
            path.display()
        );
    }
    let started = Instant::now();
    let plan = file.plan()?;
    let configured = configured(dir, n);
    // a process started by hand that ended early is a lost agent, as a killed one
    let mut merged = Merged::read(&file, plan, dir, vec![true; n], configured)?;
    let staging = Staging::new(&file.output.directory)?;
    let shown = Shown {
        quiet: args.quiet,
        json: args.json,
        scenario_toml: gvdeploy_scenario::to_toml(&file).ok(),
        replay: args.replay,
        animate: None,
        mcap: None,
        mcap_compression: Default::default(),
        foxglove: None,
        painters: match file.output.figures {
            true => Some(crate::figures::raster::Painters::start(2)?),
            false => None,
        },
    };
    execute(&mut merged, staging, &file.output, &shown, started)
}

/// What is known of the links: the transport (ROS 2 where vehicles left records) and the
/// processes; the agents' clock and injected faults are their own options, not in the records.
fn configured(dir: &Path, n: usize) -> TransportOut {
    let ros2 = vehicle_record_path(dir, 1).is_file();
    TransportOut {
        kind: if ros2 { "ros2" } else { "zenoh" }.into(),
        clock: UNKNOWN_CLOCK.into(),
        processes: n,
        poses_missing: ros2.then_some(0),
        // an insecure agent's records count no refusal: the sum is 0 for them
        rejected: Some(Default::default()),
        // the injected faults, the acknowledgement window and the leash: the agents' options
        ..TransportOut::default()
    }
}
