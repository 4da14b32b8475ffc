//! # gvdeploy-ros2
//!
//! The ROS 2 messages gvdeploy speaks and records, with no ROS and no transport: ROS 2 Jazzy's
//! definitions as serde structs ([`msgs`], field by field in [`definitions`]), written as
//! little-endian CDR ([`encode`], [`decode`]), named by their REP-2011 type hashes
//! ([`type_hash`]) and described by the `ros2msg` text rosbag2 stores beside them in MCAP
//! ([`msgdef`]). [`topics`] turns a fleet's quantities (positions, commands, cells, tubes,
//! a quadrotor's state) into those messages. The Zenoh agents (`gvdeploy-zenoh`) send them; the
//! MCAP recordings (`gvdeploy-mcap`) store them: one definition of each message for both.
//!
//! With the feature `zenoh`, ROS 2 over Zenoh without ROS: nodes, publishers and subscriptions
//! that follow rmw_zenoh's conventions (`names`, `node`), so that `ros2 topic list`, `ros2
//! topic echo`, rviz2 and rosbag2 on a machine with `RMW_IMPLEMENTATION=rmw_zenoh_cpp` see them
//! as ROS 2 entities, with no bridge and no ROS installation here; `io` is what an agent and a
//! vehicle say to each other on it (docs/protocol.md, "ROS 2").

#![warn(missing_docs)]

pub mod catalog;
pub mod definitions;
pub mod fleet;
#[cfg(feature = "zenoh")]
pub mod io;
pub mod msgdef;
pub mod msgs;
#[cfg(feature = "zenoh")]
pub mod names;
#[cfg(feature = "zenoh")]
pub mod node;
mod odometry_cdr;
pub mod px4;
pub mod px4_definitions;
#[cfg(feature = "zenoh")]
pub mod px4_io;
pub mod px4_msgs;
pub mod topics;
pub mod type_hash;

#[cfg(feature = "zenoh")]
pub use node::{RosError, RosNode, RosPublisher, RosSubscriber};

pub use msgs::RosMessage;
pub use odometry_cdr::encode_odometry;

use byteorder::LittleEndian;

/// CDR's encapsulation header for little-endian plain CDR.
const CDR_LE: [u8; 4] = [0, 1, 0, 0];

/// A message that CDR could not write.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("CDR: {0}")]
pub struct CdrError(pub String);

/// `m` as a sample's payload or an MCAP message's data: the encapsulation header, then
/// little-endian CDR.
pub fn encode<M: RosMessage>(m: &M) -> Result<Vec<u8>, CdrError> {
    let body = cdr_encoding::to_vec::<M, LittleEndian>(m).map_err(|e| CdrError(e.to_string()))?;
    let mut out = Vec::with_capacity(4 + body.len());
    out.extend_from_slice(&CDR_LE);
    out.extend_from_slice(&body);
    Ok(out)
}

/// A payload read back (`None`: not little-endian CDR of `M`).
pub fn decode<M: RosMessage>(bytes: &[u8]) -> Option<M> {
    let body = bytes.strip_prefix(&CDR_LE[..2])?.get(2..)?;
    cdr_encoding::from_bytes::<M, LittleEndian>(body)
        .ok()
        .map(|(m, _)| m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use msgs::{Covariance, Odometry};

    #[test]
    fn an_odometry_round_trips_with_its_fixed_size_covariances() {
        let mut m = Odometry {
            child_frame_id: "base_link".into(),
            ..Odometry::default()
        };
        m.pose.covariance = Covariance(std::array::from_fn(|i| i as f64));
        m.twist.twist.linear.x = 0.5;
        let bytes = encode(&m).unwrap();
        // header (stamp 8, frame "" 4+1 → 16 with padding), child frame 4+10, 7 + 36 doubles,
        // 6 + 36 doubles: no length before either array
        assert_eq!(decode::<Odometry>(&bytes), Some(m));
        assert!(bytes.len() < 4 + 40 + 8 * (7 + 36 + 6 + 36) + 8);
    }
}
