//! # gvdeploy-zenoh
//!
//! gvdeploy's agents as separate processes over Zenoh (`docs/protocol.md`): each agent
//! publishes its [`Message`](gvdeploy::protocol::Message) (its bytes: [`wire`]) under
//! `gvdeploy/<fleet>/broadcast/<id>` every control step, hears the others' through one
//! subscription, and declares its membership with a liveliness token under
//! `gvdeploy/<fleet>/alive/<id>`. Messages of another fleet or protocol version, of unknown
//! senders or with broken numbers are counted and dropped, never used. [`agent`] runs one agent
//! of a scenario on this bus (the `gvdeploy-agent` binary); `gvdeploy-router` hosts the router
//! that `gvdeploy run --transport zenoh` starts. The launcher of such a run, the merge of its
//! records and the processes' options are the fleet runtime, `gvdeploy-fleet`, which the
//! command line links without Zenoh.
//!
//! **Network hygiene**: every session has multicast scouting off and its listen endpoints set
//! explicitly ([`session_config`]); the launcher listens on loopback only, on a port the
//! operating system chose.

#![warn(missing_docs)]

pub mod acl;
pub mod agent;
mod bus;
pub mod keys;
pub mod tls;
pub mod vehicle;
mod wall;
pub mod wire;

mod session;

pub use bus::*;
/// ROS 2 over Zenoh (`gvdeploy-ros2` with its `zenoh` feature): messages, nodes, topics.
pub use gvdeploy_ros2 as ros2;
pub use session::*;
