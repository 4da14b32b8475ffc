//! The acknowledged-motion rule's window, as each agent of a fleet resolves it from the same
//! scenario, and what a fleet under message loss is told before it starts.

use gvdeploy::sim::FleetPlan;

/// The acknowledged-motion rule's window (`--ack-steps`, `docs/protocol.md`, "Choosing the
/// window"): the steps an agent may go on moving after its last broadcast that every live agent
/// is known to have heard. Every agent of a fleet must use the same (each resolves it from the
/// same scenario, and the launcher gives each the same option). By default 1 where the plant's
/// tube is proved for every input sequence, braking ones included (model (1), a certified
/// quadrotor fleet): a silent neighbour then grows least, and the loss campaign kept every agent
/// in its own cell. Otherwise 2: a declared plant's tube is not proved for a brake and go
/// again, which the window 1 makes far more frequent (docs/benchmarks.md).
pub fn ack_window(given: Option<u64>, plan: &FleetPlan) -> u64 {
    let proved = plan.scenario().every_input_proved();
    given.unwrap_or(if proved { 1 } else { 2 })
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
