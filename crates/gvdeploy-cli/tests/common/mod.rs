//! What every command-line test needs: running the binary, a fresh scratch directory, the
//! examples.

#![allow(dead_code)] // each test binary uses its own share of the helpers

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// Runs `gvdeploy ARGS`.
pub fn gvdeploy(args: &[&str]) -> Output {
    gvdeploy_in(args, &[])
}

/// Runs `gvdeploy ARGS` with `env` set and no shard of a job array or Indexed Job inherited
/// (a sweep would run only that part).
pub fn gvdeploy_in(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_gvdeploy"));
    for k in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_STEP",
        "JOB_COMPLETION_INDEX",
    ] {
        cmd.env_remove(k);
    }
    cmd.envs(env.iter().copied())
        .args(args)
        .output()
        .expect("the gvdeploy binary runs")
}

/// Runs `gvdeploy ARGS` with `stdin` as its standard input: (exit code, stdout, stderr).
pub fn gvdeploy_with_input(args: &[&str], stdin: &str) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_gvdeploy"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the gvdeploy binary runs");
    // the program may exit before reading its input (bad arguments): ignore a closed pipe
    if let Some(mut pipe) = child.stdin.take() {
        let _ = pipe.write_all(stdin.as_bytes());
    }
    let out = child.wait_with_output().expect("gvdeploy finishes");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// An empty scratch directory for the test `name` (removed first if an earlier run left it).
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gvdeploy-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("a scratch directory");
    d
}

/// The repository's examples folder.
pub fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// A run's `summary.json`.
pub fn summary(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).expect("summary.json is JSON")
}

/// Runs `gvdeploy run [SCENARIO] --replay --quiet --out OUT EXTRA...` and fails the test unless
/// it succeeds.
pub fn run_with_replay(scenario: Option<&Path>, out: &Path, extra: &[&str]) {
    let mut args = vec!["run"];
    args.extend(scenario.and_then(Path::to_str));
    args.extend(["--replay", "--quiet", "--out"]);
    args.extend(out.to_str());
    args.extend_from_slice(extra);
    let o = gvdeploy(&args);
    assert!(o.status.success(), "gvdeploy {args:?}: {}", stderr(&o));
}

/// Standard error as text.
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Runs `gvdeploy ARGS`, killing it and failing the test if it runs past `limit` seconds: a
/// guard against hangs, not a timing.
pub fn gvdeploy_within(args: &[&str], limit: f64) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_gvdeploy"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the gvdeploy binary runs");
    let start = std::time::Instant::now();
    loop {
        match child.try_wait().expect("gvdeploy can be waited for") {
            Some(_) => return child.wait_with_output().expect("its output"),
            None if start.elapsed().as_secs_f64() > limit => {
                let _ = child.kill();
                panic!("gvdeploy {args:?} still running after {limit} s");
            }
            None => std::thread::sleep(std::time::Duration::from_millis(20)),
        }
    }
}
