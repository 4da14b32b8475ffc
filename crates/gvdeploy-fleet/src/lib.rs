//! # gvdeploy-fleet
//!
//! The fleet runtime of a distributed run (`docs/protocol.md`), apart from the transport the
//! agents speak: the [`launcher`] of `gvdeploy run --transport zenoh|ros2` (it plans the fleet
//! once, starts a router and one process per agent and vehicle, each handed the plan and its
//! [`options`] as one document, injects the process faults), the [`merge`] of the processes'
//! records into a run's outputs, and the options every process takes ([`options`],
//! [`link_args`], [`window`]). It links no Zenoh: the processes are the `gvdeploy-zenoh`
//! binaries, found beside the running executable. With the feature `clap` the options are also
//! command lines (the command line's and the binaries'); without it, the API has no clap type.

#![warn(missing_docs)]

#[cfg(feature = "clap")]
pub mod command_line;
pub mod fleet_error;
pub mod launcher;
pub mod link_args;
pub mod merge;
mod namespace;
pub mod options;
pub mod px4_options;
pub mod window;
