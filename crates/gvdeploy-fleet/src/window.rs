//! The acknowledged-motion rule's window and the leash, as each agent of a fleet resolves them
//! from the same scenario, and what a fleet under message loss is told before it starts (in process too).

use gvdeploy::protocol::LeashBounds;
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

/// The leash a fleet of `plan` flies: as `choice` (`--leash`) says, else on (the fleet's
/// default length, [`FleetPlan::leash`](gvdeploy::sim::FleetPlan::leash)) when `lossy` (faults injected, or the real-time
/// clock); every agent of a fleet resolves the same.
pub fn leash_bounds(
    choice: Option<LeashArg>,
    plan: &FleetPlan,
    lossy: bool,
) -> Option<LeashBounds> {
    match choice {
        Some(LeashArg::Off) => None,
        Some(LeashArg::Max(m)) => Some(plan.leash(Some(m))),
        None => lossy.then(|| plan.leash(None)),
    }
}

/// `--leash`: off, or the longest half-size; in an options document, the option's text.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum LeashArg {
    /// The acknowledged-motion rule's brake.
    Off,
    /// A leash of at most this half-size (m).
    Max(f64),
}

impl LeashArg {
    /// The option's value, as `--leash` reads it back (numbers to the bit).
    pub fn to_arg(self) -> String {
        match self {
            LeashArg::Off => "off".to_string(),
            LeashArg::Max(m) => format!("{m:?}"),
        }
    }
}

impl From<LeashArg> for String {
    fn from(l: LeashArg) -> Self {
        l.to_arg()
    }
}

impl TryFrom<String> for LeashArg {
    type Error = String;
    fn try_from(s: String) -> Result<Self, String> {
        parse_leash(&s)
    }
}

pub(crate) fn parse_leash(s: &str) -> Result<LeashArg, String> {
    if s == "off" {
        return Ok(LeashArg::Off);
    }
    match s.parse::<f64>() {
        Ok(m) if m > 0.0 && m <= 1e6 => Ok(LeashArg::Max(m)),
        _ => Err(format!(
            "'{s}' is not a leash; allowed: off, or a length in metres > 0 and <= 1e6"
        )),
    }
}
