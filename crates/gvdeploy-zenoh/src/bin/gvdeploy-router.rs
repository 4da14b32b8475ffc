//! `gvdeploy-router --listen EP...`: the Zenoh router of a fleet, in a process of its own (what
//! `gvdeploy run --transport zenoh` starts: no separate daemon to install). Multicast scouting
//! off, listening exactly where told. Prints `ready` once it listens, then routes until it is
//! killed (with `--until-stdin-closes`, also until its standard input closes: the launcher's
//! way to stop it).
//!
//! Exit codes: 0 stopped, 2 bad input, 4 zenoh failed.

#![warn(missing_docs)]

use gvdeploy_zenoh::{session_config, Mode};
use std::io::{Read, Write};
use std::process::ExitCode;
use zenoh::Wait;

const USAGE: &str =
    "usage: gvdeploy-router --listen tcp/<address>:<port>... [--until-stdin-closes]";

const HELP: &str = "The Zenoh router of a gvdeploy fleet (multicast scouting off; it listens only where told)

Options:
  --listen EP             an endpoint to listen on, e.g. tcp/127.0.0.1:7447 (repeatable; at least one)
  --until-stdin-closes    also stop when standard input closes
  -h, --help              print this help

It prints `ready` once it listens. Exit codes: 0 stopped, 2 bad input, 4 zenoh failed.";

fn main() -> ExitCode {
    zenoh::init_log_from_env_or("warn");
    let (mut listen, mut stdin) = (Vec::new(), false);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--until-stdin-closes" {
            stdin = true;
            continue;
        }
        if a == "--help" || a == "-h" {
            println!("{HELP}\n\n{USAGE}");
            return ExitCode::SUCCESS;
        }
        match (a.as_str(), args.next()) {
            ("--listen", Some(ep)) => listen.push(ep),
            _ => {
                eprintln!("gvdeploy-router: {USAGE}");
                return ExitCode::from(2);
            }
        }
    }
    if listen.is_empty() {
        eprintln!("gvdeploy-router: error: --listen is required (e.g. tcp/127.0.0.1:7447)");
        return ExitCode::from(2);
    }
    let config = match session_config(Mode::Router, &listen, &[]) {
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
    if !stdin {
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
