//! `gvdeploy-agent FILE --id N --fleet HEX [--connect EP]... [--listen EP]... [--out DIR]` (or
//! `--options FILE`, the same options as one JSON document): one
//! agent of a scenario in a process of its own, over Zenoh ([`gvdeploy_zenoh::agent`]). `gvdeploy
//! agent` runs this binary; `gvdeploy run --transport zenoh` starts one per agent.
//!
//! Exit codes: 0 done, 2 bad input, 4 the transport or the record failed.

#![warn(missing_docs)]

use gvdeploy_fleet::options::{start_time, AgentArgs, IoArg};
use gvdeploy_zenoh::agent::{run_agent, AgentError, AgentOptions, ProcessOptions, VehicleIo};
use gvdeploy_zenoh::ros2::io::RosPlace;
use gvdeploy_zenoh::tls::Identity;
use std::process::ExitCode;
use std::time::Duration;

fn options(a: AgentArgs) -> Result<AgentOptions, AgentError> {
    a.validate()
        .map_err(|e| AgentError::Options(e.to_string()))?;
    let n = a.process.id;
    let process = ProcessOptions::resolve(a.process, Identity::Agent)?;
    Ok(AgentOptions {
        process,
        fleet: a.fleet,
        clock: a.clock.into(),
        deadline: Duration::from_millis(a.deadline_ms),
        max_stale: a.max_stale,
        join: Duration::from_millis(a.join_ms),
        start: start_time(a.start_ns),
        // the mute's times become steps with the scenario's period (run_agent)
        faults: a.link.faults(1.0),
        mute: a.link.mute,
        hold_steps: a.link.hold_steps,
        ack_steps: a.link.ack_steps,
        leash: a.link.leash,
        halt_at: a.halt_at,
        io: match a.io {
            IoArg::Sim => VehicleIo::Sim,
            IoArg::Ros2 => VehicleIo::Ros2 {
                place: RosPlace {
                    domain: a.ros.ros_domain,
                    namespace: a.ros.ros_namespace,
                },
                pose_timeout: a.pose_timeout_ms.map(Duration::from_millis),
            },
            IoArg::Px4 => VehicleIo::Px4 {
                domain: a.ros.ros_domain,
                namespace: a.px4.namespace(n),
                origin: gvdeploy::geometry::Vec2::from(a.px4.origin()),
                pose_timeout: a.pose_timeout_ms.map(Duration::from_millis),
            },
        },
    })
}

fn main() -> ExitCode {
    // zenoh's own warnings and errors (more with RUST_LOG) go to the agent's log
    gvdeploy_zenoh::init_log();
    let args = match gvdeploy_fleet::command_line::options_or_exit::<AgentArgs>("gvdeploy-agent") {
        Ok(a) => a,
        Err(code) => return code,
    };
    let result = options(args).and_then(|o| run_agent(&o));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("gvdeploy-agent: error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
