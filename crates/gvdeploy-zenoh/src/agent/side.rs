//! The agent's end of its vehicle: the plant and sensor simulated in the agent's process, or
//! the vehicle's topics over ROS 2 ([`crate::ros2::io`]), behind one measure/command pair.

use super::{AgentError, Clock};
use crate::ros2::io::{self as rosio, AgentEnd, MarkerView};
use crate::ros2::msgs::{Time, TwistStamped};
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::plant::{Plant, Vehicle};
use gvdeploy::sim::{AgentRecord, Sensor};
use gvdeploy_scenario::record::{sample_row, AgentLine};
use std::time::{Duration, Instant};

/// What one step measured.
pub(super) struct Measured {
    /// `y(k)`; `None`: the pose did not arrive.
    pub(super) measured: Option<Vec2>,
    /// The real position (ROS 2: the vehicle's `true_pose`, else the measurement).
    pub(super) real: Vec2,
    /// A flying plant's altitude error.
    pub(super) altitude_error: Option<f64>,
}

/// The agent's end of its vehicle.
pub(super) enum Side {
    /// Simulated here: the plant and its sensor.
    Sim(Vehicle, Sensor),
    /// Over ROS 2.
    Ros2 {
        end: Box<AgentEnd>,
        timeout: Duration,
        /// The last command sent, with its step (resent while the vehicle waits for it).
        last_command: Option<(u64, TwistStamped)>,
        tube: ConvexPolygon,
    },
    /// A PX4 autopilot over its Zenoh module.
    Px4(Box<super::px4_side::Px4Side>),
}

/// How often a lockstep agent resends its last command while it waits for the next pose.
const RESEND: Duration = Duration::from_millis(25);

impl Side {
    /// Step `k`'s measurement: the simulated sensor's, or the vehicle's pose (lockstep: the one
    /// stamped `k Ts`, waited for up to `deadline`; real time: the newest, if it is fresh).
    pub(super) fn measure(
        &mut self,
        k: u64,
        ts: f64,
        clock: Clock,
        deadline: Duration,
    ) -> Result<Measured, AgentError> {
        let (end, timeout, last_command) = match self {
            Self::Sim(p, sensor) => {
                let real = p.position();
                return Ok(Measured {
                    measured: Some(sensor.measure(real, k as f64 * ts)),
                    real,
                    altitude_error: p.altitude_error(),
                });
            }
            Self::Ros2 {
                end,
                timeout,
                last_command,
                ..
            } => (end, *timeout, last_command),
            Self::Px4(p) => {
                let y = p.measure(k, ts, clock, deadline)?;
                return Ok(Measured {
                    measured: y,
                    real: y.unwrap_or(Vec2::repeat(f64::NAN)),
                    altitude_error: None,
                });
            }
        };
        let pose = match clock {
            Clock::Lockstep => {
                let stamp = rosio::step_stamp(k, ts);
                let waited = Instant::now();
                loop {
                    let left = deadline.saturating_sub(waited.elapsed());
                    let got = end
                        .pose
                        .wait_for(|m| m.header.stamp == stamp, left.min(RESEND));
                    if got.is_some() || left.is_zero() {
                        break got;
                    }
                    // the vehicle may have missed the command it waits for
                    if let Some((_, c)) = last_command.as_ref().filter(|(j, _)| j + 1 == k) {
                        end.cmd_vel.publish(c).map_err(AgentError::Ros)?;
                    }
                }
            }
            Clock::RealTime => end.pose.latest().filter(|(_, at)| at.elapsed() <= timeout),
        };
        let Some((pose, _)) = pose else {
            return Ok(Measured {
                measured: None,
                real: Vec2::repeat(f64::NAN),
                altitude_error: None,
            });
        };
        let y = rosio::planar(&pose);
        // the simulated vehicle sends its true pose first; a real one has none
        let wait = if end.true_pose.counts().0 > 0 || k == 0 {
            Duration::from_millis(100)
        } else {
            Duration::ZERO
        };
        let stamp = pose.header.stamp;
        let real = (end.true_pose.wait_for(|m| m.header.stamp == stamp, wait))
            .map_or(y, |(m, _)| rosio::planar(&m));
        Ok(Measured {
            measured: Some(y),
            real,
            altitude_error: None,
        })
    }

    /// Applies step `k`'s command: to the simulated plant (not after the last step), or on
    /// `cmd_vel` with the nominal, the cell and the markers.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn command(
        &mut self,
        k: u64,
        ts: f64,
        clock: Clock,
        command: Vec2,
        last: bool,
        agent: &gvdeploy::agent::Agent,
        rec: &AgentRecord,
    ) -> Result<(), AgentError> {
        let (end, last_command, tube) = match self {
            Self::Sim(p, _) => {
                if !last {
                    p.advance(command, ts);
                }
                return Ok(());
            }
            Self::Ros2 {
                end,
                last_command,
                tube,
                ..
            } => (end, last_command, tube),
            Self::Px4(p) => return p.command(k, ts, clock, command),
        };
        let stamp = match clock {
            Clock::Lockstep => rosio::step_stamp(k, ts),
            Clock::RealTime => Time::from_ns(crate::wall::now_ns()),
        };
        let c = rosio::twist(stamp, command);
        end.cmd_vel.publish(&c).map_err(AgentError::Ros)?;
        *last_command = Some((k, c));
        let n = rec.id + 1;
        (end.nominal.publish(&rosio::pose(stamp, rec.nominal, 0.0))).map_err(AgentError::Ros)?;
        (end.cell.publish(&rosio::polygon(stamp, &rec.cell))).map_err(AgentError::Ros)?;
        let around: Vec<Vec2> = tube.vertices().iter().map(|v| v + rec.nominal).collect();
        let view = MarkerView {
            agent: n,
            cell: &rec.cell,
            tightened: agent.tightened().vertices(),
            tube: &around,
            chebyshev: rec.chebyshev.map(|c| (c, rec.chebyshev_radius)),
            color: gvdeploy_scenario::palette::unit_rgb(rec.id),
        };
        (end.markers.publish(&rosio::markers(stamp, &view))).map_err(AgentError::Ros)
    }

    /// Lockstep, after the last step: resends the last command until the vehicle has left
    /// (nothing subscribes to `cmd_vel` any more) or `bound` has passed, since a vehicle waits
    /// for its last command and a put may be dropped on a congested link.
    pub(super) fn hand_over(&self, bound: Duration) -> Result<(), AgentError> {
        if let Self::Px4(p) = self {
            return p.hand_over(bound);
        }
        let Self::Ros2 {
            end,
            last_command: Some((_, c)),
            ..
        } = self
        else {
            return Ok(());
        };
        let since = Instant::now();
        while end.cmd_vel.matched() && since.elapsed() < bound {
            end.cmd_vel.publish(c).map_err(AgentError::Ros)?;
            std::thread::sleep(RESEND);
        }
        Ok(())
    }

    /// The plant's part of the record line (a simulated quadrotor's samples; over ROS 2 the
    /// vehicle's own record has them).
    pub(super) fn log(&mut self, line: &mut AgentLine) {
        if let Self::Sim(Vehicle::Quadrotor(q), _) = self {
            line.plant.clamped = q.clamped_steps();
            line.plant.samples = q.take_samples().iter().map(sample_row).collect();
        }
    }
}
