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
//! - Real time: half a period before each of the agent's steps (at `start + (k − ½) Ts`) the
//!   plant flies the newest command for one period (none yet: at rest) and the pose is sent,
//!   stamped with the wall clock.

use crate::agent::ProcessOptions;
use crate::agent::{AgentError, Clock};
use crate::ros2::io::{self as rosio, RosPlace, VehicleEnd};
use crate::ros2::msgs::{Time, TwistStamped};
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
    /// Domain and namespace.
    pub place: RosPlace,
    /// From this time (s) on no pose is published.
    pub silent_at: Option<f64>,
}

const RESEND: Duration = Duration::from_millis(25);

/// Runs vehicle `opts.process.id` to the end of the scenario (or until its agent stops
/// commanding).
pub fn run_vehicle(opts: &VehicleOptions) -> Result<(), AgentError> {
    let (file, plan) = opts.process.fleet("gvdeploy-vehicle")?;
    let i = opts.process.id;
    let (ts, steps) = (file.scenario.controller.ts(), file.scenario.steps());
    let (mut plant, sensor) = opts.process.plant(&file, &plan)?;
    let config = opts.process.session_config(None)?;
    let session = zenoh_open(config)?;
    let end = VehicleEnd::open(&session, &opts.place, i + 1).map_err(AgentError::Ros)?;
    let out = &opts.process.out;
    std::fs::create_dir_all(out).map_err(AgentError::record(out))?;
    let path = vehicle_record_path(out, i + 1);
    let mut log = std::fs::File::create(&path).map_err(AgentError::record(&path))?;
    let start = opts
        .start
        .unwrap_or_else(|| SystemTime::now() + Duration::from_secs(1));
    let mut newest: Option<TwistStamped> = None;
    for k in 0..=steps as u64 {
        let t = k as f64 * ts;
        let silent = opts.silent_at.is_some_and(|s| t >= s - 1e-9);
        if opts.clock == Clock::RealTime && k > 0 {
            // fly the newest command for the period before this pose
            let tick = start + Duration::from_secs_f64((k as f64 - 0.5) * ts);
            if let Ok(d) = tick.duration_since(SystemTime::now()) {
                std::thread::sleep(d);
            }
        }
        let real = plant.position();
        let y = sensor.measure(real, t);
        let z = plant.altitude_error().unwrap_or(0.0);
        let stamp = match opts.clock {
            Clock::Lockstep => rosio::step_stamp(k, ts),
            Clock::RealTime => Time::from_ns(unix_ns()),
        };
        let send = |end: &VehicleEnd| -> Result<(), AgentError> {
            if silent {
                return Ok(());
            }
            // the true pose first: the agent takes it for the record once the pose is there
            end.true_pose
                .publish(&rosio::pose(stamp, real, z))
                .map_err(AgentError::Ros)?;
            end.pose
                .publish(&rosio::pose(stamp, y, z))
                .map_err(AgentError::Ros)
        };
        let command = match opts.clock {
            Clock::Lockstep => {
                let mut got = None;
                let mut waited = Duration::ZERO;
                while got.is_none() && waited < opts.join {
                    send(&end)?;
                    // a newer command: the agent gave up on this pose and moved on (flying it
                    // puts the two back in step)
                    got = end.cmd_vel.wait_for(|c| c.header.stamp >= stamp, RESEND);
                    waited += RESEND;
                }
                got.map(|(c, _)| c)
            }
            Clock::RealTime => {
                send(&end)?;
                if let Some((c, _)) = end.cmd_vel.latest() {
                    newest = Some(c);
                }
                newest.clone()
            }
        };
        let v = command.as_ref().map(rosio::planar_velocity);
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

fn unix_ns() -> u64 {
    SystemTime::now()
        .duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64)
}
