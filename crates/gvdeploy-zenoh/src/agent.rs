//! One agent of a scenario in a process of its own, over the [`BroadcastBus`]: it validates the
//! scenario (deterministic: every process plans the same fleet, so each knows every agent's
//! start, design and tube), builds its agent as the in-process simulation does, and at each
//! control step builds its cell from what it heard, steps, and appends its line to
//! `agent-N.jsonl` (flushed every step). Its plant is the scenario's (point mass or quadrotor),
//! simulated in the process behind the library's `Plant` boundary, where a vehicle's autopilot
//! goes.
//!
//! What it does on each kind of silence (`docs/protocol.md`):
//! - a neighbour's broadcast of step `k` missing (lost, late, or the neighbour paused): its
//!   last broadcast heard, grown (never heard: its start, from the plan);
//! - a neighbour's liveliness token gone (its process died, or finished the run): its broadcast
//!   of step `k` if it was heard, else its last broadcast held after `hold_steps` periods, for
//!   the rest of the run, and no more waiting for it.
//!
//! Both are the library's protocol, [`Hearing`], which the in-process simulation runs too.

use crate::acl::{access_control, RosKeys};
use crate::keys::FleetKeys;
use crate::ros2::io::{AgentEnd, RosPlace};
use crate::{BroadcastBus, LinkFaults, LinkSecurity, Mode, StepView};
pub use error::AgentError;
use gvdeploy::geometry::Vec2;
use gvdeploy::protocol::Message;
use gvdeploy::protocol::{FleetConstants, Hearing};
use gvdeploy::sim::{mean_spacing, AgentRecord};
use gvdeploy_scenario::record::{agent_record_path, AgentLine};
pub use process::ProcessOptions;
use side::Side;
use std::io::Write;
use std::time::{Duration, Instant, SystemTime};

mod error;
mod process;
mod px4_side;
mod side;

/// How the agents keep time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Clock {
    /// Step `k` runs when every live agent's step-`k` broadcast has arrived, or a deadline
    /// passes: a simulation, equal to the in-process run when nothing is lost.
    Lockstep,
    /// Step `k` runs at wall-clock time `start + k Ts` with whatever has arrived.
    RealTime,
}

impl From<gvdeploy_fleet::options::ClockArg> for Clock {
    fn from(c: gvdeploy_fleet::options::ClockArg) -> Self {
        match c {
            gvdeploy_fleet::options::ClockArg::Lockstep => Self::Lockstep,
            gvdeploy_fleet::options::ClockArg::Realtime => Self::RealTime,
        }
    }
}

/// Everything one agent process needs.
#[derive(Debug, Clone)]
pub struct AgentOptions {
    /// The scenario, the agent, the plan, the session, where the record goes.
    pub process: ProcessOptions,
    /// The fleet's id (every agent of a run shares it).
    pub fleet: u64,
    /// The clock.
    pub clock: Clock,
    /// Lockstep: how long a step waits for missing broadcasts.
    pub deadline: Duration,
    /// Lockstep: past the deadline, how many steps stale a live agent may be before the step
    /// waits for it (up to the join time) instead of growing its rectangle further.
    pub max_stale: u64,
    /// How long the agent waits for every agent to join before step 0.
    pub join: Duration,
    /// Real time: the wall-clock time of step 0 (`None`: one second after start-up).
    pub start: Option<SystemTime>,
    /// The faults injected into what this agent hears (its mute aside).
    pub faults: LinkFaults,
    /// `--mute N@T+D` (seconds: made steps with the scenario's period).
    pub mute: Option<(usize, f64, f64)>,
    /// Periods after a dead neighbour's last broadcast until its vehicle holds position.
    pub hold_steps: u64,
    /// The acknowledged-motion rule's window (the fleet's: every agent uses the same; `None`:
    /// the scenario's default, [`ack_window`](gvdeploy_fleet::window::ack_window)).
    pub ack_steps: Option<u64>,
    /// The leash (`--leash`; `None`: the default, on under injected faults or the real-time
    /// clock, [`leash_bounds`](gvdeploy_fleet::window::leash_bounds)).
    pub leash: Option<gvdeploy_fleet::window::LeashArg>,
    /// Fault injection: once the step at this time (s) is logged, the process stops working and
    /// waits to be killed (the launcher's `--kill`, exactly at that step).
    pub halt_at: Option<f64>,
    /// Where the vehicle is: simulated in this process, or on the other end of ROS 2 topics.
    pub io: VehicleIo,
}

/// Where an agent's vehicle is.
#[derive(Debug, Clone, PartialEq)]
pub enum VehicleIo {
    /// The scenario's plant and sensor, simulated in the agent's process.
    Sim,
    /// A vehicle over ROS 2 ([`crate::ros2::io`]): its pose in, the command out.
    Ros2 {
        /// Domain and namespace.
        place: RosPlace,
        /// A pose older than this counts as missing (the agent brakes to hold); `None`: one
        /// period `Ts`.
        pose_timeout: Option<Duration>,
    },
    /// A PX4 autopilot over its Zenoh module (docs/protocol.md, "PX4"): its local position in,
    /// offboard velocity setpoints out.
    Px4 {
        /// The ROS domain id its zenoh module uses.
        domain: u32,
        /// Its namespace (`/px4_N`).
        namespace: String,
        /// The workspace point at its local NED origin.
        origin: Vec2,
        /// A position older than this counts as missing; `None`: one period `Ts`.
        pose_timeout: Option<Duration>,
    },
}

/// Runs agent `opts.process.id` to the end of the scenario.
pub fn run_agent(opts: &AgentOptions) -> Result<(), AgentError> {
    let (file, plan) = opts.process.fleet("gvdeploy-agent")?;
    let sc = file.scenario.clone();
    let n = sc.agents.len();
    let i = opts.process.id;
    let faults = LinkFaults {
        mute: opts
            .mute
            .map(|m| gvdeploy_fleet::link_args::mute_steps(m, sc.controller.ts())),
        ..opts.faults
    };
    let lossy = opts.clock == Clock::RealTime || !faults.none();
    let leash = gvdeploy_fleet::window::leash_bounds(opts.leash, &plan, lossy);
    let leashed = |mut a: gvdeploy::agent::Agent| match leash {
        Some(l) if !a.fly_leash(l) => {
            Err(AgentError::Options(format!("the leash {l:?} is refused")))
        }
        _ => Ok(a),
    };
    let mut agent = leashed(plan.agent(i).map_err(AgentError::Plan)?)?;
    // every agent's start, leash and tube, from the plan: what a never-heard neighbour is
    // taken as
    let mut starts = Vec::with_capacity(n);
    let mut tubes = Vec::with_capacity(n);
    for j in 0..n {
        let a = if j == i {
            None
        } else {
            Some(leashed(plan.agent(j).map_err(AgentError::Plan)?)?)
        };
        let a = a.as_ref().unwrap_or(&agent);
        starts.push(a.heard(0));
        tubes.push(a.tube_half_extent());
    }
    let (plant, sensor) = opts.process.plant(&file, &plan)?;
    let (ts, steps) = (sc.controller.ts(), sc.steps());
    // a peer that listens guards what it hears as a router does; a client trusts its router
    let acl = match (&opts.process.security, opts.process.mode) {
        (LinkSecurity::Tls(_), Mode::Peer) => {
            let ros = match &opts.io {
                VehicleIo::Ros2 { place, .. } => RosKeys {
                    domain: place.domain,
                    namespace: place.namespace.clone(),
                },
                VehicleIo::Sim | VehicleIo::Px4 { .. } => RosKeys::default(),
            };
            Some(access_control(opts.fleet, n, &ros))
        }
        _ => None,
    };
    let config = opts.process.session_config(acl.as_ref())?;
    let keys = match &opts.process.keys {
        Some(dir) => Some(std::sync::Arc::new(
            FleetKeys::load(dir, i + 1, n).map_err(AgentError::Keys)?,
        )),
        None => None,
    };
    let faults = (faults, opts.clock == Clock::Lockstep);
    // a process whose endpoints reach nobody says where it looked, not Zenoh's source paths
    let unreached = |why: String| AgentError::Unreached {
        endpoints: opts.process.connect.join(", "),
        why,
    };
    let mut bus = BroadcastBus::open_unjoined(config, opts.fleet, i as u32, n as u32, faults, keys)
        .map_err(|e| match opts.process.connect.is_empty() {
            true => AgentError::Bus(e),
            false => unreached(crate::session::without_source_paths(&e.to_string())),
        })?;
    if !opts.process.connect.is_empty() && !bus.reaches_anyone(opts.join) {
        return Err(unreached(format!(
            "no link within {:.1} s",
            opts.join.as_secs_f64()
        )));
    }
    let mut side = match &opts.io {
        VehicleIo::Sim => Side::Sim(plant, sensor),
        VehicleIo::Ros2 {
            place,
            pose_timeout,
        } => {
            let end =
                Box::new(AgentEnd::open(bus.session(), place, i + 1).map_err(AgentError::Ros)?);
            let tube = agent.design().tube().clone();
            Side::Ros2 {
                end,
                timeout: pose_timeout.unwrap_or(Duration::from_secs_f64(ts)),
                last_command: None,
                tube,
            }
        }
        // a PX4 offboard and armed before this agent joins the fleet, so that no agent starts
        // step 0 while another still engages its vehicle
        VehicleIo::Px4 {
            domain,
            namespace,
            origin,
            pose_timeout,
        } => {
            let end =
                crate::ros2::px4_io::Px4AgentEnd::open(bus.session(), *domain, namespace, i + 1)
                    .map_err(AgentError::Ros)?;
            let timeout = pose_timeout.unwrap_or(Duration::from_secs_f64(ts));
            let p = px4_side::Px4Side::start((end, *origin, timeout), opts.join, i + 1)?;
            Side::Px4(Box::new(p))
        }
    };
    bus.join().map_err(AgentError::Bus)?;
    let out = &opts.process.out;
    std::fs::create_dir_all(out).map_err(AgentError::record(out))?;
    let path = agent_record_path(out, i + 1);
    let mut log = std::fs::File::create(&path).map_err(AgentError::record(&path))?;
    let fleet = FleetConstants {
        ts,
        spacing: mean_spacing(&sc.workspace, n),
        h_max: plan.h_max(),
        range: sc.controller.comm_range,
        window: gvdeploy_fleet::window::ack_window(opts.ack_steps, &plan),
        hold_steps: opts.hold_steps,
    };
    let mut hearing = Hearing::new(i, starts, tubes, fleet);
    let h_bound = plan.h_max();
    let wire = |hearing: &Hearing, heard: &gvdeploy::voronoi::Heard| {
        hearing.message(opts.fleet, heard, crate::wall::now_ns(), h_bound)
    };
    let start = opts
        .start
        .unwrap_or_else(|| SystemTime::now() + Duration::from_secs(1));
    let mut previous: Option<Message> = None;
    // membership first: step 0 starts once every agent has joined (or the join time is up; a
    // missing agent is then taken at its start from the plan, grown)
    bus.wait_for_members(opts.join);
    if opts.clock == Clock::RealTime {
        // step 0's broadcast before its tick (each later one is sent after the step before): a
        // start from the plan acknowledges nothing, so without it every agent would brake at
        // step `window` for want of an acknowledgement of its step 0
        bus.publish(&wire(&hearing, &agent.heard(0)))
            .map_err(AgentError::Bus)?;
    }
    for k in 0..=steps as u64 {
        let waited = Instant::now();
        let view = match opts.clock {
            Clock::Lockstep => {
                let msg = wire(&hearing, &agent.heard(k));
                let waits = (opts.deadline, opts.max_stale);
                let view = lockstep_wait(&bus, k, &msg, previous.as_ref(), waits)?;
                previous = Some(msg);
                view
            }
            Clock::RealTime => {
                let tick = start + Duration::from_secs_f64(k as f64 * ts);
                if let Ok(d) = tick.duration_since(SystemTime::now()) {
                    std::thread::sleep(d);
                }
                bus.view(k)
            }
        };
        let wait_ns = waited.elapsed().as_nanos() as u64;
        let t = k as f64 * ts;
        // lockstep: the first pose is waited for as long as the other agents are (the vehicle
        // may start after its agent), each later one up to the deadline
        let pose_wait = if k == 0 { opts.join } else { opts.deadline };
        let m = side.measure(k, ts, opts.clock, pose_wait)?;
        let (step, heard) = hearing.step(&mut agent, &view, k, m.measured);
        let kept_cell = step.kept;
        let rec = AgentRecord::from_step(
            i,
            m.real,
            m.measured.unwrap_or(Vec2::repeat(f64::NAN)),
            &step,
        );
        let command = rec.command;
        let last = (k as usize) == steps;
        side.command(k, ts, opts.clock, command, last, &agent, &rec)?;
        if opts.clock == Clock::RealTime && !last {
            // the next step's broadcast is known now: send it for the neighbours' next tick
            bus.publish(&wire(&hearing, &agent.heard(k + 1)))
                .map_err(AgentError::Bus)?;
        }
        let mut line = AgentLine::new(k, t, &rec);
        line.plant.altitude_error = m.altitude_error;
        line.stale = heard.stale;
        line.held = heard.held;
        line.kept_cell = kept_cell;
        line.braked = heard.braked;
        line.pose_missing = m.measured.is_none();
        line.rejected = bus.rejections();
        line.wait_ns = wait_ns;
        line.wall_ns = crate::wall::now_ns();
        side.log(&mut line);
        let mut text = serde_json::to_string(&line).map_err(AgentError::encode(&path))?;
        text.push('\n');
        log.write_all(text.as_bytes())
            .and_then(|()| log.flush())
            .map_err(AgentError::record(&path))?;
        if opts.halt_at.is_some_and(|h| t >= h - 1e-9) {
            loop {
                std::thread::park();
            }
        }
    }
    // finished: say so with a broadcast past the last step, and stay a member until every other
    // agent has finished or gone (bounded), so that none takes this one for dead at its last step
    let done = wire(&hearing, &agent.heard(steps as u64 + 1));
    let linger = opts.deadline * 3 + Duration::from_secs(1);
    let waits = (linger, u64::MAX / 2);
    lockstep_wait(&bus, steps as u64 + 1, &done, None, waits)?;
    if opts.clock == Clock::Lockstep {
        side.hand_over(linger)?;
    }
    Ok(())
}

/// Lockstep: publishes step `k`'s broadcast, and again while waiting, with the previous step's
/// (a neighbour one step behind may have missed it, and it needs exactly that broadcast to run
/// its step as the in-process run does), until every live agent's step `k` is heard, or the
/// deadline has passed and no live agent is more than `max_stale` steps stale. A live agent
/// staler than that is probably late, not lost (with independent losses a newer broadcast
/// comes soon), so the step waits one more deadline for each such agent — never longer, so
/// that a step waits at most its deadline per missing neighbour whatever the loss: past that
/// the agent steps with grown rectangles, and its kept cell ([`gvdeploy::agent::Lossy`])
/// holds its tube when they shrink its cell.
fn lockstep_wait(
    bus: &BroadcastBus,
    k: u64,
    msg: &Message,
    previous: Option<&Message>,
    (deadline, max_stale): (Duration, u64),
) -> Result<StepView, AgentError> {
    let start = Instant::now();
    // republish with a back-off: at once, then after 25, 50, 100, 200, 200… ms of waiting (a
    // fleet of 64 that republished every 20 ms spent its time routing copies)
    let mut gap = Duration::from_millis(25);
    loop {
        if let Some(p) = previous {
            bus.publish(p).map_err(AgentError::Bus)?;
        }
        bus.publish(msg).map_err(AgentError::Bus)?;
        let slice = gap;
        gap = (gap * 2).min(Duration::from_millis(200));
        let republish = start.elapsed() + slice;
        loop {
            let now = start.elapsed();
            let left = deadline.saturating_sub(now);
            let wake = if left.is_zero() { slice } else { left };
            let wait = wake
                .min(republish.saturating_sub(now))
                .max(Duration::from_millis(1));
            let view = bus.wait_for_step(k, wait);
            if view.complete {
                return Ok(view);
            }
            let elapsed = start.elapsed();
            if elapsed >= deadline {
                let late = (view.latest.iter().zip(&view.dead))
                    .filter(|&(m, &dead)| !dead && m.map_or(0, |m| m.step) + max_stale < k)
                    .count();
                if late == 0 || elapsed >= deadline * late.min(u32::MAX as usize) as u32 {
                    return Ok(view);
                }
            }
            if start.elapsed() >= republish {
                break;
            }
        }
    }
}
