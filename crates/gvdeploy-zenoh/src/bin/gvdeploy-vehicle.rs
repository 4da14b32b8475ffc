//! `gvdeploy-vehicle FILE --id N [--connect EP]... [--listen EP]... [--out DIR]` (or `--options
//! FILE`, the same options as one JSON document): agent N's
//! vehicle in a process of its own, over ROS 2 ([`gvdeploy_zenoh::vehicle`]). `gvdeploy
//! vehicle` runs this binary; `gvdeploy run --transport ros2` starts one per agent.
//!
//! Exit codes: 0 done, 2 bad input, 4 the transport or the record failed.

#![warn(missing_docs)]

use gvdeploy_fleet::options::{start_time, IoArg, VehicleArgs};
use gvdeploy_zenoh::agent::{AgentError, ProcessOptions};
use gvdeploy_zenoh::ros2::io::RosPlace;
use gvdeploy_zenoh::tls::Identity;
use gvdeploy_zenoh::vehicle::{run_vehicle, Px4Place, VehicleOptions, VehicleProtocol};
use std::process::ExitCode;
use std::time::Duration;

fn options(a: VehicleArgs) -> Result<VehicleOptions, AgentError> {
    a.validate()
        .map_err(|e| AgentError::Options(e.to_string()))?;
    let n = a.process.id;
    let process = ProcessOptions::resolve(a.process, Identity::Vehicle)?;
    Ok(VehicleOptions {
        process,
        clock: a.clock.into(),
        start: start_time(a.start_ns),
        join: Duration::from_millis(a.join_ms),
        link: match a.io {
            IoArg::Px4 => VehicleProtocol::Px4(Px4Place {
                domain: a.ros.ros_domain,
                namespace: a.px4.namespace(n),
                origin: gvdeploy::geometry::Vec2::from(a.px4.origin()),
                system_id: (100 + n % 156) as u8,
            }),
            _ => VehicleProtocol::Ros2(RosPlace {
                domain: a.ros.ros_domain,
                namespace: a.ros.ros_namespace,
            }),
        },
        silent_at: a.silent_at,
        hold_at: a.hold_at,
    })
}

fn main() -> ExitCode {
    gvdeploy_zenoh::init_log();
    let args =
        match gvdeploy_fleet::command_line::options_or_exit::<VehicleArgs>("gvdeploy-vehicle") {
            Ok(a) => a,
            Err(code) => return code,
        };
    let result = options(args).and_then(|o| run_vehicle(&o));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("gvdeploy-vehicle: error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
