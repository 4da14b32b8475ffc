//! The subcommands: each parses its arguments, calls the library and writes what it computed.

pub mod cells;
pub mod design;
pub mod merge;
pub mod replay;
pub mod run;
pub mod scenario_cmd;
pub mod sweep;
