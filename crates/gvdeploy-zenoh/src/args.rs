//! The options of one agent process (`gvdeploy-agent`), typed, with their defaults, and the
//! command line the launcher starts each agent with: defined once, for both.

pub use crate::link_args::LinkArgs;
use std::path::PathBuf;

/// One gvdeploy agent in a process of its own, over Zenoh (docs/protocol.md).
#[derive(Debug, Clone, PartialEq, clap::Parser)]
#[command(name = "gvdeploy-agent", version)]
pub struct AgentArgs {
    /// The scenario file (TOML).
    pub file: PathBuf,
    /// The agent, from 1.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub id: u64,
    /// The fleet's id, hexadecimal: every agent of a run uses the same.
    #[arg(long, value_parser = parse_hex)]
    pub fleet: u64,
    /// The fleet's plan (`gvdeploy validate FILE --write-plan PLAN`; the launcher hands its
    /// own): flown as handed, nothing designed again, refused if it is another scenario's.
    /// Default: this process plans the fleet.
    #[arg(long, value_name = "PLAN")]
    pub plan: Option<PathBuf>,
    /// The session: endpoints, mode, credentials.
    #[command(flatten)]
    pub session: SessionArgs,
    /// Where agent-N.jsonl goes.
    #[arg(long, default_value = ".")]
    pub out: PathBuf,
    /// lockstep (a simulation) or realtime (a wall-clock period Ts).
    #[arg(long, value_enum, default_value = "lockstep")]
    pub clock: ClockArg,
    /// Lockstep: how long a step waits for missing broadcasts (ms).
    #[arg(long, default_value_t = 500)]
    pub deadline_ms: u64,
    /// Lockstep: past the deadline, how many steps stale a live agent may be before the step
    /// waits for it (a late agent, not a lost message).
    #[arg(long, default_value_t = 2)]
    pub max_stale: u64,
    /// How long the agent waits for every agent to join before step 0 (ms).
    #[arg(long, default_value_t = 30_000)]
    pub join_ms: u64,
    /// Real time: step 0's wall-clock time (ns since the Unix epoch); default: in one second.
    #[arg(long)]
    pub start_ns: Option<u64>,
    /// The injected link faults and the dead-agent rule (as `gvdeploy run --transport zenoh`).
    #[command(flatten)]
    pub link: LinkArgs,
    /// Fault injection: once the step at this time (s) is logged, stop and wait to be killed.
    #[arg(long)]
    pub halt_at: Option<f64>,
    /// Where the vehicle is: sim (simulated in this process) or ros2 (poses in and commands
    /// out over ROS 2 topics, rmw_zenoh's conventions).
    #[arg(long, value_enum, default_value = "sim")]
    pub io: IoArg,
    /// ROS 2: domain and namespace.
    #[command(flatten)]
    pub ros: RosArgs,
    /// ROS 2: a pose older than this counts as missing and the agent brakes to hold (ms;
    /// default one period Ts).
    #[arg(long)]
    pub pose_timeout_ms: Option<u64>,
}

/// Where an agent's vehicle is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum IoArg {
    /// The scenario's plant, simulated in the agent's process.
    Sim,
    /// Over ROS 2: subscribes agent_N/pose, publishes agent_N/cmd_vel.
    Ros2,
}

/// Where the agents and vehicles sit in the ROS 2 graph.
#[derive(Debug, Clone, PartialEq, Eq, clap::Args)]
pub struct RosArgs {
    /// ROS 2 domain id (ROS_DOMAIN_ID), 0 to 232.
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u32).range(0..=232))]
    pub ros_domain: u32,
    /// ROS 2 namespace of the nodes and topics: absolute, letters, digits, _ and /.
    #[arg(long, default_value = "/gvdeploy", value_parser = parse_namespace)]
    pub ros_namespace: String,
}

impl RosArgs {
    /// The options as a process is given them.
    pub fn to_args(&self) -> Vec<String> {
        vec![
            "--ros-domain".into(),
            self.ros_domain.to_string(),
            "--ros-namespace".into(),
            self.ros_namespace.clone(),
        ]
    }
}

/// A ROS namespace: `/`, or `/name[/name…]` with names of letters, digits and `_` that do not
/// start with a digit.
fn parse_namespace(s: &str) -> Result<String, String> {
    let ok_name = |n: &str| {
        !n.is_empty()
            && !n.starts_with(|c: char| c.is_ascii_digit())
            && n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
    };
    match s.strip_prefix('/') {
        Some("") => Ok(s.to_string()),
        Some(rest) if rest.split('/').all(ok_name) => Ok(s.to_string()),
        _ => Err(format!(
            "{s:?} is not a ROS namespace; allowed: / or /name[/name...] of letters, digits and _"
        )),
    }
}

/// One vehicle of a scenario in a process of its own, over ROS 2 (docs/protocol.md, "ROS 2"):
/// the scenario's plant and sensor (faults included) for agent N, subscribing agent_N/cmd_vel
/// and publishing agent_N/pose (measured) and agent_N/true_pose (real).
#[derive(Debug, Clone, PartialEq, clap::Parser)]
#[command(name = "gvdeploy-vehicle", version)]
pub struct VehicleArgs {
    /// The scenario file (TOML).
    pub file: PathBuf,
    /// The agent whose vehicle this is, from 1.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub id: u64,
    /// The fleet's plan (`gvdeploy validate FILE --write-plan PLAN`; the launcher hands its
    /// own): flown as handed, nothing designed again, refused if it is another scenario's.
    /// Default: this process plans the fleet.
    #[arg(long, value_name = "PLAN")]
    pub plan: Option<PathBuf>,
    /// The session: endpoints, mode, credentials.
    #[command(flatten)]
    pub session: SessionArgs,
    /// Where vehicle-N.jsonl goes.
    #[arg(long, default_value = ".")]
    pub out: PathBuf,
    /// lockstep (poses stamped k Ts, one per command) or realtime (a pose every period).
    #[arg(long, value_enum, default_value = "lockstep")]
    pub clock: ClockArg,
    /// Real time: step 0's wall-clock time (ns since the Unix epoch); default: in one second.
    #[arg(long)]
    pub start_ns: Option<u64>,
    /// Lockstep: how long the vehicle waits for a command before it stops (ms).
    #[arg(long, default_value_t = 30_000)]
    pub join_ms: u64,
    /// ROS 2: domain and namespace.
    #[command(flatten)]
    pub ros: RosArgs,
    /// Fault injection: from this time (s) on the vehicle publishes no pose (a silent sensor
    /// link): it still flies the commands it gets, with which its agent brakes to hold.
    #[arg(long)]
    pub silent_at: Option<f64>,
}

impl VehicleArgs {
    /// The command line that parses back to these options.
    pub fn to_args(&self) -> Vec<std::ffi::OsString> {
        let mut out: Vec<std::ffi::OsString> = vec![self.file.clone().into_os_string()];
        let mut opt = |k: &str, v: String| {
            out.push(k.into());
            out.push(v.into());
        };
        opt("--id", self.id.to_string());
        if let Some(p) = &self.plan {
            opt("--plan", p.display().to_string());
        }
        opt("--out", self.out.display().to_string());
        opt("--clock", clock_name(self.clock).into());
        if let Some(ns) = self.start_ns {
            opt("--start-ns", ns.to_string());
        }
        opt("--join-ms", self.join_ms.to_string());
        if let Some(t) = self.silent_at {
            opt("--silent-at", format!("{t:?}"));
        }
        out.extend(self.ros.to_args().into_iter().map(Into::into));
        out.extend(self.session.to_args().into_iter().map(Into::into));
        out
    }
}

fn mode_name(m: ModeArg) -> &'static str {
    match m {
        ModeArg::Peer => "peer",
        ModeArg::Client => "client",
    }
}

fn clock_name(c: ClockArg) -> &'static str {
    match c {
        ClockArg::Lockstep => "lockstep",
        ClockArg::Realtime => "realtime",
    }
}

/// A process's Zenoh session: where it listens and connects, and with which credentials.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct SessionArgs {
    /// Endpoints to listen on (quic/ADDRESS:PORT; tcp/ with --insecure); none by default.
    #[arg(long)]
    pub listen: Vec<String>,
    /// Endpoints to connect to (a router, another agent, the agent's process).
    #[arg(long)]
    pub connect: Vec<String>,
    /// Session mode: peer (listens and connects) or client (connects to a router only).
    #[arg(long, value_enum, default_value = "peer")]
    pub mode: ModeArg,
    /// The fleet's keys (gvdeploy fleet-keys): links are mutual TLS with this process's
    /// certificate from DIR, and an agent signs every broadcast with agent-N.key and hears only
    /// broadcasts signed by their sender (fleet.pub).
    #[arg(long, value_name = "DIR")]
    pub keys: Option<PathBuf>,
    /// Plain TCP links that anyone who reaches them may join: only on a network you trust
    /// (with --keys, broadcasts are still signed and checked).
    #[arg(long)]
    pub insecure: bool,
}

impl SessionArgs {
    /// The options as a process is given them.
    pub fn to_args(&self) -> Vec<String> {
        let mut out = Vec::new();
        for e in &self.listen {
            out.extend(["--listen".to_string(), e.clone()]);
        }
        for e in &self.connect {
            out.extend(["--connect".to_string(), e.clone()]);
        }
        out.extend(["--mode".to_string(), mode_name(self.mode).into()]);
        if let Some(dir) = &self.keys {
            out.extend(["--keys".to_string(), dir.display().to_string()]);
        }
        if self.insecure {
            out.push("--insecure".into());
        }
        out
    }

    /// The links' security these options ask for: TLS with `who`'s certificate from `--keys`,
    /// or plain TCP with `--insecure`; neither is an error that says what to give.
    #[cfg(feature = "bus")]
    pub fn security(
        &self,
        who: crate::tls::Identity,
    ) -> Result<crate::LinkSecurity, crate::keys::KeyError> {
        match (&self.keys, self.insecure) {
            (_, true) => Ok(crate::LinkSecurity::Insecure),
            (Some(dir), false) => {
                crate::tls::TlsFiles::find(dir, who).map(crate::LinkSecurity::Tls)
            }
            (None, false) => Err(crate::keys::KeyError::NoKeys),
        }
    }
}

/// The session's mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ModeArg {
    /// Listens and connects.
    Peer,
    /// Connects to a router only.
    Client,
}

/// The agents' clock over Zenoh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ClockArg {
    /// Step k runs when every live agent's step-k broadcast arrived, or a deadline passed.
    Lockstep,
    /// Step k runs at wall-clock time start + k Ts with whatever has arrived.
    Realtime,
}

#[cfg(feature = "bus")]
impl From<ModeArg> for crate::Mode {
    fn from(m: ModeArg) -> Self {
        match m {
            ModeArg::Peer => Self::Peer,
            ModeArg::Client => Self::Client,
        }
    }
}

#[cfg(feature = "bus")]
impl From<ClockArg> for crate::agent::Clock {
    fn from(c: ClockArg) -> Self {
        match c {
            ClockArg::Lockstep => Self::Lockstep,
            ClockArg::Realtime => Self::RealTime,
        }
    }
}

/// `--start-ns`: the common start as a time (`None`: when the process is ready).
pub fn start_time(ns: Option<u64>) -> Option<std::time::SystemTime> {
    ns.map(|ns| std::time::SystemTime::UNIX_EPOCH + std::time::Duration::from_nanos(ns))
}

/// A command-line error in one line: clap's message and what it lists, before its usage.
pub fn one_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let lines: Vec<&str> = (text.lines())
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage"))
        .filter(|l| !l.is_empty() && !l.starts_with("For more information"))
        .collect();
    lines.join(" ")
}

/// The command line of binary `bin` parsed, or the exit code to leave with: 0 after `--help`
/// or `--version`, 2 after a one-line error naming what is wrong.
pub fn parse_or_exit<T: clap::Parser>(bin: &str) -> Result<T, std::process::ExitCode> {
    T::try_parse().map_err(|e| {
        if e.use_stderr() {
            eprintln!("{bin}: {}; see {bin} --help", one_line(&e));
            std::process::ExitCode::from(2)
        } else {
            let _ = e.print();
            std::process::ExitCode::SUCCESS
        }
    })
}

/// A fleet id, hexadecimal.
fn parse_hex(s: &str) -> Result<u64, String> {
    u64::from_str_radix(s, 16).map_err(|_| format!("{s:?} is not a hexadecimal fleet id"))
}

impl AgentArgs {
    /// The command line that parses back to these options (the launcher starts each agent
    /// process with it): every option written, numbers that read back to the same.
    pub fn to_args(&self) -> Vec<std::ffi::OsString> {
        let mut out: Vec<std::ffi::OsString> = vec![self.file.clone().into_os_string()];
        let mut opt = |k: &str, v: String| {
            out.push(k.into());
            out.push(v.into());
        };
        opt("--id", self.id.to_string());
        opt("--fleet", format!("{:x}", self.fleet));
        if let Some(p) = &self.plan {
            opt("--plan", p.display().to_string());
        }
        opt("--out", self.out.display().to_string());
        opt("--clock", clock_name(self.clock).into());
        opt("--deadline-ms", self.deadline_ms.to_string());
        opt("--max-stale", self.max_stale.to_string());
        opt("--join-ms", self.join_ms.to_string());
        if let Some(ns) = self.start_ns {
            opt("--start-ns", ns.to_string());
        }
        if let Some(t) = self.halt_at {
            opt("--halt-at", format!("{t:?}"));
        }
        opt(
            "--io",
            match self.io {
                IoArg::Sim => "sim",
                IoArg::Ros2 => "ros2",
            }
            .into(),
        );
        if let Some(ms) = self.pose_timeout_ms {
            opt("--pose-timeout-ms", ms.to_string());
        }
        out.extend(self.link.to_args().into_iter().map(Into::into));
        out.extend(self.ros.to_args().into_iter().map(Into::into));
        out.extend(self.session.to_args().into_iter().map(Into::into));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[test]
    fn the_options_parse_back_from_their_command_line() {
        let mut a =
            AgentArgs::try_parse_from(["gvdeploy-agent", "s.toml", "--id", "3", "--fleet", "5eed"])
                .unwrap();
        assert_eq!(
            (a.id, a.fleet, a.session.mode, a.clock),
            (3, 0x5eed, ModeArg::Peer, ClockArg::Lockstep)
        );
        a.session.listen = vec!["quic/127.0.0.1:7447".into()];
        a.session.connect = vec!["quic/127.0.0.1:7448".into(), "quic/127.0.0.1:7449".into()];
        a.session.mode = ModeArg::Client;
        a.clock = ClockArg::Realtime;
        a.start_ns = Some(1_700_000_000_000_000_000);
        a.halt_at = Some(0.1 + 0.2);
        a.link.loss = 0.1;
        a.link.jitter_ms = 50;
        a.io = IoArg::Ros2;
        a.pose_timeout_ms = Some(250);
        a.session.keys = Some("run/keys".into());
        a.plan = Some("run/plan.json".into());
        a.ros.ros_domain = 7;
        a.ros.ros_namespace = "/fleet/a".into();
        let argv: Vec<std::ffi::OsString> = std::iter::once("gvdeploy-agent".into())
            .chain(a.to_args())
            .collect();
        assert_eq!(AgentArgs::try_parse_from(argv).unwrap(), a);
    }

    #[test]
    fn vehicle_options_parse_back_and_namespaces_are_checked() {
        let mut v =
            VehicleArgs::try_parse_from(["gvdeploy-vehicle", "s.toml", "--id", "2"]).unwrap();
        assert_eq!(
            (v.ros.ros_domain, v.ros.ros_namespace.as_str()),
            (0, "/gvdeploy")
        );
        v.session.connect = vec!["tcp/127.0.0.1:7447".into()];
        v.session.insecure = true;
        v.clock = ClockArg::Realtime;
        v.silent_at = Some(2.5);
        v.plan = Some("run/plan.json".into());
        v.ros.ros_namespace = "/".into();
        let argv: Vec<std::ffi::OsString> = std::iter::once("gvdeploy-vehicle".into())
            .chain(v.to_args())
            .collect();
        assert_eq!(VehicleArgs::try_parse_from(argv).unwrap(), v);
        for bad in ["gvdeploy", "/a//b", "/1a", "/a-b", "/a/"] {
            assert!(parse_namespace(bad).is_err(), "{bad}");
        }
    }
}
