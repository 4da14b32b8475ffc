//! What an agent and its PX4 say to each other over PX4's Zenoh module (docs/protocol.md, "PX4"),
//! in the vehicle's namespace (`/px4_N` by default): its position estimate and status in, the
//! offboard heartbeat, velocity setpoints and commands out ([`Px4Topic`]), as PX4 1.16–1.17 and
//! the stand-in (`gvdeploy vehicle --io px4`) have them. Every message's `timestamp` is in
//! microseconds: in lockstep `k Ts` from time zero (so each side knows a message's step), in
//! real time since the Unix epoch.

use crate::names::Qos;
use crate::node::{RosError, RosNode, RosPublisher, RosSubscriber};
use crate::px4::{ned_velocity, Px4Topic};
use crate::px4_msgs::{
    OffboardControlMode, TrajectorySetpoint, VehicleCommand, VehicleLocalPosition, VehicleStatus,
};
use gvdeploy::geometry::Vec2;
use std::sync::Arc;

/// `vehicle_status.nav_state` in offboard control.
pub const NAV_STATE_OFFBOARD: u8 = 14;
/// `vehicle_status.nav_state` holding position (PX4's fallback when offboard lapses).
pub const NAV_STATE_POSCTL: u8 = 2;
/// `vehicle_status.arming_state` armed.
pub const ARMING_STATE_ARMED: u8 = 2;
/// `vehicle_status.arming_state` disarmed.
pub const ARMING_STATE_DISARMED: u8 = 1;
/// `VEHICLE_CMD_DO_SET_MODE`.
pub const VEHICLE_CMD_DO_SET_MODE: u32 = 176;
/// `VEHICLE_CMD_COMPONENT_ARM_DISARM`.
pub const VEHICLE_CMD_COMPONENT_ARM_DISARM: u32 = 400;

/// Step `k`'s timestamp in lockstep: `k Ts` from time zero, in whole microseconds.
pub fn step_micros(k: u64, ts: f64) -> u64 {
    (k as f64 * ts * 1e6).round() as u64
}

/// The offboard heartbeat: velocity control.
pub fn heartbeat(timestamp: u64) -> OffboardControlMode {
    OffboardControlMode {
        timestamp,
        velocity: true,
        ..OffboardControlMode::default()
    }
}

/// The setpoint of a workspace velocity `v` (east, north): position, acceleration, jerk and yaw
/// not controlled (NaN), the NED velocity `[v_y, v_x, 0]` (the altitude held).
pub fn velocity_setpoint(timestamp: u64, v: Vec2) -> TrajectorySetpoint {
    TrajectorySetpoint {
        timestamp,
        position: [f32::NAN; 3],
        velocity: ned_velocity(v),
        acceleration: [f32::NAN; 3],
        jerk: [f32::NAN; 3],
        yaw: f32::NAN,
        yawspeed: f32::NAN,
    }
}

/// A command to `target_system`'s autopilot (component 1), from an external source.
fn command(timestamp: u64, target_system: u8, command: u32, p1: f32, p2: f32) -> VehicleCommand {
    VehicleCommand {
        timestamp,
        param1: p1,
        param2: p2,
        command,
        target_system,
        target_component: 1,
        source_system: 255,
        source_component: 190,
        from_external: true,
        ..VehicleCommand::default()
    }
}

/// `VEHICLE_CMD_DO_SET_MODE` to offboard: `param1` 1 (custom mode), `param2` 6 (offboard).
pub fn set_offboard(timestamp: u64, target_system: u8) -> VehicleCommand {
    command(timestamp, target_system, VEHICLE_CMD_DO_SET_MODE, 1.0, 6.0)
}

/// `VEHICLE_CMD_COMPONENT_ARM_DISARM` with `param1` 1: arm.
pub fn arm(timestamp: u64, target_system: u8) -> VehicleCommand {
    command(
        timestamp,
        target_system,
        VEHICLE_CMD_COMPONENT_ARM_DISARM,
        1.0,
        0.0,
    )
}

/// Whether a status says offboard and armed.
pub fn flying_offboard(s: &VehicleStatus) -> bool {
    s.nav_state == NAV_STATE_OFFBOARD && s.arming_state == ARMING_STATE_ARMED
}

/// An agent's end of its PX4.
pub struct Px4AgentEnd {
    /// The node `gvdeploy_agent_N` in the vehicle's namespace.
    pub node: RosNode,
    /// `fmu/out/vehicle_local_position`.
    pub local_position: RosSubscriber<VehicleLocalPosition>,
    /// `fmu/out/vehicle_status`.
    pub status: RosSubscriber<VehicleStatus>,
    /// `fmu/in/offboard_control_mode` (shared with the heartbeat's thread).
    pub offboard: Arc<RosPublisher<OffboardControlMode>>,
    /// `fmu/in/trajectory_setpoint`.
    pub setpoint: RosPublisher<TrajectorySetpoint>,
    /// `fmu/in/vehicle_command`.
    pub command: RosPublisher<VehicleCommand>,
}

impl Px4AgentEnd {
    /// Agent `n`'s end (from 1) of the PX4 in `namespace` of `domain`, on `session`.
    pub fn open(
        session: &zenoh::Session,
        domain: u32,
        namespace: &str,
        n: usize,
    ) -> Result<Self, RosError> {
        let node = RosNode::new(session, domain, namespace, &crate::topics::agent_node(n))?;
        let q = Qos::DEFAULT;
        Ok(Self {
            local_position: node.subscriber(Px4Topic::LocalPosition.name(), q)?,
            status: node.subscriber(Px4Topic::Status.name(), q)?,
            offboard: Arc::new(node.publisher(Px4Topic::OffboardControlMode.name(), q)?),
            setpoint: node.publisher(Px4Topic::TrajectorySetpoint.name(), q)?,
            command: node.publisher(Px4Topic::VehicleCommand.name(), q)?,
            node,
        })
    }
}

/// A PX4 stand-in's end: the mirror of the agent's.
pub struct Px4VehicleEnd {
    /// The node `gvdeploy_vehicle_N` in the vehicle's namespace.
    pub node: RosNode,
    /// `fmu/out/vehicle_local_position`.
    pub local_position: RosPublisher<VehicleLocalPosition>,
    /// `fmu/out/vehicle_status`.
    pub status: RosPublisher<VehicleStatus>,
    /// `fmu/in/offboard_control_mode`.
    pub offboard: RosSubscriber<OffboardControlMode>,
    /// `fmu/in/trajectory_setpoint`.
    pub setpoint: RosSubscriber<TrajectorySetpoint>,
    /// `fmu/in/vehicle_command`.
    pub command: RosSubscriber<VehicleCommand>,
}

impl Px4VehicleEnd {
    /// Vehicle `n`'s end (from 1) in `namespace` of `domain`, on `session`.
    pub fn open(
        session: &zenoh::Session,
        domain: u32,
        namespace: &str,
        n: usize,
    ) -> Result<Self, RosError> {
        let node = RosNode::new(session, domain, namespace, &crate::topics::vehicle_node(n))?;
        let q = Qos::DEFAULT;
        Ok(Self {
            local_position: node.publisher(Px4Topic::LocalPosition.name(), q)?,
            status: node.publisher(Px4Topic::Status.name(), q)?,
            offboard: node.subscriber(Px4Topic::OffboardControlMode.name(), q)?,
            setpoint: node.subscriber(Px4Topic::TrajectorySetpoint.name(), q)?,
            command: node.subscriber(Px4Topic::VehicleCommand.name(), q)?,
            node,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nodes_keys_are_the_ones_px4_uses() {
        for t in Px4Topic::ALL {
            let fq = crate::names::fully_qualified("/px4_2", t.name());
            let dds = crate::names::dds_type_name(t.message());
            let hash = crate::type_hash::rihs01(t.message()).unwrap();
            assert_eq!(
                crate::names::data_key(0, &fq, &dds, &hash),
                t.key(0, "/px4_2")
            );
        }
        let s = velocity_setpoint(5, Vec2::new(0.5, -0.25));
        assert_eq!(s.velocity, [-0.25, 0.5, 0.0]);
        assert!(s.position.iter().all(|p| p.is_nan()));
        let c = set_offboard(1, 42);
        assert_eq!(
            (
                c.command,
                c.param1,
                c.param2,
                c.target_system,
                c.target_component
            ),
            (176, 1.0, 6.0, 42, 1)
        );
        assert_eq!((arm(1, 42).command, arm(1, 42).param1), (400, 1.0));
    }
}
