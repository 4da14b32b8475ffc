//! The options of one agent or vehicle process (`gvdeploy-agent`, `gvdeploy-vehicle`): one
//! typed document, with its defaults and its rules defined once. A process started by hand reads
//! it from its command line (clap); the launcher writes it as JSON and starts each process with
//! `--options FILE` (`command_line::options_or_exit`, feature `clap`), so options cross the process boundary once, typed.

pub use crate::link_args::{LinkArgs, OptionError};
use crate::namespace::parse_namespace;
use std::path::{Path, PathBuf};

/// `--out`'s default.
const DEFAULT_OUT: &str = ".";
/// `--deadline-ms`'s default.
const DEFAULT_DEADLINE_MS: u64 = 500;
/// `--max-stale`'s default.
const DEFAULT_MAX_STALE: u64 = 2;
/// `--join-ms`'s default.
const DEFAULT_JOIN_MS: u64 = 30_000;
/// `--ros-namespace`'s default.
const DEFAULT_NAMESPACE: &str = "/gvdeploy";
/// The largest ROS 2 domain id.
const MAX_DOMAIN: u32 = 232;

#[cfg(feature = "clap")]
/// How `--help` tells of the document form.
const AS_A_DOCUMENT: &str = "The options can also come as one JSON document, alone: --options FILE (what `gvdeploy run --transport zenoh` writes as agents/<process>.options.json).";

/// One gvdeploy agent in a process of its own, over Zenoh (docs/protocol.md).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Parser))]
#[serde(deny_unknown_fields)]
#[cfg_attr(feature = "clap", command(name = "gvdeploy-agent", version, after_help = AS_A_DOCUMENT))]
pub struct AgentArgs {
    /// The scenario, the agent, the plan, the session, where the record goes.
    #[cfg_attr(feature = "clap", command(flatten))]
    pub process: ProcessArgs,
    /// The fleet's id, hexadecimal: every agent of a run uses the same.
    #[cfg_attr(feature = "clap", arg(long, value_parser = parse_hex))]
    pub fleet: u64,
    /// lockstep (a simulation) or realtime (a wall-clock period Ts).
    #[cfg_attr(feature = "clap", arg(long, value_enum, default_value = "lockstep"))]
    pub clock: ClockArg,
    /// Lockstep: how long a step waits for missing broadcasts (ms).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = DEFAULT_DEADLINE_MS))]
    pub deadline_ms: u64,
    /// Lockstep: past the deadline, how many steps stale a live agent may be before the step
    /// waits for it (a late agent, not a lost message).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = DEFAULT_MAX_STALE))]
    pub max_stale: u64,
    /// How long the agent waits for every agent to join before step 0 (ms).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = DEFAULT_JOIN_MS))]
    pub join_ms: u64,
    /// Real time: step 0's wall-clock time (ns since the Unix epoch); default: in one second.
    #[cfg_attr(feature = "clap", arg(long))]
    pub start_ns: Option<u64>,
    /// The injected link faults and the dead-agent rule (as `gvdeploy run --transport zenoh`).
    #[cfg_attr(feature = "clap", command(flatten))]
    pub link: LinkArgs,
    /// Fault injection: once the step at this time (s) is logged, stop and wait to be killed.
    #[cfg_attr(feature = "clap", arg(long))]
    pub halt_at: Option<f64>,
    /// Where the vehicle is: sim (simulated in this process), ros2 (poses in and commands out
    /// over ROS 2 topics, rmw_zenoh's conventions) or px4 (a PX4 autopilot over its Zenoh
    /// module, offboard velocity control).
    #[cfg_attr(feature = "clap", arg(long, value_enum, default_value = "sim"))]
    pub io: IoArg,
    /// ROS 2: domain and namespace.
    #[cfg_attr(feature = "clap", command(flatten))]
    pub ros: RosArgs,
    /// PX4: the vehicle's namespace and local origin.
    #[cfg_attr(feature = "clap", command(flatten))]
    pub px4: crate::px4_options::Px4Args,
    /// ROS 2: a pose older than this counts as missing and the agent brakes to hold (ms;
    /// default one period Ts).
    #[cfg_attr(feature = "clap", arg(long))]
    pub pose_timeout_ms: Option<u64>,
}

/// Where an agent's vehicle is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum IoArg {
    /// The scenario's plant, simulated in the agent's process.
    Sim,
    /// Over ROS 2: subscribes agent_N/pose, publishes agent_N/cmd_vel.
    Ros2,
    /// A PX4 autopilot over its Zenoh module: vehicle_local_position in, offboard velocity
    /// setpoints out (docs/protocol.md, "PX4").
    Px4,
}

/// Where the agents and vehicles sit in the ROS 2 graph.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(deny_unknown_fields)]
pub struct RosArgs {
    /// ROS 2 domain id (ROS_DOMAIN_ID), 0 to 232.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0, value_parser = clap::value_parser!(u32).range(0..=MAX_DOMAIN as i64)))]
    pub ros_domain: u32,
    /// ROS 2 namespace of the nodes and topics: absolute, letters, digits, _ and /.
    #[cfg_attr(feature = "clap", arg(long, default_value = DEFAULT_NAMESPACE, value_parser = parse_namespace))]
    pub ros_namespace: String,
}

impl Default for RosArgs {
    fn default() -> Self {
        Self {
            ros_domain: 0,
            ros_namespace: DEFAULT_NAMESPACE.into(),
        }
    }
}

impl RosArgs {
    /// The rules clap checks, for options that come as a document.
    fn validate(&self) -> Result<(), OptionError> {
        if self.ros_domain > MAX_DOMAIN {
            return Err(OptionError::RosDomain(self.ros_domain));
        }
        parse_namespace(&self.ros_namespace)
            .map(|_| ())
            .map_err(OptionError::Value)
    }
}

/// One vehicle of a scenario in a process of its own, over ROS 2 (docs/protocol.md, "ROS 2"):
/// the scenario's plant and sensor (faults included) for agent N, subscribing agent_N/cmd_vel
/// and publishing agent_N/pose (measured) and agent_N/true_pose (real).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Parser))]
#[serde(deny_unknown_fields)]
#[cfg_attr(feature = "clap", command(name = "gvdeploy-vehicle", version, after_help = AS_A_DOCUMENT))]
pub struct VehicleArgs {
    /// The scenario, the agent, the plan, the session, where the record goes.
    #[cfg_attr(feature = "clap", command(flatten))]
    pub process: ProcessArgs,
    /// lockstep (poses stamped k Ts, one per command) or realtime (a pose every period).
    #[cfg_attr(feature = "clap", arg(long, value_enum, default_value = "lockstep"))]
    pub clock: ClockArg,
    /// Real time: step 0's wall-clock time (ns since the Unix epoch); default: in one second.
    #[cfg_attr(feature = "clap", arg(long))]
    pub start_ns: Option<u64>,
    /// Lockstep: how long the vehicle waits for a command before it stops (ms).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = DEFAULT_JOIN_MS))]
    pub join_ms: u64,
    /// ros2 (the vehicle's topics of `gvdeploy agent --io ros2`) or px4 (a stand-in for a PX4
    /// autopilot: its topics, offboard rules and a velocity loop).
    #[cfg_attr(feature = "clap", arg(long, value_enum, default_value = "ros2"))]
    pub io: IoArg,
    /// ROS 2: domain and namespace.
    #[cfg_attr(feature = "clap", command(flatten))]
    pub ros: RosArgs,
    /// PX4: the vehicle's namespace and local origin.
    #[cfg_attr(feature = "clap", command(flatten))]
    pub px4: crate::px4_options::Px4Args,
    /// Fault injection: from this time (s) on the vehicle publishes no pose (a silent sensor
    /// link): it still flies the commands it gets, with which its agent brakes to hold.
    #[cfg_attr(feature = "clap", arg(long))]
    pub silent_at: Option<f64>,
    /// PX4 stand-in, fault injection: from this time (s) on the vehicle leaves offboard and
    /// holds position, as when its pilot takes over (its agent holds too, and says so).
    #[cfg_attr(feature = "clap", arg(long))]
    pub hold_at: Option<f64>,
}

impl VehicleArgs {
    /// Vehicle `id`'s options (from 1) for `file`, every other option its default.
    pub fn new(file: PathBuf, id: u64) -> Self {
        Self {
            process: ProcessArgs::new(file, id),
            clock: ClockArg::Lockstep,
            start_ns: None,
            join_ms: DEFAULT_JOIN_MS,
            io: IoArg::Ros2,
            ros: RosArgs::default(),
            px4: Default::default(),
            silent_at: None,
            hold_at: None,
        }
    }

    /// The rules clap checks, for options that come as a document.
    pub fn validate(&self) -> Result<(), OptionError> {
        self.process.validate()?;
        self.px4.validate()?;
        if self.io == IoArg::Sim {
            return Err(OptionError::Value(
                "--io sim: a vehicle process is ros2 or px4".into(),
            ));
        }
        if let Some(t) = self.silent_at.filter(|t| !(t.is_finite() && *t >= 0.0)) {
            return Err(OptionError::SilentAt(t));
        }
        match self.hold_at {
            Some(t) if !(t.is_finite() && t >= 0.0) => {
                return Err(OptionError::Value(format!(
                    "--hold-at must be a time >= 0 (s), got {t}"
                )))
            }
            Some(_) if self.io != IoArg::Px4 => {
                return Err(OptionError::Value("--hold-at needs --io px4".into()))
            }
            _ => {}
        }
        self.ros.validate()
    }
}

/// What every process of a fleet is given: the scenario, its agent, the plan, its session and
/// where its record goes.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(deny_unknown_fields)]
pub struct ProcessArgs {
    /// The scenario file (TOML).
    pub file: PathBuf,
    /// The agent (from 1): this process's, or its vehicle's.
    #[cfg_attr(feature = "clap", arg(long, value_parser = clap::value_parser!(u64).range(1..)))]
    pub id: u64,
    /// The fleet's plan (`gvdeploy validate FILE --write-plan PLAN`; the launcher hands its
    /// own): flown as handed, nothing designed again, refused if it is another scenario's.
    /// Default: this process plans the fleet.
    #[cfg_attr(feature = "clap", arg(long, value_name = "PLAN"))]
    pub plan: Option<PathBuf>,
    /// The session: endpoints, mode, credentials.
    #[cfg_attr(feature = "clap", command(flatten))]
    pub session: SessionArgs,
    /// Where the process's record goes (agent-N.jsonl, vehicle-N.jsonl).
    #[cfg_attr(feature = "clap", arg(long, default_value = DEFAULT_OUT))]
    pub out: PathBuf,
}

impl ProcessArgs {
    /// Agent `id`'s process (from 1) for `file`, every other option its default.
    pub fn new(file: PathBuf, id: u64) -> Self {
        Self {
            file,
            id,
            plan: None,
            session: SessionArgs::default(),
            out: DEFAULT_OUT.into(),
        }
    }

    /// The rule clap checks, for options that come as a document.
    fn validate(&self) -> Result<(), OptionError> {
        match self.id {
            0 => Err(OptionError::IdZero),
            _ => Ok(()),
        }
    }
}

/// A process's Zenoh session: where it listens and connects, and with which credentials.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
#[serde(deny_unknown_fields)]
pub struct SessionArgs {
    /// Endpoints to listen on (quic/ADDRESS:PORT; tcp/ with --insecure); none by default.
    #[cfg_attr(feature = "clap", arg(long))]
    pub listen: Vec<String>,
    /// Endpoints to connect to (a router, another agent, the agent's process).
    #[cfg_attr(feature = "clap", arg(long))]
    pub connect: Vec<String>,
    /// Session mode: peer (listens and connects) or client (connects to a router only).
    #[cfg_attr(feature = "clap", arg(long, value_enum, default_value = "peer"))]
    pub mode: ModeArg,
    /// The fleet's keys (gvdeploy fleet-keys): links are mutual TLS with this process's
    /// certificate from DIR, and an agent signs every broadcast with agent-N.key and hears only
    /// broadcasts signed by their sender (fleet.pub).
    #[cfg_attr(feature = "clap", arg(long, value_name = "DIR"))]
    pub keys: Option<PathBuf>,
    /// Plain TCP links that anyone who reaches them may join: only on a network you trust
    /// (with --keys, broadcasts are still signed and checked).
    #[cfg_attr(feature = "clap", arg(long))]
    pub insecure: bool,
}

/// The session's mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum ModeArg {
    /// Listens and connects.
    #[default]
    Peer,
    /// Connects to a router only.
    Client,
}

/// The agents' clock over Zenoh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum ClockArg {
    /// Step k runs when every live agent's step-k broadcast arrived, or a deadline passed.
    Lockstep,
    /// Step k runs at wall-clock time start + k Ts with whatever has arrived.
    Realtime,
}

/// `--start-ns`: the common start as a time (`None`: when the process is ready).
pub fn start_time(ns: Option<u64>) -> Option<std::time::SystemTime> {
    ns.map(|ns| std::time::SystemTime::UNIX_EPOCH + std::time::Duration::from_nanos(ns))
}

#[cfg(feature = "clap")]
/// A fleet id, hexadecimal.
fn parse_hex(s: &str) -> Result<u64, String> {
    u64::from_str_radix(s, 16).map_err(|_| format!("{s:?} is not a hexadecimal fleet id"))
}

impl AgentArgs {
    /// Agent `id`'s options (from 1) for `file` in fleet `fleet`, every other option its
    /// default.
    pub fn new(file: PathBuf, id: u64, fleet: u64) -> Self {
        Self {
            process: ProcessArgs::new(file, id),
            fleet,
            clock: ClockArg::Lockstep,
            deadline_ms: DEFAULT_DEADLINE_MS,
            max_stale: DEFAULT_MAX_STALE,
            join_ms: DEFAULT_JOIN_MS,
            start_ns: None,
            link: LinkArgs::default(),
            halt_at: None,
            io: IoArg::Sim,
            ros: RosArgs::default(),
            px4: Default::default(),
            pose_timeout_ms: None,
        }
    }

    /// The rules clap checks and those between options, for the command line and the
    /// document alike: the first broken as one line.
    pub fn validate(&self) -> Result<(), OptionError> {
        self.process.validate()?;
        self.link.validate()?;
        self.ros.validate()?;
        self.px4.validate()?;
        match (self.io, self.pose_timeout_ms) {
            (IoArg::Sim, Some(_)) => Err(OptionError::PoseTimeoutWithoutRos2),
            (_, Some(0)) => Err(OptionError::PoseTimeoutZero),
            _ => Ok(()),
        }
    }
}

/// Writes `options` as the JSON document a process reads with `--options FILE`.
pub fn write_options<T: serde::Serialize>(options: &T, path: &Path) -> std::io::Result<()> {
    let text = serde_json::to_string_pretty(options).map_err(std::io::Error::other)?;
    std::fs::write(path, text + "\n")
}

#[cfg(all(test, feature = "clap"))]
mod tests {
    use super::*;
    use clap::Parser;

    fn through_json<T: serde::Serialize + serde::de::DeserializeOwned>(v: &T) -> T {
        serde_json::from_str(&serde_json::to_string(v).unwrap()).unwrap()
    }

    #[test]
    fn the_defaults_are_the_command_lines_and_the_document_reads_back() {
        let parsed =
            AgentArgs::try_parse_from(["gvdeploy-agent", "s.toml", "--id", "3", "--fleet", "5eed"])
                .unwrap();
        let mut a = AgentArgs::new("s.toml".into(), 3, 0x5eed);
        assert_eq!(parsed, a);
        a.process.session.listen = vec!["quic/127.0.0.1:7447".into()];
        a.process.session.connect =
            vec!["quic/127.0.0.1:7448".into(), "quic/127.0.0.1:7449".into()];
        a.process.session.mode = ModeArg::Client;
        a.clock = ClockArg::Realtime;
        a.start_ns = Some(1_700_000_000_000_000_000);
        a.halt_at = Some(0.1 + 0.2);
        a.link.loss = 0.1;
        a.link.jitter_ms = 50;
        a.link.leash = Some(crate::window::LeashArg::Max(0.1 + 0.7));
        a.link.mute = Some((2, 0.1 + 0.2, 1.5));
        a.io = IoArg::Ros2;
        a.pose_timeout_ms = Some(250);
        a.process.session.keys = Some("run/keys".into());
        a.process.plan = Some("run/plan.json".into());
        a.ros.ros_domain = 7;
        a.ros.ros_namespace = "/fleet/a".into();
        assert_eq!(through_json(&a), a);
        assert!(a.validate().is_ok());
    }

    #[test]
    fn a_document_breaking_a_rule_is_refused_as_the_command_line_would_be() {
        let a = AgentArgs::new("s.toml".into(), 1, 1);
        let broken = |f: &dyn Fn(&mut AgentArgs)| {
            let mut b = a.clone();
            f(&mut b);
            b.validate().unwrap_err().to_string()
        };
        assert!(broken(&|b| b.process.id = 0).contains("count from 1"));
        assert!(broken(&|b| b.link.ack_steps = Some(0)).contains("allowed 1 to 100"));
        assert!(broken(&|b| b.link.burst_steps = 1001).contains("allowed 0 to 1000"));
        assert!(broken(&|b| b.link.loss = 1.0).contains("[0, 1)"));
        assert!(broken(&|b| b.link.mute = Some((0, 1.0, 1.0))).contains("AGENT@TIME"));
        assert!(broken(&|b| b.ros.ros_domain = 233).contains("allowed 0 to 232"));
        assert!(broken(&|b| b.ros.ros_namespace = "x".into()).contains("not a ROS namespace"));
        assert!(broken(&|b| b.pose_timeout_ms = Some(9)).contains("needs --io ros2"));
        let leash = r#""leash":"-1""#;
        let text = serde_json::to_string(&a.link)
            .unwrap()
            .replace(r#""leash":null"#, leash);
        assert!(serde_json::from_str::<LinkArgs>(&text).is_err());
        let unknown = serde_json::to_string(&a)
            .unwrap()
            .replacen('{', r#"{"speed":1,"#, 1);
        assert!(serde_json::from_str::<AgentArgs>(&unknown).is_err());
    }

    #[test]
    fn vehicle_options_read_back_and_namespaces_are_checked() {
        let parsed =
            VehicleArgs::try_parse_from(["gvdeploy-vehicle", "s.toml", "--id", "2"]).unwrap();
        let mut v = VehicleArgs::new("s.toml".into(), 2);
        assert_eq!(parsed, v);
        assert_eq!(
            (v.ros.ros_domain, v.ros.ros_namespace.as_str()),
            (0, "/gvdeploy")
        );
        v.process.session.connect = vec!["tcp/127.0.0.1:7447".into()];
        v.process.session.insecure = true;
        v.clock = ClockArg::Realtime;
        v.silent_at = Some(2.5);
        v.process.plan = Some("run/plan.json".into());
        v.ros.ros_namespace = "/".into();
        assert_eq!(through_json(&v), v);
        for bad in ["gvdeploy", "/a//b", "/1a", "/a-b", "/a/"] {
            assert!(parse_namespace(bad).is_err(), "{bad}");
        }
    }
}
