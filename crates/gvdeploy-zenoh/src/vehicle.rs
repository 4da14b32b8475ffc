//! One vehicle of a scenario in a process of its own, over ROS 2 (`gvdeploy vehicle`): agent
//! N's plant and sensor, as the scenario declares them (faults included), on the other side of
//! the topics a real vehicle would use ([`crate::ros2::io`]). It publishes its measured pose on
//! `agent_N/pose` and its real one on `agent_N/true_pose`, flies what arrives on
//! `agent_N/cmd_vel`, and logs each step to `vehicle-N.jsonl`, which the launcher merges into
//! the agent's record.
//!
//! - Lockstep: the pose of step `k` is stamped `k Ts` and sent (again every 25 ms) until the
//!   command stamped `k Ts` arrives; the plant then flies it for one period. With nothing lost
//!   the loop is the in-process simulation's, to the bit.
//! - Real time: a quarter period before each of the agent's steps (at `start + (k − ¼) Ts`) the
//!   pose is sent, stamped with the wall clock; the command the agent sends at its step `k` (the
//!   first stamped after `start + (k − ⅛) Ts`, waited for until `start + (k + ½) Ts`; none: the
//!   vehicle holds) is flown for one period: model (1), `x(k+1) = x(k) + Ts v(k)`, on the wall
//!   clock. (Until 2026-12-25 the plant flew the newest command at `(k − ½) Ts`, one step late,
//!   and the loop with that delay was unstable: the paper over `--transport ros2 --clock
//!   realtime` left its cells by 0.66 m.)

use crate::agent::ProcessOptions;
use crate::agent::{AgentError, Clock};
use crate::ros2::io::{self as rosio, RosPlace, VehicleEnd};
use crate::ros2::msgs::Time;
use gvdeploy::geometry::Vec2;
use gvdeploy::plant::{Plant, Vehicle};
use gvdeploy_scenario::record::{sample_row, vehicle_record_path, PlantLine, VehicleLine};
use std::io::Write;
use std::time::{Duration, SystemTime};

/// Everything one vehicle process needs.
#[derive(Debug, Clone)]
pub struct VehicleOptions {
    /// The scenario, the agent, the plan, the session, where the record goes.
    pub process: ProcessOptions,
    /// The clock.
    pub clock: Clock,
    /// Real time: the wall-clock time of step 0 (`None`: one second after start-up).
    pub start: Option<SystemTime>,
    /// Lockstep: how long to wait for a command before giving up.
    pub join: Duration,
    /// The topics it speaks: ROS 2's (domain and namespace), or a PX4's.
    pub link: VehicleProtocol,
    /// From this time (s) on no pose is published.
    pub silent_at: Option<f64>,
    /// A PX4 stand-in: from this time (s) on it leaves offboard and holds.
    pub hold_at: Option<f64>,
}

/// The topics a vehicle process speaks.
#[derive(Debug, Clone)]
pub enum VehicleProtocol {
    /// `gvdeploy agent --io ros2`'s: `agent_N/pose`, `agent_N/true_pose`, `agent_N/cmd_vel`.
    Ros2(RosPlace),
    /// A PX4 autopilot's, with its offboard rules: the stand-in of `gvdeploy agent --io px4`.
    Px4(px4_standin::Px4Place),
}

const RESEND: Duration = Duration::from_millis(25);

/// When a message is stamped: step `k` of period `Ts` (lockstep), or a wall-clock time.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Stamp {
    /// Step `k` of period `Ts`: `k Ts` from time zero.
    Step(u64, f64),
    /// The wall clock now.
    Now,
    /// A wall-clock time (ns since the Unix epoch).
    At(u64),
}

/// A vehicle's side of its topics.
pub(crate) trait VehicleLink {
    /// Sends the real position (where the topics have it), the measurement and the altitude
    /// error.
    fn send(&self, stamp: Stamp, real: Vec2, y: Vec2, z: f64) -> Result<(), AgentError>;
    /// The vehicle's pilot takes over (a PX4's: it leaves offboard for good and holds).
    fn take_over(&self) {}
    /// The command stamped at or after `stamp` (lockstep: step `k`'s, or a newer one: the agent
    /// gave up on this pose and moved on, and flying it puts the two back in step; real time:
    /// the first sent since), waited for up to `wait`.
    fn command_of(&self, stamp: Stamp, wait: Duration) -> Option<Vec2>;
}

/// The ROS 2 topics of `gvdeploy agent --io ros2`.
struct Ros2Link {
    end: VehicleEnd,
}

fn ros_stamp(stamp: Stamp) -> Time {
    match stamp {
        Stamp::Step(k, ts) => rosio::step_stamp(k, ts),
        Stamp::Now => Time::from_ns(crate::wall::now_ns()),
        Stamp::At(ns) => Time::from_ns(ns),
    }
}

impl VehicleLink for Ros2Link {
    fn send(&self, stamp: Stamp, real: Vec2, y: Vec2, z: f64) -> Result<(), AgentError> {
        let stamp = ros_stamp(stamp);
        // the true pose first: the agent takes it for the record once the pose is there
        (self.end.true_pose.publish(&rosio::pose(stamp, real, z))).map_err(AgentError::Ros)?;
        (self.end.pose.publish(&rosio::pose(stamp, y, z))).map_err(AgentError::Ros)
    }

    fn command_of(&self, stamp: Stamp, wait: Duration) -> Option<Vec2> {
        let stamp = ros_stamp(stamp);
        let got = self.end.cmd_vel.wait_for(|c| c.header.stamp >= stamp, wait);
        got.map(|(c, _)| rosio::planar_velocity(&c))
    }
}

mod px4_standin;
pub use px4_standin::Px4Place;

/// Runs vehicle `opts.process.id` to the end of the scenario (or until its agent stops
/// commanding).
pub fn run_vehicle(opts: &VehicleOptions) -> Result<(), AgentError> {
    let (file, plan) = opts.process.fleet("gvdeploy-vehicle")?;
    let i = opts.process.id;
    let (ts, steps) = (file.scenario.controller.ts(), file.scenario.steps());
    let (mut plant, sensor) = opts.process.plant(&file, &plan)?;
    let config = opts.process.session_config(None)?;
    let session = zenoh_open(config)?;
    let link: Box<dyn VehicleLink> = match &opts.link {
        VehicleProtocol::Ros2(place) => Box::new(Ros2Link {
            end: VehicleEnd::open(&session, place, i + 1).map_err(AgentError::Ros)?,
        }),
        VehicleProtocol::Px4(px4) => Box::new(px4_standin::Px4Link::open(&session, px4, i + 1)?),
    };
    let out = &opts.process.out;
    std::fs::create_dir_all(out).map_err(AgentError::record(out))?;
    let path = vehicle_record_path(out, i + 1);
    let mut log = std::fs::File::create(&path).map_err(AgentError::record(&path))?;
    let start = opts
        .start
        .unwrap_or_else(|| SystemTime::now() + Duration::from_secs(1));
    let wall = |t: f64| start + Duration::from_secs_f64(t.max(0.0));
    for k in 0..=steps as u64 {
        let t = k as f64 * ts;
        let silent = opts.silent_at.is_some_and(|s| t >= s - 1e-9);
        if opts.hold_at.is_some_and(|h| t >= h - 1e-9) {
            link.take_over();
        }
        if opts.clock == Clock::RealTime {
            // the pose a quarter period before the agent's step
            if let Ok(d) = wall(t - 0.25 * ts).duration_since(SystemTime::now()) {
                std::thread::sleep(d);
            }
        }
        let real = plant.position();
        let y = sensor.measure(real, t);
        let z = plant.altitude_error().unwrap_or(0.0);
        let stamp = match opts.clock {
            Clock::Lockstep => Stamp::Step(k, ts),
            Clock::RealTime => Stamp::Now,
        };
        let send = || match silent {
            true => Ok(()),
            false => link.send(stamp, real, y, z),
        };
        let command = match opts.clock {
            Clock::Lockstep => {
                let mut got = None;
                let mut waited = Duration::ZERO;
                while got.is_none() && waited < opts.join {
                    send()?;
                    got = link.command_of(stamp, RESEND);
                    waited += RESEND;
                }
                got
            }
            Clock::RealTime => {
                send()?;
                // the command of this step: sent after the agent's tick, before half a period
                let since = crate::wall::unix_ns(wall(t - 0.125 * ts));
                let until = wall(t + 0.5 * ts).duration_since(SystemTime::now());
                link.command_of(Stamp::At(since), until.unwrap_or_default())
            }
        };
        let v = command;
        let mut line = VehicleLine {
            k,
            agent: i + 1,
            real: [real.x, real.y],
            measured: [y.x, y.y],
            command: v.map(|v| [v.x, v.y]),
            plant: PlantLine {
                altitude_error: plant.altitude_error(),
                ..PlantLine::default()
            },
        };
        if (k as usize) < steps {
            // no command (lockstep: the agent stopped) or none yet: the vehicle holds
            plant.advance(v.unwrap_or(Vec2::zeros()), ts);
        }
        if let Vehicle::Quadrotor(q) = &mut plant {
            line.plant.clamped = q.clamped_steps();
            line.plant.samples = q.take_samples().iter().map(sample_row).collect();
        }
        let mut text = serde_json::to_string(&line).map_err(AgentError::encode(&path))?;
        text.push('\n');
        log.write_all(text.as_bytes())
            .and_then(|()| log.flush())
            .map_err(AgentError::record(&path))?;
        if opts.clock == Clock::Lockstep && command.is_none() {
            return Err(AgentError::Gone(format!(
                "no command for step {k} within {} ms: agent {} is gone",
                opts.join.as_millis(),
                i + 1
            )));
        }
    }
    Ok(())
}

fn zenoh_open(config: zenoh::Config) -> Result<zenoh::Session, AgentError> {
    use zenoh::Wait;
    zenoh::open(config).wait().map_err(AgentError::Zenoh)
}
