//! # gvdeploy-zenoh
//!
//! gvdeploy's agents as separate processes over Zenoh (`docs/protocol.md`): each agent
//! publishes its [`Message`](gvdeploy::protocol::Message) (its bytes: [`wire`]) under
//! `gvdeploy/<fleet>/broadcast/<id>` every control step, hears the others' through one
//! subscription, and declares its membership with a liveliness token under
//! `gvdeploy/<fleet>/alive/<id>`. Messages of another fleet or protocol version, of unknown
//! senders or with broken numbers are counted and dropped, never used. [`agent`] runs one agent
//! of a scenario on this bus (the `gvdeploy-agent` binary); `gvdeploy-router` hosts the router
//! that `gvdeploy run --transport zenoh` starts ([`launcher`], whose records [`merge`] reads
//! back). Without the default feature `bus` the crate is the launcher and the merge only, with
//! no Zenoh: what the command line links.
//!
//! **Network hygiene**: every session has multicast scouting off and its listen endpoints set
//! explicitly ([`session_config`]); the launcher listens on loopback only, on a port the
//! operating system chose.

#![warn(missing_docs)]

pub mod acl;
#[cfg(feature = "bus")]
pub mod agent;
pub mod args;
#[cfg(feature = "bus")]
mod bus;
pub mod fleet_error;
#[cfg(feature = "bus")]
pub mod keys;
pub mod launcher;
pub mod link_args;
pub mod merge;
#[cfg(feature = "bus")]
pub mod ros2;
#[cfg(feature = "bus")]
pub mod tls;
#[cfg(feature = "bus")]
pub mod vehicle;
pub mod window;
pub mod wire;

#[cfg(feature = "bus")]
mod session;

#[cfg(feature = "bus")]
pub use bus::*;
#[cfg(feature = "bus")]
pub use session::*;
