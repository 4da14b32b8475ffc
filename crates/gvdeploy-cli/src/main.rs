//! `gvdeploy`: the command line over the `gvdeploy` library. A thin shell: it parses arguments,
//! reads files into the library's types, lets the library validate and compute, shows its typed
//! errors as one line naming the file and key, and writes the results.

#![warn(missing_docs)]

mod commands;
mod figures;
mod outputs;

use clap::{Parser, Subcommand};
use commands::{cells, design, merge, replay, run, scenario_cmd, sweep};
use outputs::summary;
use std::process::ExitCode;

/// Guaranteed Voronoi-based deployment of multi-agent systems under uncertain measurements.
#[derive(Debug, Parser)]
#[command(
    name = "gvdeploy",
    version,
    about = "Guaranteed Voronoi-based deployment of multi-agent systems under uncertain measurements (after Chevet, Stoica Maniu, Vlad, Zhang, ECC 2019)",
    long_about = None
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Guaranteed Voronoi cells and Chebyshev centres of a fleet of uncertain rectangles.
    Cells(cells::CellsArgs),
    /// One agent's tube (the paper's data, or a scenario's with --scenario): gains, invariant sets, tightened constraints.
    ///
    /// The tube gain K comes from LMIs over the workspace's edges (about its Chebyshev centre)
    /// and the velocity box v_max, so it depends on the workspace's shape as well as on the
    /// rectangle: the paper's 10 × 10 m square gives K = diag(-4.68, -4.68), a 12 × 8 m
    /// rectangle K = diag(-4.50, -4.76).
    Design(design::DesignArgs),
    /// Simulate a scenario (default: the paper's) and write steps, summary, trajectories, figures.
    Run(Box<run::RunArgs>),
    /// A Monte-Carlo campaign on a scenario: seeds and `[sweep]` draws, in parallel; exit 3 if a
    /// run was unsafe.
    Sweep(sweep::SweepArgs),
    /// Check a scenario file: every key, every agent's tube design, the start's feasibility.
    Validate(scenario_cmd::ValidateArgs),
    /// Write the paper's scenario as a commented file to edit.
    Init(scenario_cmd::InitArgs),
    /// Write one self-contained HTML page that replays a run's output directory.
    Replay(replay::ReplayArgs),
    /// Merge the records of agent processes started by hand (DIR/agent-N.jsonl) into a run's
    /// outputs: summary, steps, positions, figures (the merge of `run --transport zenoh`).
    Merge(merge::MergeArgs),
    /// One agent of a scenario in a process of its own, over Zenoh (runs gvdeploy-agent; see
    /// `gvdeploy agent --help` and docs/protocol.md).
    #[command(disable_help_flag = true)]
    Agent(PassArgs),
    /// One agent's vehicle (plant and sensor) in a process of its own, over ROS 2 topics (runs
    /// gvdeploy-vehicle; see `gvdeploy vehicle --help` and docs/protocol.md).
    #[command(disable_help_flag = true)]
    Vehicle(PassArgs),
    /// A new fleet's credentials (authority, TLS certificates, signing keys): DIR --agents N
    /// (runs gvdeploy-fleet-keys; docs/protocol.md).
    #[command(disable_help_flag = true)]
    FleetKeys(PassArgs),
}

#[derive(Debug, clap::Args)]
struct PassArgs {
    /// The arguments of gvdeploy-agent (FILE --id N --fleet HEX [--io ros2] ...) or
    /// gvdeploy-vehicle (FILE --id N ...).
    #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
    args: Vec<String>,
}

/// `gvdeploy agent …` and `gvdeploy vehicle …`: runs `gvdeploy-agent …` or
/// `gvdeploy-vehicle …` (the Zenoh crate's binaries, so that this one does not link Zenoh) and
/// exits with its code.
fn pass_to(name: &str, args: &PassArgs) -> ExitCode {
    let bin = match gvdeploy_fleet::launcher::binary(name) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("gvdeploy: error: {e}");
            return ExitCode::from(2);
        }
    };
    match std::process::Command::new(bin).args(&args.args).status() {
        Ok(s) => ExitCode::from(s.code().map_or(4, |c| c.clamp(0, 255) as u8)),
        Err(e) => {
            eprintln!("gvdeploy: error: cannot run {name}: {e}");
            ExitCode::from(2)
        }
    }
}

/// Restarts this process with `OPENBLAS_NUM_THREADS=1` unless it is set: OpenBLAS starts its
/// threads when it is loaded, before `main`, and they spin beside the run (docs/benchmarks.md,
/// "Figures that were comments") although the library uses one thread
/// (`gvdeploy`'s `blas` module, which also makes the numbers the same for any core count). `exec`
/// keeps the process id; if it fails, the run goes on here.
#[cfg(unix)]
fn single_threaded_blas() {
    use std::os::unix::process::CommandExt;
    if std::env::var_os("OPENBLAS_NUM_THREADS").is_some() {
        return;
    }
    if let Ok(exe) = std::env::current_exe() {
        let _failed = std::process::Command::new(exe)
            .args(std::env::args_os().skip(1))
            .env("OPENBLAS_NUM_THREADS", "1")
            .exec();
    }
}

fn main() -> ExitCode {
    #[cfg(unix)]
    single_threaded_blas();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) if e.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            // `gvdeploy` alone: which commands there are, in one line
            let commands: Vec<String> = (<Cli as clap::CommandFactory>::command())
                .get_subcommands()
                .map(|c| c.get_name().to_string())
                .collect();
            eprintln!(
                "gvdeploy: error: a command is needed, one of: {}; see gvdeploy --help",
                commands.join(", ")
            );
            return ExitCode::from(2);
        }
        Err(e) => {
            eprintln!("gvdeploy: error: {}", argument_error(&e));
            return ExitCode::from(2);
        }
    };
    let json = match &cli.command {
        Command::Run(a) => a.json(),
        Command::Validate(a) => a.json(),
        Command::Sweep(a) => a.json(),
        Command::Merge(a) => a.json(),
        _ => false,
    };
    let result = match cli.command {
        Command::Cells(args) => cells::run(&args),
        Command::Design(args) => design::run(&args),
        Command::Run(args) => run::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Validate(args) => scenario_cmd::validate(&args),
        Command::Init(args) => scenario_cmd::init(&args),
        Command::Replay(args) => replay::run(&args),
        Command::Merge(args) => merge::run(&args),
        Command::Agent(args) => return pass_to("gvdeploy-agent", &args),
        Command::Vehicle(args) => return pass_to("gvdeploy-vehicle", &args),
        Command::FleetKeys(args) => return pass_to("gvdeploy-fleet-keys", &args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // one line: the context chain joined
            let msg: Vec<String> = e.chain().map(|c| c.to_string()).collect();
            let line = msg.join(": ").replace('\n', " ");
            eprintln!(
                "gvdeploy: error: {}",
                gvdeploy_scenario::text::printable(&line)
            );
            let unsafe_run = e.downcast_ref::<summary::UnsafeRun>().is_some();
            // an unsafe run's JSON is its summary, already printed
            if json && !unsafe_run {
                println!("{}", error_json(&e, &line));
            }
            ExitCode::from(if unsafe_run {
                summary::UNSAFE_EXIT_CODE
            } else {
                2
            })
        }
    }
}

/// `{"error": {"file", "line", "key", "message"}}`: the key and line where the error names one.
fn error_json(e: &anyhow::Error, line: &str) -> serde_json::Value {
    let typed = (e.chain())
        .find_map(|c| c.downcast_ref::<gvdeploy_scenario::ScenarioFileError>())
        .filter(|t| t.key.is_some());
    serde_json::json!({"error": {
        "file": typed.and_then(|t| t.file.clone()),
        "line": typed.and_then(|t| t.line),
        "key": typed.and_then(|t| t.key.clone()),
        "message": typed.map_or_else(|| line.to_string(), |t| t.what.clone()),
    }})
}

/// The argument parser's error as one line: its first line without clap's `error: ` prefix,
/// its tips ("a similar subcommand exists: 'run'"), control characters escaped, and where to
/// look for what is allowed.
fn argument_error(e: &clap::Error) -> String {
    let rendered = e.render().to_string();
    let first = rendered
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or("invalid arguments");
    let first = first.strip_prefix("error: ").unwrap_or(first);
    // "the following required arguments were not provided:" and, on the lines below, which
    let missing: Vec<&str> = match first.ends_with(':') {
        true => (rendered.lines().map(str::trim))
            .skip_while(|l| !l.ends_with(':'))
            .skip(1)
            .take_while(|l| !l.is_empty() && !l.starts_with("Usage:"))
            .collect(),
        false => Vec::new(),
    };
    let first = match missing.is_empty() {
        true => first.to_string(),
        false => format!("{} {}", first, missing.join(", ")),
    };
    let first = first.as_str();
    let tips: Vec<&str> = (rendered.lines().map(str::trim))
        .filter_map(|l| l.strip_prefix("tip: "))
        .collect();
    let tips = match tips.is_empty() {
        true => String::new(),
        false => format!(" ({})", tips.join("; ")),
    };
    // clap's "[possible values: zstd, lz4, none]": what is allowed
    let allowed = (rendered.lines().map(str::trim))
        .find_map(|l| l.strip_prefix("[possible values: "))
        .and_then(|l| l.strip_suffix(']'))
        .map_or(String::new(), |v| format!("; allowed: {v}"));
    format!(
        "{}{allowed}{tips}; see gvdeploy --help",
        gvdeploy_scenario::text::printable(first)
    )
}
