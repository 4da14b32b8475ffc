//! PX4 over Zenoh without ROS or a bridge: PX4's zenoh module (PX4 1.16+, zenoh-pico) publishes
//! and subscribes uORB topics as the `px4_msgs` messages ([`px4_msgs`](crate::px4_msgs), their
//! definitions in [`px4_definitions`](crate::px4_definitions)) on rmw_zenoh-style keys,
//! `<domain>/<namespace>/fmu/out/vehicle_local_position/px4_msgs::msg::dds_::VehicleLocalPosition_/RIHS01_<hash>`.
//! Here: the topics an agent uses, their keys, and the mapping between PX4's local NED frame and
//! the workspace (`x` east, `y` north).

use gvdeploy::geometry::Vec2;

/// The uORB topics an agent speaks with its PX4, relative to the vehicle's namespace.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Px4Topic {
    /// `fmu/out/vehicle_local_position`: the position estimate, in.
    LocalPosition,
    /// `fmu/out/vehicle_status`: arming, navigation state, system id, in.
    Status,
    /// `fmu/in/offboard_control_mode`: the offboard heartbeat, out.
    OffboardControlMode,
    /// `fmu/in/trajectory_setpoint`: the velocity setpoint, out.
    TrajectorySetpoint,
    /// `fmu/in/vehicle_command`: set mode, arm, out.
    VehicleCommand,
}

impl Px4Topic {
    /// Every topic.
    pub const ALL: [Self; 5] = [
        Self::LocalPosition,
        Self::Status,
        Self::OffboardControlMode,
        Self::TrajectorySetpoint,
        Self::VehicleCommand,
    ];

    /// The topic's name below the namespace.
    pub fn name(self) -> &'static str {
        match self {
            Self::LocalPosition => "fmu/out/vehicle_local_position",
            Self::Status => "fmu/out/vehicle_status",
            Self::OffboardControlMode => "fmu/in/offboard_control_mode",
            Self::TrajectorySetpoint => "fmu/in/trajectory_setpoint",
            Self::VehicleCommand => "fmu/in/vehicle_command",
        }
    }

    /// Its message type (`px4_msgs/msg/<Name>`).
    pub fn message(self) -> &'static str {
        match self {
            Self::LocalPosition => "px4_msgs/msg/VehicleLocalPosition",
            Self::Status => "px4_msgs/msg/VehicleStatus",
            Self::OffboardControlMode => "px4_msgs/msg/OffboardControlMode",
            Self::TrajectorySetpoint => "px4_msgs/msg/TrajectorySetpoint",
            Self::VehicleCommand => "px4_msgs/msg/VehicleCommand",
        }
    }

    /// The Zenoh key PX4's zenoh module uses for it: `<domain>/<namespace without its leading
    /// /, then />/<topic>/<DDS type name>/<RIHS01 hash>` (rmw_zenoh's data key).
    pub fn key(self, domain: u32, namespace: &str) -> String {
        let ns = namespace.trim_matches('/');
        let ns = if ns.is_empty() {
            String::new()
        } else {
            format!("{ns}/")
        };
        let (pkg, ty) = self.message().split_once("/msg/").unwrap_or(("", ""));
        let hash = crate::type_hash::rihs01(self.message()).unwrap_or_default();
        format!(
            "{domain}/{ns}{}/{pkg}::msg::dds_::{ty}_/{hash}",
            self.name()
        )
    }
}

/// A workspace position (`x` east, `y` north, m) in PX4's local NED frame, whose origin is the
/// workspace point `origin`: `[north, east]`.
pub fn ned_of(p: Vec2, origin: Vec2) -> [f32; 2] {
    let d = p - origin;
    [d.y as f32, d.x as f32]
}

/// A local NED position `[north, east]` as the workspace position, the frame's origin at the
/// workspace point `origin`.
pub fn workspace_of(ned: [f32; 2], origin: Vec2) -> Vec2 {
    origin + Vec2::new(f64::from(ned[1]), f64::from(ned[0]))
}

/// A workspace velocity `[v_x, v_y]` (east, north) as a NED velocity `[v_north, v_east, 0]`.
pub fn ned_velocity(v: Vec2) -> [f32; 3] {
    [v.y as f32, v.x as f32, 0.0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::definitions::{Field, FieldType};
    use crate::px4_definitions::fields;
    use crate::px4_msgs::{
        OffboardControlMode, TrajectorySetpoint, VehicleCommand, VehicleLocalPosition,
        VehicleStatus,
    };
    use crate::RosMessage;

    /// The CDR body of a message whose every field is at its zero, from its definition alone:
    /// each field aligned to its size (CDR's rule, from the body's start).
    fn cdr_len(fields: &[Field]) -> usize {
        fields.iter().fold(0, |at, f| {
            let (align, size) = match f.ty {
                FieldType::Bool | FieldType::Uint8 => (1, 1),
                FieldType::Uint16 => (2, 2),
                FieldType::Uint32 | FieldType::Int32 | FieldType::Float32 => (4, 4),
                FieldType::Uint64 | FieldType::Float64 => (8, 8),
                FieldType::Float32Array(n) => (4, 4 * n),
                other => panic!("{other:?} is not a PX4 field here"),
            };
            at.next_multiple_of(align) + size
        })
    }

    fn check<M: RosMessage + Default>() {
        let fields = fields(M::NAME).unwrap();
        let bytes = crate::encode(&M::default()).unwrap();
        assert_eq!(bytes.len() - 4, cdr_len(fields), "{}", M::NAME);
    }

    #[test]
    fn the_structs_are_their_definitions_and_decode_with_trailing_bytes() {
        check::<VehicleLocalPosition>();
        check::<VehicleStatus>();
        check::<OffboardControlMode>();
        check::<TrajectorySetpoint>();
        check::<VehicleCommand>();
        assert_eq!(
            fields("px4_msgs/msg/VehicleLocalPosition").unwrap().len(),
            53
        );
        let m = VehicleLocalPosition {
            x: 1.5,
            y: -2.25,
            xy_valid: true,
            ..VehicleLocalPosition::default()
        };
        let mut bytes = crate::encode(&m).unwrap();
        // PX4 sends its whole buffer: what follows the body is not read
        bytes.extend_from_slice(&[0xAB; 24]);
        assert_eq!(crate::decode::<VehicleLocalPosition>(&bytes), Some(m));
    }

    #[test]
    fn the_frames_map_east_north_to_ned_and_back() {
        let origin = Vec2::new(5.0, 5.0);
        assert_eq!(ned_of(Vec2::new(6.0, 8.0), origin), [3.0, 1.0]);
        assert_eq!(workspace_of([3.0, 1.0], origin), Vec2::new(6.0, 8.0));
        assert_eq!(ned_velocity(Vec2::new(0.5, -0.25)), [-0.25, 0.5, 0.0]);
    }

    #[test]
    fn the_keys_are_px4s() {
        let key = Px4Topic::LocalPosition.key(0, "/px4_1");
        assert!(key.starts_with(
            "0/px4_1/fmu/out/vehicle_local_position/px4_msgs::msg::dds_::VehicleLocalPosition_/RIHS01_"
        ));
        assert!(Px4Topic::TrajectorySetpoint
            .key(3, "/")
            .starts_with("3/fmu/in/trajectory_setpoint/"));
    }
}
