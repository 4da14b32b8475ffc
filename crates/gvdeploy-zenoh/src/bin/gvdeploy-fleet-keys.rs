//! `gvdeploy-fleet-keys DIR --agents N [--host H]... [--fleet HEX]`: a new fleet's credentials
//! in DIR: its certificate authority (`ca.crt`, `ca.key`), one TLS certificate and key per
//! agent, vehicle, the router and an observer (`agent-N.crt`, `agent-N-tls.key`, …;
//! [`gvdeploy_zenoh::tls`]), every agent's broadcast signing key (`agent-N.key`, `fleet.pub`;
//! [`gvdeploy_zenoh::keys`]), and with `--fleet` the router's access control (`acl.json`;
//! [`gvdeploy_zenoh::acl`]). Secret files are readable by their owner only. Give each machine
//! `ca.crt`, `fleet.pub` and its own files only. `gvdeploy fleet-keys` runs this.
//!
//! A directory that already holds a fleet's credentials is refused (exit 2, nothing written)
//! unless `--force` says to replace them.
//!
//! Exit codes: 0 written, 2 bad input, a fleet's credentials already there, or a file that
//! cannot be written.

#![warn(missing_docs)]

use gvdeploy_fleet::options::RosArgs;
use gvdeploy_zenoh::acl::{access_control, RosKeys};
use gvdeploy_zenoh::tls::LOOPBACK_HOSTS;
use std::path::PathBuf;
use std::process::ExitCode;

/// A new fleet's credentials: a certificate authority, TLS certificates, signing keys.
#[derive(Debug, clap::Parser)]
#[command(name = "gvdeploy-fleet-keys", version)]
struct Args {
    /// The directory to write the keys into (created if missing).
    dir: PathBuf,
    /// How many agents the fleet has.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    agents: u64,
    /// A name or address the certificates hold, where a session that listens is reached
    /// (repeatable; default: localhost, 127.0.0.1 and ::1).
    #[arg(long, value_name = "HOST")]
    host: Vec<String>,
    /// How long the certificates are valid (days).
    #[arg(long, default_value_t = 365, value_parser = clap::value_parser!(i64).range(1..=36_500))]
    days: i64,
    /// The fleet's id (hexadecimal, as the agents' --fleet): also write acl.json, the access
    /// control for gvdeploy-router --acl.
    #[arg(long, value_name = "HEX", value_parser = parse_hex)]
    fleet: Option<u64>,
    /// ROS 2: domain and namespace of the fleet's topics (for acl.json).
    #[command(flatten)]
    ros: RosArgs,
    /// Replace the credentials of a fleet already in DIR: a new authority, so that every
    /// certificate and key already handed out stops working.
    #[arg(long)]
    force: bool,
}

/// The files whose presence says that DIR already holds a fleet's credentials.
const FLEET_FILES: [&str; 3] = ["ca.crt", "ca.key", "fleet.pub"];

fn parse_hex(s: &str) -> Result<u64, String> {
    u64::from_str_radix(s, 16).map_err(|_| format!("{s:?} is not a hexadecimal fleet id"))
}

fn write(args: &Args) -> Result<String, String> {
    let held = FLEET_FILES.iter().find(|f| args.dir.join(f).exists());
    if let (Some(f), false) = (held, args.force) {
        return Err(format!(
            "{} already holds a fleet's credentials ({f}): a new authority would invalidate every certificate and key handed out from it; allowed: a new or empty directory, or --force to replace them",
            args.dir.display()
        ));
    }
    let n = args.agents as usize;
    let hosts: Vec<String> = if args.host.is_empty() {
        LOOPBACK_HOSTS.iter().map(|h| h.to_string()).collect()
    } else {
        args.host.clone()
    };
    gvdeploy_zenoh::tls::generate(&args.dir, n, &hosts, args.days).map_err(|e| e.to_string())?;
    gvdeploy_zenoh::keys::generate(&args.dir, n).map_err(|e| e.to_string())?;
    let mut what = format!(
        "wrote the fleet's authority, {n} agent and {n} vehicle certificates, the router's and an observer's (for {}), {n} signing keys and fleet.pub",
        hosts.join(", ")
    );
    if let Some(fleet) = args.fleet {
        let ros = RosKeys {
            domain: args.ros.ros_domain,
            namespace: args.ros.ros_namespace.clone(),
        };
        let acl = access_control(fleet, n, &ros);
        let path = args.dir.join("acl.json");
        std::fs::write(&path, format!("{acl:#}\n"))
            .map_err(|e| format!("{}: {e}", path.display()))?;
        what.push_str(" and acl.json");
    }
    Ok(format!("{what} to {}", args.dir.display()))
}

fn main() -> ExitCode {
    let args = match gvdeploy_fleet::command_line::parse_or_exit::<Args>("gvdeploy-fleet-keys") {
        Ok(a) => a,
        Err(code) => return code,
    };
    match write(&args) {
        Ok(what) => {
            println!("{what}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("gvdeploy-fleet-keys: error: {e}");
            ExitCode::from(2)
        }
    }
}
