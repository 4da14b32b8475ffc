//! ROS 2 over Zenoh without ROS: nodes, publishers and subscriptions that follow rmw_zenoh's
//! conventions ([`names`]), so that `ros2 topic list`, `ros2 topic echo`, rviz2 and rosbag2 on a
//! machine with `RMW_IMPLEMENTATION=rmw_zenoh_cpp` see them as ROS 2 entities, with no bridge
//! and no ROS installation here. Messages are ROS 2 Jazzy's ([`msgs`]), written as CDR by
//! `cdr-encoding` and named by their REP-2011 type hashes ([`type_hash`]). [`io`] is what an
//! agent and a vehicle say to each other on it (docs/protocol.md, "ROS 2").

pub mod io;
pub mod names;
pub mod node;

pub use gvdeploy_ros2::{decode, definitions, encode, msgs, type_hash};
pub use node::{RosError, RosNode, RosPublisher, RosSubscriber};
