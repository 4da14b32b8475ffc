//! The injected link faults and the protocol's options under loss, shared by `gvdeploy run`
//! and `gvdeploy-agent` (one set of defaults), and what an agent process is handed of them.

use crate::window::{leash_bounds, parse_leash, LeashArg};
use gvdeploy::protocol::{LeashBounds, LinkFaults};

/// The injected link faults and the rule for a dead agent: options of both `gvdeploy run
/// --transport zenoh` and `gvdeploy-agent`, with one set of defaults.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(deny_unknown_fields)]
pub struct LinkArgs {
    /// Probability that a broadcast is lost on a link, in [0, 1) (in process too).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0.0))]
    pub loss: f64,
    /// Delay added to every broadcast (ms; in process: real time only).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0))]
    pub delay_ms: u64,
    /// Largest extra delay, uniform per broadcast and link (ms; in process: real time only).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0))]
    pub jitter_ms: u64,
    /// Seed of the injected loss and jitter: one stream per link and step, the same in process
    /// and over Zenoh.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = DEFAULT_FAULT_SEED))]
    pub fault_seed: u64,
    /// Zenoh: periods after a dead agent's last broadcast until its vehicle holds position.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = DEFAULT_HOLD_STEPS))]
    pub hold_steps: u64,
    /// The acknowledged-motion rule's window: an agent moves freely at step k only if
    /// every live agent is known to have heard its broadcast of step k − N, else it brakes (1
    /// to 100; every agent of a fleet uses the same). Default: 1 where the plant's tube is
    /// proved for every input (model (1), a certified quadrotor), else 2 (docs/protocol.md).
    #[cfg_attr(feature = "clap", arg(long, value_parser = clap::value_parser!(u64).range(ACK_STEPS)))]
    pub ack_steps: Option<u64>,
    /// The leash every agent flies under loss instead of braking (docs/protocol.md, "The
    /// leash"): its longest half-size in metres (> 0, at most 1e6), or `off` for the
    /// acknowledged-motion rule's brake. Default: on, of the fleet's default length, when a
    /// fault is injected (--loss, --delay-ms, --jitter-ms) or the clock is real time.
    #[cfg_attr(feature = "clap", arg(long, value_parser = parse_leash))]
    pub leash: Option<LeashArg>,
    /// Losses in bursts of 1 to N steps (Gilbert–Elliott-like; --loss the long-run share; 0:
    /// independent losses; in process too).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0, value_parser = clap::value_parser!(u64).range(BURST_STEPS)))]
    pub burst_steps: u64,
    /// Agent N's broadcasts all lost from T for D seconds (its radio fails; in process too).
    #[cfg_attr(feature = "clap", arg(long, value_name = "N@T+D", value_parser = parse_at))]
    pub mute: Option<(usize, f64, f64)>,
}

impl LinkArgs {
    /// The leash a fleet of `plan` flies: as `--leash` says, else on (the fleet's default
    /// length) when faults are injected or the clock is real time (`lossy`).
    pub fn leash(&self, plan: &gvdeploy::sim::FleetPlan, lossy: bool) -> Option<LeashBounds> {
        let ts = plan.scenario().controller.ts();
        leash_bounds(self.leash, plan, lossy || !self.faults(ts).none())
    }

    /// The injected faults these options ask for, for a fleet of control period `ts` (s): the
    /// muted span runs over the steps whose time lies in `[T, T + D)`.
    pub fn faults(&self, ts: f64) -> LinkFaults {
        LinkFaults {
            loss: self.loss,
            delay: std::time::Duration::from_millis(self.delay_ms),
            jitter: std::time::Duration::from_millis(self.jitter_ms),
            seed: self.fault_seed,
            burst: self.burst_steps,
            mute: self.mute.map(|m| mute_steps(m, ts)),
        }
    }

    /// The ranges clap checks on the command line, for options that come as a document.
    pub fn validate(&self) -> Result<(), OptionError> {
        if !(0.0..1.0).contains(&self.loss) {
            return Err(OptionError::Loss(self.loss));
        }
        if let Some(n) = self.ack_steps.filter(|n| !ACK_STEPS.contains(n)) {
            return Err(OptionError::AckSteps(n));
        }
        if !BURST_STEPS.contains(&self.burst_steps) {
            return Err(OptionError::BurstSteps(self.burst_steps));
        }
        if let Some(LeashArg::Max(m)) = self.leash {
            parse_leash(&format!("{m:?}")).map_err(OptionError::Value)?;
        }
        if let Some((n, t, d)) = self.mute {
            parse_at(&format!("{n}@{t:?}+{d:?}")).map_err(OptionError::Value)?;
        }
        Ok(())
    }
}

/// An option out of its range, in a process's options (the command line's or a document's):
/// what is wrong and what is allowed, in one line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OptionError {
    /// `--id 0`.
    #[error("--id 0: agents count from 1")]
    IdZero,
    /// `--loss` outside `[0, 1)`.
    #[error("--loss must be in [0, 1), got {0}")]
    Loss(f64),
    /// `--ack-steps` outside 1 to 100.
    #[error("--ack-steps {0}: allowed 1 to 100")]
    AckSteps(u64),
    /// `--burst-steps` beyond 1000.
    #[error("--burst-steps {0}: allowed 0 to 1000")]
    BurstSteps(u64),
    /// `--ros-domain` beyond 232.
    #[error("--ros-domain {0}: allowed 0 to 232")]
    RosDomain(u32),
    /// `--pose-timeout-ms` without `--io ros2`.
    #[error("--pose-timeout-ms needs --io ros2 or px4")]
    PoseTimeoutWithoutRos2,
    /// `--pose-timeout-ms 0`.
    #[error("--pose-timeout-ms must be at least 1")]
    PoseTimeoutZero,
    /// `--silent-at` not a time.
    #[error("--silent-at must be a time >= 0 (s), got {0}")]
    SilentAt(f64),
    /// A value its option's parser refuses (`--leash`, `--mute`, `--ros-namespace`): its
    /// message.
    #[error("{0}")]
    Value(String),
}

impl Default for LinkArgs {
    /// The options' defaults, as the command line has them.
    fn default() -> Self {
        Self {
            loss: 0.0,
            delay_ms: 0,
            jitter_ms: 0,
            fault_seed: DEFAULT_FAULT_SEED,
            hold_steps: DEFAULT_HOLD_STEPS,
            ack_steps: None,
            leash: None,
            burst_steps: 0,
            mute: None,
        }
    }
}

/// `--ack-steps`'s range.
const ACK_STEPS: std::ops::RangeInclusive<u64> = 1..=100;
/// `--burst-steps`'s range.
const BURST_STEPS: std::ops::RangeInclusive<u64> = 0..=1000;
/// `--fault-seed`'s default.
const DEFAULT_FAULT_SEED: u64 = 1;
/// `--hold-steps`'s default.
const DEFAULT_HOLD_STEPS: u64 = 2;

/// `--mute N@T+D` as [`LinkFaults::mute`] for a control period `ts`: agent `N − 1`, the steps
/// whose time lies in `[T, T + D)`.
pub fn mute_steps((n, t, d): (usize, f64, f64), ts: f64) -> (u32, u64, u64) {
    let step = |t: f64| (t / ts - 1e-9).ceil().max(0.0) as u64;
    (n.saturating_sub(1) as u32, step(t), step(t + d))
}

/// `AGENT@TIME` or `AGENT@TIME+SECONDS` (agent 1-based, seconds >= 0).
pub(crate) fn parse_at(s: &str) -> Result<(usize, f64, f64), String> {
    let bad = || format!("{s:?}: expected AGENT@TIME (e.g. 3@10) or AGENT@TIME+SECONDS (3@10+2)");
    let (agent, rest) = s.split_once('@').ok_or_else(bad)?;
    let (t, d) = rest.split_once('+').unwrap_or((rest, "0"));
    let agent: usize = agent.trim().parse().map_err(|_| bad())?;
    let (t, d): (f64, f64) = (
        t.trim().parse().map_err(|_| bad())?,
        d.trim().parse().map_err(|_| bad())?,
    );
    if agent == 0 || !(t.is_finite() && t >= 0.0 && d.is_finite() && d >= 0.0) {
        return Err(bad());
    }
    Ok((agent, t, d))
}
