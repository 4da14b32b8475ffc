//! The acknowledged-motion rule's window, as each agent of a fleet resolves it from the same
//! scenario, and what a fleet under message loss is told before it starts (in process too).

use gvdeploy::sim::FleetPlan;

/// The acknowledged-motion rule's window (`--ack-steps`): [`FleetPlan::ack_window`].
pub fn ack_window(given: Option<u64>, plan: &FleetPlan) -> u64 {
    plan.ack_window(given)
}

/// What a fleet under message loss should know before it starts. Without a change limit on the
/// nominal inputs a silent neighbour may move `N + 1` periods at full speed before it brakes
/// (docs/protocol.md, "Choosing the window"): said, with the distance.
pub fn loss_warnings(window: Option<u64>, plan: &FleetPlan) -> Vec<String> {
    if plan.input_change().is_some() {
        return Vec::new();
    }
    let sigma = (plan.designs().iter()).fold(0.0_f64, |m, d| m.max(d.nominal_speed_bound().amax()));
    let periods = ack_window(window, plan) + 1;
    vec![format!(
        "controller.input_change is not set: under message loss a silent neighbour may move {:.2} m per axis before it brakes ({periods} periods at full speed), and an agent's own cell may shrink off it (the fleet's cells stay disjoint); set input_change (m/s per period) to bound that",
        periods as f64 * plan.scenario().controller.ts() * sigma
    )]
}
