//! `--transport ros2`: one `gvdeploy-vehicle` process per agent, started beside the agents and
//! stopped after them.

use super::{binary, Process};
use crate::fleet_error::{FleetError, Result};
use crate::options::{ClockArg, IoArg, ProcessArgs, VehicleArgs};
use std::path::Path;
use std::time::{Duration, Instant};

/// Starts the vehicles of `n` agents, each given `every` with its agent's id (the scenario, the
/// plan, the session: a client of the router, the folder its log and record go to), on `clock`
/// from `start_ns`.
pub(super) fn start(
    n: usize,
    every: &ProcessArgs,
    (clock, io): (ClockArg, IoArg),
    start_ns: u64,
) -> Result<Vec<Process>> {
    let mut vehicles = Vec::with_capacity(n);
    let vehicle_bin = binary("gvdeploy-vehicle")?;
    let dir = &every.out;
    for id in 1..=n {
        let vehicle = VehicleArgs {
            process: ProcessArgs {
                id: id as u64,
                ..every.clone()
            },
            clock,
            io,
            start_ns: Some(start_ns),
            ..VehicleArgs::new(every.file.clone(), id as u64)
        };
        let name = format!("vehicle-{id}");
        vehicles.push(Process::start(&vehicle_bin, &name, &vehicle, dir)?);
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
