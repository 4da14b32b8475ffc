//! A stand-in for a PX4 autopilot (`gvdeploy vehicle --io px4`), for testing `gvdeploy agent --io
//! px4` without PX4: the topics of PX4's Zenoh module in the vehicle's namespace, and PX4's
//! offboard rules — an offboard heartbeat (`OffboardControlMode` with `velocity`) is needed to
//! enter offboard (`VEHICLE_CMD_DO_SET_MODE` 1, 6) and to stay in it (0.5 s without one: back to
//! holding position), arming by `VEHICLE_CMD_COMPONENT_ARM_DISARM`, commands addressed to its
//! own `system_id` (100 + N, not the agent's id) and component 1 only, a `vehicle_status` at
//! 10 Hz. It flies the velocity setpoint while offboard and armed, else holds (velocity zero),
//! through the scenario's plant (for the point mass, an ideal velocity loop) and sensor; the
//! local position it sends is the measurement, in NED from its origin.

use super::{Stamp, VehicleLink};
use crate::agent::AgentError;
use crate::ros2::px4::ned_of;
use crate::ros2::px4_io::{self as px4, Px4VehicleEnd};
use crate::ros2::px4_msgs::{VehicleLocalPosition, VehicleStatus};
use crate::wall::now_micros;
use gvdeploy::geometry::Vec2;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Where a PX4 (or its stand-in) is and who it is.
#[derive(Debug, Clone)]
pub struct Px4Place {
    /// The ROS domain id its zenoh module uses.
    pub domain: u32,
    /// Its namespace (`/px4_N`).
    pub namespace: String,
    /// The workspace point at its local NED origin.
    pub origin: Vec2,
    /// Its MAVLink system id (`vehicle_status.system_id`).
    pub system_id: u8,
}

/// How long PX4 stays in offboard without a heartbeat.
const HEARTBEAT_LAPSE: Duration = Duration::from_millis(500);
/// How often the rules are applied; every fifth time the status is sent.
const TICK: Duration = Duration::from_millis(20);

/// The offboard rules' state.
#[derive(Debug, Default)]
struct Rules {
    offboard: bool,
    armed: bool,
    /// The arrival of the last command handled.
    handled: Option<Instant>,
    /// The largest gap between heartbeats while offboard and armed.
    largest_gap: Duration,
    /// Its pilot took over: offboard for good no more.
    taken_over: bool,
}

fn micros(stamp: Stamp) -> u64 {
    match stamp {
        Stamp::Step(k, ts) => px4::step_micros(k, ts),
        Stamp::Now => now_micros(),
        Stamp::At(ns) => ns / 1000,
    }
}

/// The stand-in's side of the PX4 topics.
pub(super) struct Px4Link {
    end: Arc<Px4VehicleEnd>,
    rules: Arc<Mutex<Rules>>,
    alive: Arc<AtomicBool>,
    origin: Vec2,
    system_id: u8,
    n: usize,
}

impl Px4Link {
    /// Vehicle `n`'s stand-in (from 1) at `place`, its rules kept on a thread of their own.
    pub(super) fn open(
        session: &zenoh::Session,
        place: &Px4Place,
        n: usize,
    ) -> Result<Self, AgentError> {
        let end = Px4VehicleEnd::open(session, place.domain, &place.namespace, n);
        let end = Arc::new(end.map_err(AgentError::Ros)?);
        let rules = Arc::new(Mutex::new(Rules::default()));
        let alive = Arc::new(AtomicBool::new(true));
        let (e, r, a, id) = (end.clone(), rules.clone(), alive.clone(), place.system_id);
        std::thread::Builder::new()
            .name("gvdeploy-px4-rules".into())
            .spawn(move || {
                let mut tick = 0u64;
                while a.load(Ordering::Relaxed) {
                    if let Ok(mut rules) = r.lock() {
                        apply(&e, &mut rules, id);
                        if tick % 5 == 0 {
                            let _ = e.status.publish(&status(&rules, id));
                        }
                    }
                    tick += 1;
                    std::thread::sleep(TICK);
                }
            })
            .map_err(|e| AgentError::Options(format!("cannot start the PX4 stand-in: {e}")))?;
        Ok(Self {
            end,
            rules,
            alive,
            origin: place.origin,
            system_id: place.system_id,
            n,
        })
    }

    fn flying(&self) -> bool {
        self.rules.lock().is_ok_and(|r| r.offboard && r.armed)
    }

    /// A setpoint's velocity in the workspace, flown only while offboard and armed.
    fn flown(&self, v: [f32; 3]) -> Vec2 {
        match self.flying() && v[0].is_finite() && v[1].is_finite() {
            true => Vec2::new(f64::from(v[1]), f64::from(v[0])),
            false => Vec2::zeros(),
        }
    }
}

/// PX4's offboard rules, once: the heartbeat's lapse, the newest command addressed to it.
fn apply(end: &Px4VehicleEnd, rules: &mut Rules, system_id: u8) {
    let beat = end.offboard.latest().filter(|(m, _)| m.velocity);
    let since = beat.as_ref().map(|(_, at)| at.elapsed());
    let fresh = since.is_some_and(|d| d <= HEARTBEAT_LAPSE);
    if rules.offboard && rules.armed {
        rules.largest_gap = rules.largest_gap.max(since.unwrap_or(Duration::MAX));
    }
    if rules.offboard && (!fresh || rules.taken_over) {
        rules.offboard = false;
    }
    let Some((c, at)) = end.command.latest() else {
        return;
    };
    if rules.handled == Some(at) || c.target_system != system_id || c.target_component != 1 {
        return;
    }
    rules.handled = Some(at);
    match c.command {
        px4::VEHICLE_CMD_DO_SET_MODE if c.param1 == 1.0 && c.param2 == 6.0 => {
            rules.offboard = fresh && !rules.taken_over;
        }
        px4::VEHICLE_CMD_COMPONENT_ARM_DISARM => rules.armed = c.param1 == 1.0,
        _ => {}
    }
}

fn status(rules: &Rules, system_id: u8) -> VehicleStatus {
    VehicleStatus {
        timestamp: now_micros(),
        nav_state: match rules.offboard {
            true => px4::NAV_STATE_OFFBOARD,
            false => px4::NAV_STATE_POSCTL,
        },
        arming_state: match rules.armed {
            true => px4::ARMING_STATE_ARMED,
            false => px4::ARMING_STATE_DISARMED,
        },
        system_id,
        component_id: 1,
        pre_flight_checks_pass: true,
        ..VehicleStatus::default()
    }
}

impl VehicleLink for Px4Link {
    fn take_over(&self) {
        if let Ok(mut r) = self.rules.lock() {
            r.taken_over = true;
            r.offboard = false;
        }
    }

    fn send(&self, stamp: Stamp, _real: Vec2, y: Vec2, _z: f64) -> Result<(), AgentError> {
        let t = micros(stamp);
        let [x, e] = ned_of(y, self.origin);
        let m = VehicleLocalPosition {
            timestamp: t,
            timestamp_sample: t,
            xy_valid: true,
            z_valid: true,
            x,
            y: e,
            ..VehicleLocalPosition::default()
        };
        // the status first, as of this position (a lockstep step takes less than its 10 Hz)
        if let Ok(rules) = self.rules.lock() {
            (self.end.status.publish(&status(&rules, self.system_id))).map_err(AgentError::Ros)?;
        }
        self.end.local_position.publish(&m).map_err(AgentError::Ros)
    }

    fn command_of(&self, stamp: Stamp, wait: Duration) -> Option<Vec2> {
        let stamp = micros(stamp);
        let got = self.end.setpoint.wait_for(|s| s.timestamp >= stamp, wait);
        got.map(|(s, _)| self.flown(s.velocity))
    }
}

impl Drop for Px4Link {
    fn drop(&mut self) {
        self.alive.store(false, Ordering::Relaxed);
        if let Ok(r) = self.rules.lock() {
            eprintln!(
                "gvdeploy-vehicle {}: PX4 stand-in: largest heartbeat gap while offboard and armed {} ms",
                self.n,
                r.largest_gap.as_millis()
            );
        }
    }
}
