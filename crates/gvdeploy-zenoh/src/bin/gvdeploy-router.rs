//! `gvdeploy-router --listen EP... --keys DIR [--acl FILE]`: the Zenoh router of a fleet, in a
//! process of its own (what `gvdeploy run --transport zenoh` starts: no separate daemon to
//! install). Multicast scouting off, listening exactly where told; mutual TLS with the fleet's
//! `router` certificate (plain TCP only with `--insecure`), and with `--acl` Zenoh's access
//! control on what each member may say ([`gvdeploy_zenoh::acl`]). Prints `ready` once it
//! listens, then routes until it is killed (with `--until-stdin-closes`, also until its
//! standard input closes: the launcher's way to stop it).
//!
//! Exit codes: 0 stopped, 2 bad input, 4 zenoh failed.

#![warn(missing_docs)]

use gvdeploy_zenoh::tls::Identity;
use gvdeploy_zenoh::{session_config, LinkSecurity, Mode};
use std::io::{Read, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use zenoh::Wait;

/// The Zenoh router of a gvdeploy fleet (multicast scouting off; it listens only where told).
/// It prints `ready` once it listens. Exit codes: 0 stopped, 2 bad input, 4 zenoh failed.
#[derive(Debug, clap::Parser)]
#[command(name = "gvdeploy-router", version)]
struct Args {
    /// An endpoint to listen on, e.g. quic/127.0.0.1:7447 (repeatable; at least one).
    #[arg(long, required = true)]
    listen: Vec<String>,
    /// The fleet's keys (gvdeploy fleet-keys): mutual TLS with router.crt; only sessions whose
    /// certificate the fleet's authority (ca.crt) signed may connect.
    #[arg(long, value_name = "DIR")]
    keys: Option<PathBuf>,
    /// Plain TCP: anyone who reaches the endpoint may join. Only on a network you trust.
    #[arg(long)]
    insecure: bool,
    /// Zenoh access control (JSON, the `access_control` section `gvdeploy fleet-keys --fleet`
    /// writes as acl.json): who may say what, by certificate name. Needs --keys.
    #[arg(long, value_name = "FILE")]
    acl: Option<PathBuf>,
    /// Also stop when standard input closes.
    #[arg(long)]
    until_stdin_closes: bool,
}

fn config(a: &Args) -> Result<zenoh::Config, String> {
    let security = match (&a.keys, a.insecure) {
        (_, true) if a.acl.is_some() => {
            return Err("--acl needs mutual TLS (--keys DIR): its subjects are certificate names, which plain TCP does not have".into())
        }
        (_, true) => LinkSecurity::Insecure,
        (Some(dir), false) => gvdeploy_zenoh::tls::TlsFiles::find(dir, Identity::Router)
            .map(LinkSecurity::Tls)
            .map_err(|e| e.to_string())?,
        (None, false) => return Err("links are mutual TLS: give --keys DIR (made by gvdeploy fleet-keys), or --insecure for plain TCP on a network you trust".into()),
    };
    let acl = match &a.acl {
        None => None,
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
            let v: serde_json::Value = serde_json::from_str(&text)
                .map_err(|e| format!("{}: not JSON: {e}", p.display()))?;
            Some(v)
        }
    };
    session_config(Mode::Router, &a.listen, &[], &security, acl.as_ref()).map_err(|e| e.to_string())
}

fn main() -> ExitCode {
    gvdeploy_zenoh::init_log();
    let args = match gvdeploy_fleet::command_line::parse_or_exit::<Args>("gvdeploy-router") {
        Ok(a) => a,
        Err(code) => return code,
    };
    let config = match config(&args) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("gvdeploy-router: error: {e}");
            return ExitCode::from(2);
        }
    };
    let session = match zenoh::open(config).wait() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("gvdeploy-router: error: zenoh: {e}");
            return ExitCode::from(4);
        }
    };
    println!("ready");
    let _ = std::io::stdout().flush();
    if !args.until_stdin_closes {
        loop {
            std::thread::park();
        }
    }
    // route until the launcher closes our standard input (or kills us)
    let mut sink = [0u8; 64];
    while let Ok(n) = std::io::stdin().read(&mut sink) {
        if n == 0 {
            break;
        }
    }
    drop(session);
    ExitCode::SUCCESS
}
