//! The run's router and credentials: `gvdeploy-fleet-keys` for the fleet's keys,
//! `gvdeploy-router` with them (or plain TCP with `--insecure`).

use super::{binary, Process, TransportArgs};
use crate::fleet_error::{FleetError, Result};
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

/// Starts the router, with the run's keys in `keys`; returns it and its endpoint once it
/// listens.
pub(super) fn start_router(
    args: &TransportArgs,
    dir: &Path,
    keys: &Path,
) -> Result<(Process, String)> {
    let endpoint = match &args.router {
        Some(e) => e.clone(),
        None => {
            // QUIC listens on UDP, plain Zenoh on TCP: a port free for the protocol used
            let port = if args.insecure {
                std::net::TcpListener::bind("127.0.0.1:0").and_then(|l| l.local_addr())
            } else {
                std::net::UdpSocket::bind("127.0.0.1:0").and_then(|l| l.local_addr())
            };
            let port = port
                .map_err(FleetError::io("cannot find a free loopback port"))?
                .port();
            let scheme = if args.insecure { "tcp" } else { "quic" };
            format!("{scheme}/127.0.0.1:{port}")
        }
    };
    let log_path = dir.join("router.log");
    let log = std::fs::File::create(&log_path)
        .map_err(FleetError::io("cannot write the router's log"))?;
    let mut security: Vec<std::ffi::OsString> = vec!["--keys".into(), keys.into()];
    if args.insecure {
        security = vec!["--insecure".into()];
    } else if !args.no_acl {
        security.extend(["--acl".into(), keys.join("acl.json").into()]);
    }
    let mut child = Command::new(binary("gvdeploy-router")?)
        .args(["--listen", &endpoint, "--until-stdin-closes"])
        .args(security)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(log)
        .spawn()
        .map_err(FleetError::io("cannot start gvdeploy-router"))?;
    let out = child.stdout.take();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut line = String::new();
        if let Some(out) = out {
            let _ = BufReader::new(out).read_line(&mut line);
        }
        let _ = tx.send(line);
    });
    let mut router = Process { child, done: None };
    match rx.recv_timeout(Duration::from_secs(20)) {
        Ok(line) if line.trim() == "ready" => Ok((router, endpoint)),
        _ => {
            let _ = router.child.kill();
            let err = std::fs::read_to_string(&log_path).unwrap_or_default();
            Err(FleetError::Process(format!(
                "the router did not start on {endpoint}: {}",
                err.lines().last().unwrap_or("no message")
            )))
        }
    }
}

/// Makes a fleet's credentials for `n` agents of fleet `fleet` in `keys`
/// (`gvdeploy-fleet-keys`: certificates, signing keys, the router's acl.json).
pub(super) fn make_keys(keys: &Path, n: usize, fleet: u64) -> Result<()> {
    let made = Command::new(binary("gvdeploy-fleet-keys")?)
        .arg(keys)
        .args(["--agents", &n.to_string(), "--fleet", &format!("{fleet:x}")])
        .stdout(Stdio::null())
        .output()
        .map_err(FleetError::io("cannot run gvdeploy-fleet-keys"))?;
    if !made.status.success() {
        return Err(FleetError::Process(format!(
            "cannot make the fleet's keys: {}",
            String::from_utf8_lossy(&made.stderr).trim()
        )));
    }
    Ok(())
}
