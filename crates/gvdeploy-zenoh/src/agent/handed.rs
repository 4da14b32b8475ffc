//! The fleet's plan in a process of a distributed run: the plan handed (`--plan`, the launcher's
//! `plan.json`), or planned here when none is. The process says on its log which, so that a run
//! can be checked to have planned once.

use super::AgentError;
use gvdeploy::sim::FleetPlan;
use gvdeploy_scenario::ScenarioFile;
use std::path::Path;

/// The plan process `bin` of agent `i` (0-based) flies.
pub(crate) fn fleet_plan(
    file: &ScenarioFile,
    handed: Option<&Path>,
    bin: &str,
    i: usize,
) -> Result<FleetPlan, AgentError> {
    let plan = match handed {
        Some(path) => file.handed_plan(path),
        None => file.plan(),
    }
    .map_err(AgentError::Scenario)?;
    match handed {
        Some(path) => eprintln!("{bin} {}: the plan handed in {}", i + 1, path.display()),
        None => eprintln!("{bin} {}: planned the fleet (no --plan)", i + 1),
    }
    Ok(plan)
}
