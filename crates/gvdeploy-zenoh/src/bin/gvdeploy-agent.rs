//! `gvdeploy-agent FILE --id N --fleet HEX [--connect EP]... [--listen EP]... [--out DIR]`: one
//! agent of a scenario in a process of its own, over Zenoh ([`gvdeploy_zenoh::agent`]). `gvdeploy
//! agent` runs this binary; `gvdeploy run --transport zenoh` starts one per agent.
//!
//! Exit codes: 0 done, 2 bad input, 4 the transport or the record failed.

use clap::Parser;
use gvdeploy_zenoh::agent::{run_agent, AgentError, AgentOptions, Clock};
use gvdeploy_zenoh::launcher::LinkArgs;
use gvdeploy_zenoh::{LinkFaults, Mode};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, SystemTime};

/// One gvdeploy agent in a process of its own, over Zenoh (docs/protocol.md).
#[derive(Debug, Parser)]
#[command(name = "gvdeploy-agent", version)]
struct Args {
    /// The scenario file (TOML).
    file: PathBuf,
    /// The agent, from 1.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    id: u64,
    /// The fleet's id, hexadecimal: every agent of a run uses the same.
    #[arg(long, value_parser = parse_hex)]
    fleet: u64,
    /// Endpoints to listen on (tcp/ADDRESS:PORT); none by default.
    #[arg(long)]
    listen: Vec<String>,
    /// Endpoints to connect to (another agent, or a router).
    #[arg(long)]
    connect: Vec<String>,
    /// Session mode: peer (listens and connects) or client (connects to a router only).
    #[arg(long, value_enum, default_value = "peer")]
    mode: ModeArg,
    /// Where agent-N.jsonl goes.
    #[arg(long, default_value = ".")]
    out: PathBuf,
    /// lockstep (a simulation) or realtime (a wall-clock period Ts).
    #[arg(long, value_enum, default_value = "lockstep")]
    clock: ClockArg,
    /// Lockstep: how long a step waits for missing broadcasts (ms).
    #[arg(long, default_value_t = 500)]
    deadline_ms: u64,
    /// Lockstep: past the deadline, how many steps stale a live agent may be before the step
    /// waits for it (a late agent, not a lost message).
    #[arg(long, default_value_t = 2)]
    max_stale: u64,
    /// How long the agent waits for every agent to join before step 0 (ms).
    #[arg(long, default_value_t = 30_000)]
    join_ms: u64,
    /// Real time: step 0's wall-clock time (ns since the Unix epoch); default: in one second.
    #[arg(long)]
    start_ns: Option<u64>,
    /// The injected link faults and the dead-agent rule (as `gvdeploy run --transport zenoh`).
    #[command(flatten)]
    link: LinkArgs,
    /// Fault injection: once the step at this time (s) is logged, stop and wait to be killed.
    #[arg(long)]
    halt_at: Option<f64>,
}

/// The session's mode.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum ModeArg {
    /// Listens and connects.
    Peer,
    /// Connects to a router only.
    Client,
}

/// The agent's clock.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum ClockArg {
    /// Step k runs when every live agent's step-k broadcast arrived, or a deadline passed.
    Lockstep,
    /// Step k runs at wall-clock time start + k Ts.
    Realtime,
}

fn parse_hex(s: &str) -> Result<u64, String> {
    u64::from_str_radix(s, 16).map_err(|_| format!("{s:?} is not a hexadecimal fleet id"))
}

fn options(a: Args) -> Result<AgentOptions, String> {
    if !(0.0..1.0).contains(&a.link.loss) {
        return Err(format!("--loss must be in [0, 1), got {}", a.link.loss));
    }
    Ok(AgentOptions {
        file: a.file,
        id: a.id as usize - 1,
        fleet: a.fleet,
        mode: match a.mode {
            ModeArg::Peer => Mode::Peer,
            ModeArg::Client => Mode::Client,
        },
        listen: a.listen,
        connect: a.connect,
        out: a.out,
        clock: match a.clock {
            ClockArg::Lockstep => Clock::Lockstep,
            ClockArg::Realtime => Clock::RealTime,
        },
        deadline: Duration::from_millis(a.deadline_ms),
        max_stale: a.max_stale,
        join: Duration::from_millis(a.join_ms),
        start: a
            .start_ns
            .map(|ns| SystemTime::UNIX_EPOCH + Duration::from_nanos(ns)),
        faults: LinkFaults {
            loss: a.link.loss,
            delay: Duration::from_millis(a.link.delay_ms),
            jitter: Duration::from_millis(a.link.jitter_ms),
            seed: a.link.fault_seed,
        },
        hold_steps: a.link.hold_steps,
        halt_at: a.halt_at,
    })
}

fn main() -> ExitCode {
    // zenoh's own warnings and errors (more with RUST_LOG) go to the agent's log
    zenoh::init_log_from_env_or("warn");
    let args = match Args::try_parse() {
        Ok(a) => a,
        Err(e) if !e.use_stderr() => {
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            // one line: the message and what it lists, before clap's usage
            let text = e.render().to_string();
            let lines: Vec<&str> = (text.lines())
                .map(str::trim)
                .take_while(|l| !l.starts_with("Usage"))
                .filter(|l| !l.is_empty())
                .collect();
            eprintln!(
                "gvdeploy-agent: {}; see gvdeploy-agent --help",
                lines.join(" ")
            );
            return ExitCode::from(2);
        }
    };
    let result = options(args)
        .map_err(AgentError::Input)
        .and_then(|o| run_agent(&o));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("gvdeploy-agent: error: {e}");
            ExitCode::from(match e {
                AgentError::Input(_) => 2,
                AgentError::Transport(_) => 4,
            })
        }
    }
}
