//! The transport options of an in-process run: the link faults, the window and the clock are the
//! protocol's ([`gvdeploy::protocol`]), which runs in process as over Zenoh.

use super::{ClockArg, TransportArgs};
use gvdeploy::sim::FleetPlan;
use gvdeploy_scenario::summary::TransportOut;

impl TransportArgs {
    /// The links of an in-process run: `Some((faults, realtime))` when a fault, the window or
    /// the real-time clock is asked for (every agent then hears the fleet through the protocol,
    /// [`gvdeploy::sim::Simulation::with_faults`]), `None` for the plain in-process run.
    pub fn in_process_faults(
        &self,
        plan: &FleetPlan,
    ) -> Option<(gvdeploy::protocol::LinkFaults, bool)> {
        let faults = self.link.faults(plan.scenario().controller.ts());
        let realtime = self.clock == ClockArg::Realtime;
        let asked = self.link.ack_steps.is_some() || self.link.leash.is_some();
        (!faults.none() || realtime || asked).then_some((faults, realtime))
    }

    /// The leash an in-process run over lossy links flies.
    pub fn leash(&self, plan: &FleetPlan) -> Option<gvdeploy::protocol::LeashBounds> {
        self.link.leash(plan, self.clock == ClockArg::Realtime)
    }

    /// The window an in-process run over lossy links uses.
    pub fn window(&self, plan: &FleetPlan) -> u64 {
        plan.ack_window(self.link.ack_steps)
    }

    /// `summary.json`'s transport section of an in-process run over lossy links.
    pub fn in_process_figures(
        &self,
        plan: &FleetPlan,
        c: gvdeploy::sim::LossCounts,
    ) -> TransportOut {
        TransportOut {
            kind: "local".into(),
            processes: 1,
            stale_broadcasts: c.stale,
            held_broadcasts: c.held,
            kept_cells: c.kept,
            braked_steps: c.braked,
            poses_missing: None,
            rejected: None,
            security: None,
            ..self.configured(plan)
        }
    }
}
