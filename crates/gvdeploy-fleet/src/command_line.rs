//! The command lines of the fleet's binaries (feature `clap`): a clap error as one line, and a
//! process's options from its command line or from the JSON document `--options FILE`.

use std::path::Path;

/// A command-line error in one line: clap's message and what it lists, before its usage.
pub fn one_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let lines: Vec<&str> = (text.lines())
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage"))
        .filter(|l| !l.is_empty() && !l.starts_with("For more information"))
        .collect();
    lines.join(" ")
}

/// The command line of binary `bin` parsed, or the exit code to leave with: 0 after `--help`
/// or `--version`, 2 after a one-line error naming what is wrong.
pub fn parse_or_exit<T: clap::Parser>(bin: &str) -> Result<T, std::process::ExitCode> {
    T::try_parse().map_err(|e| {
        if e.use_stderr() {
            eprintln!("{bin}: {}; see {bin} --help", one_line(&e));
            std::process::ExitCode::from(2)
        } else {
            let _ = e.print();
            std::process::ExitCode::SUCCESS
        }
    })
}

/// The options of binary `bin`: the JSON document of `--options FILE` (given alone), else its
/// command line ([`parse_or_exit`]); or the exit code to leave with (2 after a one-line error).
pub fn options_or_exit<T>(bin: &str) -> Result<T, std::process::ExitCode>
where
    T: clap::Parser + serde::de::DeserializeOwned,
{
    let argv: Vec<std::ffi::OsString> = std::env::args_os().collect();
    match argv.as_slice() {
        [_, flag, path] if flag == "--options" => {
            let path = Path::new(path);
            let text = std::fs::read_to_string(path).map_err(|e| e.to_string());
            text.and_then(|t| serde_json::from_str(&t).map_err(|e| e.to_string()))
                .map_err(|e| {
                    eprintln!("{bin}: --options {}: {e}", path.display());
                    std::process::ExitCode::from(2)
                })
        }
        _ => parse_or_exit(bin),
    }
}
