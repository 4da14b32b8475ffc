//! `gvdeploy run --transport zenoh`: one `gvdeploy-agent` process per agent and a
//! `gvdeploy-router` process, on loopback unless told otherwise; faults injected on request
//! (loss, delay, jitter in the agents' transport; SIGKILL and SIGSTOP/SIGCONT of agent
//! processes by this launcher at given simulated times); the agents' records merged into the
//! outputs of an in-process run ([`crate::merge`]).
//!
//! The command line does not link Zenoh: the two binaries come from the `gvdeploy-zenoh`
//! crate, found beside this executable (or in `GVDEPLOY_BIN_DIR`), so the default build stays
//! as light as before.

use crate::fleet_error::{FleetError, Result};
#[cfg(feature = "clap")]
use crate::link_args::parse_at;
use crate::merge::Merged;
use crate::options::{AgentArgs, IoArg, ModeArg, ProcessArgs, SessionArgs};
pub use crate::options::{ClockArg, LinkArgs};
use gvdeploy::sim::FleetPlan;
use gvdeploy_scenario::summary::TransportOut;
use gvdeploy_scenario::ScenarioFile;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime};

mod in_process;
mod process;
mod router;
mod vehicles;

use process::{signal, Process, Tail};

/// How a run's agents talk.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
pub enum TransportKind {
    /// Every agent in this process (the default).
    Local,
    /// One process per agent over Zenoh, with a router process.
    Zenoh,
    /// As `zenoh`, and one process per vehicle (`gvdeploy-vehicle`): each agent gets its pose
    /// and sends its command over ROS 2 topics (rmw_zenoh's conventions), as on hardware.
    Ros2,
    /// As `ros2`, each vehicle a PX4 stand-in (`gvdeploy-vehicle --io px4`): each agent flies it
    /// as it would fly a PX4, over its Zenoh module's topics, in offboard velocity control.
    Px4,
}

/// The transport options of `gvdeploy run`.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct TransportArgs {
    /// local: one process; zenoh: one process per agent over Zenoh; ros2 (px4): as zenoh, with one
    /// process per vehicle over ROS 2 topics (px4: each a PX4 stand-in over its Zenoh topics;
    /// docs/protocol.md).
    #[cfg_attr(feature = "clap", arg(long, value_enum, default_value = "local"))]
    pub transport: TransportKind,
    /// lockstep (a simulation) or realtime (a wall-clock period Ts; in process: a broadcast
    /// delayed past a period is heard late).
    #[cfg_attr(feature = "clap", arg(long, value_enum, default_value = "lockstep"))]
    pub clock: ClockArg,
    /// Zenoh: the router's listen endpoint (default: loopback, a free port; quic/ADDRESS:PORT,
    /// or tcp/ with --insecure).
    #[cfg_attr(feature = "clap", arg(long, value_name = "ENDPOINT"))]
    pub router: Option<String>,
    /// Zenoh: plain TCP links, unsigned broadcasts, no access control (default: mutual TLS,
    /// per-member access control on the router and signed broadcasts, with keys made for this
    /// run). Only on a network you trust.
    #[cfg_attr(feature = "clap", arg(long))]
    pub insecure: bool,
    /// Zenoh: no access control on the router (mutual TLS and signed broadcasts only): to
    /// check that the signatures alone refuse a member speaking for another.
    #[cfg_attr(feature = "clap", arg(long))]
    pub no_acl: bool,
    /// The injected link faults and the dead-agent rule.
    #[cfg_attr(feature = "clap", command(flatten))]
    pub link: LinkArgs,
    /// Zenoh, lockstep: how long a step waits for missing broadcasts (ms; default 500 + twice
    /// the delay and jitter).
    #[cfg_attr(feature = "clap", arg(long))]
    pub deadline_ms: Option<u64>,
    /// Zenoh: SIGKILL agent N's process once it has logged time T (s); repeatable.
    #[cfg_attr(feature = "clap", arg(long, value_name = "N@T", value_parser = parse_at))]
    pub kill: Vec<(usize, f64, f64)>,
    /// Zenoh: SIGSTOP agent N's process once it has logged time T (s), SIGCONT D seconds of wall
    /// time later; repeatable.
    #[cfg_attr(feature = "clap", arg(long, value_name = "N@T+D", value_parser = parse_at))]
    pub pause: Vec<(usize, f64, f64)>,
}

/// `N@T` or `N@T+D`.
impl TransportArgs {
    /// The vehicles' processes' protocol, if they have processes (`ros2`, `px4`).
    fn vehicles(&self) -> Option<IoArg> {
        match self.transport {
            TransportKind::Ros2 => Some(IoArg::Ros2),
            TransportKind::Px4 => Some(IoArg::Px4),
            _ => None,
        }
    }

    /// Whether the run goes over Zenoh (agents and, with `ros2` and `px4`, vehicles in
    /// processes).
    pub fn distributed(&self) -> bool {
        self.transport != TransportKind::Local
    }

    /// Refuses process options without `--transport zenoh`, and values out of range. The link
    /// faults, the window and the clock are the protocol's, which runs in process too
    /// ([`in_process_faults`](Self::in_process_faults)).
    pub fn check(&self) -> Result<()> {
        let zenoh_only = self.deadline_ms.is_some()
            || self.router.is_some()
            || self.insecure
            || self.no_acl
            || !self.kill.is_empty()
            || !self.pause.is_empty();
        if zenoh_only && !self.distributed() {
            let what = "--router, --insecure, --no-acl, --deadline-ms, --kill and --pause need --transport zenoh, ros2 or px4 (--loss, --delay-ms, --jitter-ms, --fault-seed, --burst-steps, --mute, --ack-steps, --leash and --clock also run in process)";
            return Err(FleetError::Refused(what.into()));
        }
        if let Some(r) = &self.router {
            let scheme = if self.insecure { "tcp/" } else { "quic/" };
            if !r.starts_with(scheme) || !r.contains(':') {
                return Err(FleetError::Refused(format!(
                    "--router {r}: allowed {scheme}<address>:<port>{}",
                    if self.insecure {
                        " (with --insecure)"
                    } else {
                        " (links are mutual TLS over QUIC; plain tcp/ only with --insecure)"
                    }
                )));
            }
        }
        if !(0.0..1.0).contains(&self.link.loss) {
            return Err(FleetError::Refused(format!(
                "--loss must be a probability in [0, 1), got {}",
                self.link.loss
            )));
        }
        Ok(())
    }

    fn deadline_ms(&self) -> u64 {
        (self.deadline_ms).unwrap_or(500 + 2 * (self.link.delay_ms + self.link.jitter_ms))
    }

    /// The transport's name for the clock.
    fn clock_name(&self) -> &'static str {
        match self.clock {
            ClockArg::Lockstep => "lockstep",
            ClockArg::Realtime => "realtime",
        }
    }

    /// What secures the run's links and broadcasts.
    fn security_name(&self) -> &'static str {
        match (self.insecure, self.no_acl) {
            (true, _) => "insecure",
            (false, true) => "mutual-tls+signed",
            (false, false) => "mutual-tls+acl+signed",
        }
    }

    /// The options every process's session gets: a client of the router at `endpoint`, with
    /// the run's keys in `keys` (none with `--insecure`).
    fn session(&self, endpoint: &str, keys: &Path) -> SessionArgs {
        SessionArgs {
            listen: Vec::new(),
            connect: vec![endpoint.to_string()],
            mode: ModeArg::Client,
            keys: (!self.insecure).then(|| keys.to_path_buf()),
            insecure: self.insecure,
        }
    }

    /// What the user should know before the fleet starts ([`crate::window::loss_warnings`]).
    pub fn warnings(&self, plan: &FleetPlan) -> Vec<String> {
        if self.leash(plan).is_some() {
            // the leash bounds a silent neighbour and brings its own change limit
            return Vec::new();
        }
        crate::window::loss_warnings(self.link.ack_steps, plan)
    }

    /// `summary.json`'s transport section as configured (the merge adds what was measured).
    pub(crate) fn configured(&self, plan: &FleetPlan) -> TransportOut {
        TransportOut {
            kind: match self.transport {
                TransportKind::Ros2 => "ros2",
                TransportKind::Px4 => "px4",
                _ => "zenoh",
            }
            .into(),
            clock: self.clock_name().into(),
            processes: 0,
            loss: self.link.loss,
            delay_ms: self.link.delay_ms,
            jitter_ms: self.link.jitter_ms,
            fault_seed: self.link.fault_seed,
            lost_agents: Vec::new(),
            stale_broadcasts: 0,
            held_broadcasts: 0,
            kept_cells: 0,
            braked_steps: 0,
            ack_steps: Some(crate::window::ack_window(self.link.ack_steps, plan)),
            leash_m: self.leash(plan).map(|l| l.max),
            steps_per_second: 0.0,
            step_ms_median: 0.0,
            step_ms_p99: 0.0,
            poses_missing: self.vehicles().is_some().then_some(0),
            rejected: (!self.insecure).then(Default::default),
            security: Some(self.security_name().into()),
        }
    }
}

/// A binary of the `gvdeploy-zenoh` crate.
pub fn binary(name: &str) -> Result<PathBuf> {
    let dir = match std::env::var_os("GVDEPLOY_BIN_DIR") {
        Some(d) => PathBuf::from(d),
        None => std::env::current_exe()
            .map_err(FleetError::io("cannot find this executable"))?
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default(),
    };
    let path = dir.join(name);
    if !path.is_file() {
        // the build that puts it beside this gvdeploy: cargo's profile is the folder's name
        let release = dir.file_name().is_some_and(|d| d == "release");
        let profile = if release { " --release" } else { "" };
        return Err(FleetError::Process(format!(
            "{name} (for --transport zenoh, ros2 or px4, gvdeploy agent, router, vehicle and fleet-keys) is not beside gvdeploy (looked for {}); build it there with `cargo build{profile} -p gvdeploy-zenoh --bins` (./scripts/run.sh does for those commands), install both with `cargo install --path crates/gvdeploy-cli && cargo install --path crates/gvdeploy-zenoh`, or set GVDEPLOY_BIN_DIR",
            path.display()
        )));
    }
    Ok(path)
}

/// The time agent `id` (from 1) is killed at, if it is: it halts there and waits for the
/// launcher's SIGKILL, so that it dies exactly after logging that step.
fn halt_at(args: &TransportArgs, id: usize) -> Option<f64> {
    (args.kill.iter())
        .filter(|&&(a, _, _)| a == id)
        .map(|&(_, t, _)| t)
        .reduce(f64::min)
}

/// Runs the fleet over Zenoh and merges the agents' records; `progress` is told the control
/// steps every live agent has logged, as they grow.
pub fn launch(
    args: &TransportArgs,
    file: &ScenarioFile,
    plan: FleetPlan,
    dir: &Path,
    progress: &mut dyn FnMut(u64),
) -> Result<Merged> {
    let sc = &file.scenario;
    let n = sc.agents.len();
    for &(a, _, _) in args.kill.iter().chain(&args.pause) {
        if a > n {
            let what = format!("--kill/--pause agent {a}: allowed 1 to {n}");
            return Err(FleetError::Refused(what));
        }
    }
    let agent_bin = binary("gvdeploy-agent")?;
    std::fs::create_dir_all(dir)
        .map_err(FleetError::io(format!("cannot create {}", dir.display())))?;
    // every agent reads the scenario as resolved here (file, overrides, defaults): one parse
    // of the user's file and flags, not one per process
    let scenario_path = dir.join("scenario.toml");
    let text = gvdeploy_scenario::to_toml(file).map_err(|error| FleetError::Scenario {
        context: "the scenario has no TOML form for the agent processes (a seed beyond 2^63?); run it in process: ".into(),
        error: Box::new(error),
    })?;
    std::fs::write(&scenario_path, text).map_err(FleetError::io(format!(
        "cannot write {}",
        scenario_path.display()
    )))?;
    // and fly the plan made here: the fleet is planned once, not once per process
    let plan_path = dir.join("plan.json");
    let plan_text = gvdeploy_scenario::plan_file::plan_json(file, &plan).map_err(|error| {
        FleetError::Scenario {
            context: "the plan has no file form for the agent processes: ".into(),
            error: Box::new(error),
        }
    })?;
    std::fs::write(&plan_path, plan_text).map_err(FleetError::io(format!(
        "cannot write {}",
        plan_path.display()
    )))?;
    let now = SystemTime::now()
        .duration_since(SystemTime::UNIX_EPOCH)
        .unwrap_or_default();
    let fleet = (now.as_nanos() as u64) ^ (u64::from(std::process::id()) << 40);
    // the fleet's credentials for this run only: certificates for mutual TLS, the router's
    // access control, every broadcast signed and checked
    let keys = dir.join("keys");
    if !args.insecure {
        router::make_keys(&keys, n, fleet)?;
    }
    let (mut router, endpoint) = router::start_router(args, dir, &keys)?;
    // real time: step 0 once every process is up (a PX4 agent engages its vehicle first: its
    // heartbeat for a second, then offboard and arming)
    let lead = match args.transport {
        TransportKind::Px4 => Duration::from_secs(4),
        _ => Duration::from_secs(2),
    };
    let start_ns = (now + lead).as_nanos() as u64;
    let io = args.vehicles();
    // what every process is given but its agent: the scenario, the plan, the session, the folder
    let every = ProcessArgs {
        plan: Some(plan_path),
        session: args.session(&endpoint, &keys),
        out: dir.to_path_buf(),
        ..ProcessArgs::new(scenario_path.clone(), 0)
    };
    let mut vehicles = Vec::new();
    if let Some(io) = io {
        vehicles = vehicles::start(n, &every, (args.clock, io), start_ns)?;
    }
    let mut agents = Vec::with_capacity(n);
    for id in 1..=n {
        let agent = AgentArgs {
            process: ProcessArgs {
                id: id as u64,
                ..every.clone()
            },
            clock: args.clock,
            deadline_ms: args.deadline_ms(),
            start_ns: Some(start_ns),
            link: args.link.clone(),
            halt_at: halt_at(args, id),
            io: io.unwrap_or(IoArg::Sim),
            ..AgentArgs::new(scenario_path.clone(), id as u64, fleet)
        };
        agents.push(Process::start(
            &agent_bin,
            &format!("agent-{id}"),
            &agent,
            dir,
        )?);
    }
    let killed = supervise(args, &mut agents, dir, sc, progress)?;
    vehicles::finish(&mut vehicles, &killed, dir)?;
    drop(router.child.stdin.take());
    router.done = router.child.wait().ok();
    let configured = args.configured(&plan);
    let merged = Merged::read(file, plan, dir, killed, configured)?;
    Ok(merged)
}

/// Waits for every agent process, injecting the kills and pauses; returns which agents this
/// launcher killed.
fn supervise(
    args: &TransportArgs,
    agents: &mut [Process],
    dir: &Path,
    sc: &gvdeploy::sim::Scenario,
    told: &mut dyn FnMut(u64),
) -> Result<Vec<bool>> {
    let n = agents.len();
    let ts = sc.controller.ts();
    let total = sc.steps() + 1;
    let mut tails: Vec<Tail> = (0..n).map(|_| Tail::default()).collect();
    let mut killed = vec![false; n];
    let mut paused: Vec<Option<(usize, Instant, f64)>> = vec![None; n];
    let mut pauses_done = vec![false; args.pause.len()];
    let (mut last_progress, mut progress) = (Instant::now(), 0);
    loop {
        for (i, p) in agents.iter_mut().enumerate() {
            if p.done.is_none() {
                p.done = p
                    .child
                    .try_wait()
                    .map_err(FleetError::io("cannot watch an agent"))?;
                tails[i].update(&gvdeploy_scenario::record::agent_record_path(dir, i + 1));
            }
        }
        let logged_t = |i: usize, tails: &[Tail]| tails[i].lines.saturating_sub(1) as f64 * ts;
        for &(a, t, _) in &args.kill {
            let i = a - 1;
            if agents[i].done.is_none() && logged_t(i, &tails) >= t - 1e-9 {
                let _ = agents[i].child.kill();
                agents[i].done = agents[i].child.wait().ok();
                killed[i] = true;
            }
        }
        for (slot, &(a, t, d)) in args.pause.iter().enumerate() {
            let i = a - 1;
            if !pauses_done[slot] && agents[i].done.is_none() && logged_t(i, &tails) >= t - 1e-9 {
                signal(&agents[i].child, "STOP")?;
                paused[i] = Some((slot, Instant::now(), d));
                pauses_done[slot] = true;
            }
        }
        for (i, p) in paused.iter_mut().enumerate() {
            if let Some((_, since, d)) = *p {
                if since.elapsed().as_secs_f64() >= d {
                    signal(&agents[i].child, "CONT")?;
                    *p = None;
                }
            }
        }
        for (i, p) in agents.iter().enumerate() {
            if let Some(status) = p.done.filter(|s| !s.success() && !killed[i]) {
                let log = std::fs::read_to_string(dir.join(format!("agent-{}.log", i + 1)));
                let why = log.unwrap_or_default();
                return Err(FleetError::Process(format!(
                    "agent {}'s process failed ({status}): {}",
                    i + 1,
                    why.lines().last().unwrap_or("no message")
                )));
            }
        }
        let low = (tails.iter().enumerate())
            .filter(|(i, _)| !killed[*i])
            .map(|(_, t)| t.lines)
            .min()
            .unwrap_or(total);
        if low != progress || paused.iter().any(Option::is_some) {
            (progress, last_progress) = (low, Instant::now());
            told(low as u64);
        }
        if agents.iter().all(|p| p.done.is_some()) {
            return Ok(killed);
        }
        if last_progress.elapsed() > Duration::from_secs(120) {
            let what =
                format!("the agents made no progress for 120 s (at step {progress} of {total})");
            return Err(FleetError::Process(what));
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}
