//! What every process of a distributed run (an agent, a vehicle) runs with and does first: its
//! options resolved ([`ProcessOptions`]), the scenario loaded, its agent checked to be one of the
//! fleet's, the fleet's plan — handed (`--plan`, the launcher's `plan.json`) or planned here when
//! none is, said on the process's log so that a run can be checked to have planned once — and
//! its simulated plant.

use super::AgentError;
use crate::tls::Identity;
use crate::{LinkSecurity, Mode};
use gvdeploy::plant::Vehicle;
use gvdeploy::sim::{FleetPlan, Sensor};
use gvdeploy_fleet::options::ProcessArgs;
use gvdeploy_scenario::ScenarioFile;
use std::path::PathBuf;

/// A process's options as it runs with them ([`ProcessArgs`] resolved).
#[derive(Debug, Clone)]
pub struct ProcessOptions {
    /// The scenario file.
    pub file: PathBuf,
    /// The fleet's plan handed (`plan.json`); `None`: the process plans the fleet.
    pub plan: Option<PathBuf>,
    /// The agent (0-based): the process's, or its vehicle's.
    pub id: usize,
    /// The session's mode.
    pub mode: Mode,
    /// Listen endpoints.
    pub listen: Vec<String>,
    /// Endpoints to connect to.
    pub connect: Vec<String>,
    /// The links: mutual TLS with this process's certificate, or plain TCP.
    pub security: LinkSecurity,
    /// The fleet's keys ([`crate::keys`]): an agent's broadcasts signed and checked (`None`:
    /// unsigned).
    pub keys: Option<PathBuf>,
    /// Where the process's record goes.
    pub out: PathBuf,
}

impl ProcessOptions {
    /// `p` resolved for the process `who` names (`Identity::Agent`, `Identity::Vehicle`): its
    /// agent counted from 0, its links' security from its keys (or `--insecure`).
    pub fn resolve(p: ProcessArgs, who: fn(usize) -> Identity) -> Result<Self, AgentError> {
        let id = p.id as usize;
        let security = crate::link_security(&p.session, who(id)).map_err(AgentError::Keys)?;
        Ok(Self {
            file: p.file,
            plan: p.plan,
            id: id.saturating_sub(1),
            mode: p.session.mode.into(),
            listen: p.session.listen,
            connect: p.session.connect,
            security,
            keys: p.session.keys,
            out: p.out,
        })
    }

    /// The scenario and the plan process `bin` flies, its agent checked to be one of the fleet's.
    pub(crate) fn fleet(&self, bin: &str) -> Result<(ScenarioFile, FleetPlan), AgentError> {
        let file = gvdeploy_scenario::load(&self.file).map_err(AgentError::Scenario)?;
        let n = file.scenario.agents.len();
        if self.id >= n {
            return Err(AgentError::Options(format!(
                "--id {} is not an agent; allowed: 1 to {n}",
                self.id + 1
            )));
        }
        let handed = self.plan.as_deref();
        let plan = match handed {
            Some(path) => file.handed_plan(path),
            None => file.plan(),
        }
        .map_err(AgentError::Scenario)?;
        let i = self.id + 1;
        match handed {
            Some(path) => eprintln!("{bin} {i}: the plan handed in {}", path.display()),
            None => eprintln!("{bin} {i}: planned the fleet (no --plan)"),
        }
        Ok((file, plan))
    }

    /// The process's agent's plant at its start and its sensor, logging the 1 ms samples a
    /// detail agent's trajectory keeps.
    pub(crate) fn plant(
        &self,
        file: &ScenarioFile,
        plan: &FleetPlan,
    ) -> Result<(Vehicle, Sensor), AgentError> {
        let i = self.id;
        let n = file.scenario.agents.len();
        let detail = file.output.detail(n).binary_search(&i).is_ok();
        let every = match detail && file.output.trajectory {
            true => file.output.decimation,
            false => 0,
        };
        let none = || AgentError::Options(format!("agent {} has no start in the plan", i + 1));
        let plant = plan.vehicle(i, every).ok_or_else(none)?;
        let sensor = plan.sensors().get(i).cloned().ok_or_else(none)?;
        Ok((plant, sensor))
    }

    /// The Zenoh configuration of the process's session, with the access control `acl` it
    /// enforces itself (a peer that listens), if any.
    pub(crate) fn session_config(
        &self,
        acl: Option<&serde_json::Value>,
    ) -> Result<zenoh::Config, AgentError> {
        let (l, c) = (&self.listen, &self.connect);
        crate::session_config(self.mode, l, c, &self.security, acl).map_err(AgentError::Config)
    }
}
