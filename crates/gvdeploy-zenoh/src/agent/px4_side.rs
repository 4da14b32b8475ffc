//! The agent's end of a PX4 autopilot (`--io px4`, docs/protocol.md "PX4"): the offboard
//! heartbeat streamed from start-up on a thread of its own (10 Hz, never lapsing while the
//! process lives), after a second of it offboard mode and then arming asked of the vehicle's
//! `system_id` (read from its `vehicle_status`) until its status says both, before step 0; then at each step the local position in (NED, from the vehicle's
//! origin) and a velocity setpoint out. A vehicle out of offboard, disarmed, or whose position
//! stops is a missing measurement: the agent holds (the blind step) and says so on its log.

use super::{AgentError, Clock};
use crate::ros2::px4::workspace_of;
use crate::ros2::px4_io::{self as px4, Px4AgentEnd};
use crate::ros2::px4_msgs::{TrajectorySetpoint, VehicleLocalPosition};
use crate::wall::now_micros;
use gvdeploy::geometry::Vec2;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How often the heartbeat is sent (PX4 needs at least 2 Hz; the issue 5 Hz).
const HEARTBEAT: Duration = Duration::from_millis(100);
/// How long the heartbeat streams before the mode and arm commands (PX4 wants it first).
const BEFORE_COMMANDS: Duration = Duration::from_millis(1000);
/// How often the mode and arm commands are sent again until the status says both.
const RETRY: Duration = Duration::from_millis(250);
/// How often a lockstep agent resends its last setpoint while it waits for the next position.
const RESEND: Duration = Duration::from_millis(25);

/// The agent's end of its PX4.
pub(super) struct Px4Side {
    end: Px4AgentEnd,
    origin: Vec2,
    timeout: Duration,
    alive: Arc<AtomicBool>,
    last: Option<(u64, TrajectorySetpoint)>,
    /// Whether the last step found the vehicle out of offboard or disarmed (said once per lapse).
    lapsed: bool,
    /// The agent, from 1.
    n: usize,
}

impl Px4Side {
    /// Starts the heartbeat on `end` (the vehicle's topics) and waits (up to `join`) for the
    /// vehicle to be in offboard and armed; positions are taken from `origin`, and count as
    /// missing past `timeout`.
    pub(super) fn start(
        (end, origin, timeout): (Px4AgentEnd, Vec2, Duration),
        join: Duration,
        n: usize,
    ) -> Result<Self, AgentError> {
        let alive = Arc::new(AtomicBool::new(true));
        let (beat, flag) = (end.offboard.clone(), alive.clone());
        std::thread::Builder::new()
            .name("gvdeploy-px4-heartbeat".into())
            .spawn(move || {
                while flag.load(Ordering::Relaxed) {
                    let _ = beat.publish(&px4::heartbeat(now_micros()));
                    std::thread::sleep(HEARTBEAT);
                }
            })
            .map_err(|e| AgentError::Options(format!("cannot start the PX4 heartbeat: {e}")))?;
        let side = Self {
            end,
            origin,
            timeout,
            alive,
            last: None,
            lapsed: false,
            n,
        };
        side.engage(join, n)?;
        Ok(side)
    }

    /// Asks for offboard and arming until the vehicle's status says both (or `join` passes).
    fn engage(&self, join: Duration, n: usize) -> Result<(), AgentError> {
        let since = Instant::now();
        std::thread::sleep(BEFORE_COMMANDS);
        loop {
            let status = self.end.status.latest().map(|(s, _)| s);
            if status.as_ref().is_some_and(px4::flying_offboard) {
                eprintln!("gvdeploy-agent {n}: PX4 in offboard and armed");
                return Ok(());
            }
            if since.elapsed() > join {
                return Err(AgentError::Gone(format!(
                    "agent {n}'s PX4 is not in offboard and armed after {:.1} s ({})",
                    join.as_secs_f64(),
                    match status {
                        Some(s) =>
                            format!("nav_state {}, arming_state {}", s.nav_state, s.arming_state),
                        None => "no vehicle_status heard".into(),
                    }
                )));
            }
            // one command at a time, each until the status shows it: offboard, then armed
            if let Some(s) = status {
                let now = now_micros();
                let c = match s.nav_state == px4::NAV_STATE_OFFBOARD {
                    false => px4::set_offboard(now, s.system_id),
                    true => px4::arm(now, s.system_id),
                };
                self.end.command.publish(&c).map_err(AgentError::Ros)?;
            }
            std::thread::sleep(RETRY);
        }
    }

    /// Step `k`'s measurement: the local position (lockstep: the one stamped `k Ts`, waited for
    /// up to `deadline`; real time: the newest, if fresh), `None` when it did not come or the
    /// vehicle is not flying offboard.
    pub(super) fn measure(
        &mut self,
        k: u64,
        ts: f64,
        clock: Clock,
        deadline: Duration,
    ) -> Result<Option<Vec2>, AgentError> {
        let got = match clock {
            Clock::Lockstep => self.wait_position(px4::step_micros(k, ts), deadline)?,
            Clock::RealTime => (self.end.local_position.latest())
                .filter(|(_, at)| at.elapsed() <= self.timeout)
                .map(|(m, _)| m),
        };
        let flying = (self.end.status.latest()).is_some_and(|(s, _)| px4::flying_offboard(&s));
        if !flying && !self.lapsed {
            eprintln!(
                "gvdeploy-agent {}: step {k}: the PX4 left offboard or disarmed; holding",
                self.n
            );
        }
        self.lapsed = !flying;
        Ok(got
            .filter(|m| m.xy_valid && flying)
            .map(|m| workspace_of([m.x, m.y], self.origin)))
    }

    fn wait_position(
        &mut self,
        stamp: u64,
        deadline: Duration,
    ) -> Result<Option<VehicleLocalPosition>, AgentError> {
        let waited = Instant::now();
        loop {
            let left = deadline.saturating_sub(waited.elapsed());
            let got =
                (self.end.local_position).wait_for(|m| m.timestamp == stamp, left.min(RESEND));
            if got.is_some() || left.is_zero() {
                return Ok(got.map(|(m, _)| m));
            }
            // the vehicle may have missed the setpoint it waits for
            if let Some((_, s)) = &self.last {
                self.end.setpoint.publish(s).map_err(AgentError::Ros)?;
            }
        }
    }

    /// Step `k`'s command as a velocity setpoint.
    pub(super) fn command(
        &mut self,
        k: u64,
        ts: f64,
        clock: Clock,
        v: Vec2,
    ) -> Result<(), AgentError> {
        let stamp = match clock {
            Clock::Lockstep => px4::step_micros(k, ts),
            Clock::RealTime => now_micros(),
        };
        let s = px4::velocity_setpoint(stamp, v);
        self.end.setpoint.publish(&s).map_err(AgentError::Ros)?;
        self.last = Some((k, s));
        Ok(())
    }

    /// Lockstep, after the last step: resends the last setpoint until the stand-in has left or
    /// `bound` has passed (it waits for the last one).
    pub(super) fn hand_over(&self, bound: Duration) -> Result<(), AgentError> {
        let since = Instant::now();
        if let Some((_, s)) = &self.last {
            while self.end.setpoint.matched() && since.elapsed() < bound {
                self.end.setpoint.publish(s).map_err(AgentError::Ros)?;
                std::thread::sleep(RESEND);
            }
        }
        Ok(())
    }
}

impl Drop for Px4Side {
    fn drop(&mut self) {
        self.alive.store(false, Ordering::Relaxed);
    }
}
