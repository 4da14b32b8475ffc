//! `gvdeploy-fleet-keys DIR --agents N`: a new fleet's signing keys in DIR (`agent-N.key`,
//! readable by its owner only, and `fleet.pub`; [`gvdeploy_zenoh::keys`]). Give agent N's
//! machine its own `agent-N.key` and everyone `fleet.pub`. `gvdeploy fleet-keys` runs this.
//!
//! Exit codes: 0 written, 2 bad input or a file that cannot be written.

#![warn(missing_docs)]

use std::path::PathBuf;
use std::process::ExitCode;

/// A new fleet's ed25519 keys, one per agent.
#[derive(Debug, clap::Parser)]
#[command(name = "gvdeploy-fleet-keys", version)]
struct Args {
    /// The directory to write the keys into (created if missing).
    dir: PathBuf,
    /// How many agents the fleet has.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    agents: u64,
}

fn main() -> ExitCode {
    let args = match gvdeploy_zenoh::args::parse_or_exit::<Args>("gvdeploy-fleet-keys") {
        Ok(a) => a,
        Err(code) => return code,
    };
    match gvdeploy_zenoh::keys::generate(&args.dir, args.agents as usize) {
        Ok(()) => {
            println!(
                "wrote {} agent keys and fleet.pub to {}",
                args.agents,
                args.dir.display()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("gvdeploy-fleet-keys: error: {e}");
            ExitCode::from(2)
        }
    }
}
