//! `--transport ros2`: one `gvdeploy-vehicle` process per agent, started beside the agents and
//! stopped after them.

use super::{binary, Process};
use crate::fleet_error::{FleetError, Result};
use crate::options::{write_options, ClockArg, SessionArgs, VehicleArgs};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Starts the vehicles of `n` agents of the scenario and plan in `files`, with `session`
/// (clients of the router), on `clock` from `start_ns`, logging into `dir`.
pub(super) fn start(
    n: usize,
    (scenario_path, plan_path): (&Path, &Path),
    session: SessionArgs,
    clock: ClockArg,
    start_ns: u64,
    dir: &Path,
) -> Result<Vec<Process>> {
    let mut vehicles = Vec::with_capacity(n);
    let vehicle_bin = binary("gvdeploy-vehicle")?;
    for id in 1..=n {
        let log = std::fs::File::create(dir.join(format!("vehicle-{id}.log")))
            .map_err(FleetError::io("cannot write a vehicle's log"))?;
        let vehicle = VehicleArgs {
            plan: Some(plan_path.to_path_buf()),
            session: session.clone(),
            out: dir.to_path_buf(),
            clock,
            start_ns: Some(start_ns),
            ..VehicleArgs::new(scenario_path.to_path_buf(), id as u64)
        };
        let options = dir.join(format!("vehicle-{id}.options.json"));
        write_options(&vehicle, &options)
            .map_err(FleetError::io("cannot write a vehicle's options"))?;
        let child = (Command::new(&vehicle_bin).arg("--options").arg(&options))
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(log)
            .spawn()
            .map_err(FleetError::io("cannot start gvdeploy-vehicle"))?;
        vehicles.push(Process { child, done: None });
    }
    Ok(vehicles)
}

/// Once the agents are done: kills the vehicles of killed agents (they would wait for
/// commands), then waits for the others, which end after their last command.
pub(super) fn finish(vehicles: &mut [Process], killed: &[bool], dir: &Path) -> Result<()> {
    let since = Instant::now();
    for (i, v) in vehicles.iter_mut().enumerate() {
        if killed.get(i).copied().unwrap_or(false) {
            let _ = v.child.kill();
            v.done = v.child.wait().ok();
            continue;
        }
        while v.done.is_none() {
            v.done = v
                .child
                .try_wait()
                .map_err(FleetError::io("cannot watch a vehicle"))?;
            if since.elapsed() > Duration::from_secs(30) {
                let what = format!("vehicle {}'s process did not end after its agent's", i + 1);
                return Err(FleetError::Process(what));
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        if let Some(status) = v.done.filter(|s| !s.success()) {
            let log = std::fs::read_to_string(dir.join(format!("vehicle-{}.log", i + 1)));
            return Err(FleetError::Process(format!(
                "vehicle {}'s process failed ({status}): {}",
                i + 1,
                log.unwrap_or_default()
                    .lines()
                    .last()
                    .unwrap_or("no message")
            )));
        }
    }
    Ok(())
}
