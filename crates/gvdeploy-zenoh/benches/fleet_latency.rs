//! The Zenoh transport's cost: `gvdeploy run --transport zenoh` (lockstep, loopback, one router
//! and one process per agent) for fleets of 4, 16 and 64 point-mass agents, reporting the
//! fleet's wall time per control step (median and 99th percentile, from the agents' records:
//! the latest end of each step over the fleet), and the wall time of the paper's 30 s quadrotor
//! run in lockstep next to the in-process run; each with security on (the default: mutual TLS
//! over QUIC, the router's access control, signed broadcasts) and off (`--insecure`: plain TCP,
//! unsigned). Not criterion: each sample is a fleet of
//! processes. Needs the release binaries: `cargo build --release -p gvdeploy-cli -p
//! gvdeploy-zenoh`, then `cargo bench -p gvdeploy-zenoh --bench fleet_latency`.

use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

fn bin(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_BIN_EXE_gvdeploy-agent"))
        .parent()
        .map(PathBuf::from)
        .unwrap_or_default();
    let p = dir.join(name);
    assert!(
        p.is_file(),
        "{} missing: cargo build --release -p gvdeploy-cli",
        p.display()
    );
    p
}

/// Runs `gvdeploy run` with `args`; returns the summary and the wall time (s).
fn run(args: &[&str], out: &std::path::Path) -> (serde_json::Value, f64) {
    let started = Instant::now();
    let o = Command::new(bin("gvdeploy"))
        .arg("run")
        .args(args)
        .arg("--out")
        .arg(out)
        .args(["--quiet", "--json"])
        .env(
            "GVDEPLOY_BIN_DIR",
            bin("gvdeploy-agent").parent().unwrap_or(out),
        )
        .output()
        .expect("gvdeploy runs");
    let wall = started.elapsed().as_secs_f64();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (serde_json::from_slice(&o.stdout).expect("a summary"), wall)
}

fn main() {
    let dir = std::env::temp_dir().join(format!("gvdeploy-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let out = dir.join("out");
    println!("fleet over Zenoh (lockstep, loopback), point masses, 10 s = 51 control steps");
    println!(
        "agents  security  step median [ms]  step p99 [ms]  run wall [s]  in-process wall [s]"
    );
    let modes: [(&str, &[&str]); 2] = [("on", &[]), ("off", &["--insecure"])];
    for n in [4usize, 16, 64] {
        let side = 4.0 * (n as f64).sqrt().ceil();
        let file = dir.join(format!("fleet{n}.toml"));
        let text = format!(
            "duration = 10.0\nseed = 3\n[workspace]\nvertices = [[0.0, 0.0], [{side}, 0.0], [{side}, {side}], [0.0, {side}]]\n[fleet]\ncount = {n}\nhalf_extent = [0.2, 0.2]\n[controller]\ninput_change = 0.5\n[plant]\nkind = \"integrator\"\n[output]\nfigures = false\n"
        );
        std::fs::write(&file, text).expect("a scenario file");
        let f = file.to_string_lossy().to_string();
        let (_, local) = run(&[&f], &out);
        for (label, extra) in modes {
            let mut args = vec![f.as_str(), "--transport", "zenoh"];
            args.extend_from_slice(extra);
            let (s, wall) = run(&args, &out);
            let t = &s["transport"];
            println!(
                "{n:>6}  {label:>8}  {:>16.3}  {:>13.3}  {wall:>12.2}  {local:>19.3}",
                t["step_ms_median"].as_f64().unwrap_or(f64::NAN),
                t["step_ms_p99"].as_f64().unwrap_or(f64::NAN),
            );
        }
    }
    let (l, local) = run(&[], &out);
    for (label, extra) in modes {
        let mut args = vec!["--transport", "zenoh"];
        args.extend_from_slice(extra);
        let (s, wall) = run(&args, &out);
        let t = &s["transport"];
        println!(
            "the paper's 30 s quadrotor run, 4 processes in lockstep, security {label}: {wall:.2} s wall (step median {:.3} ms, p99 {:.3} ms); in process {local:.3} s; min cell margin {} vs {}",
            t["step_ms_median"].as_f64().unwrap_or(f64::NAN),
            t["step_ms_p99"].as_f64().unwrap_or(f64::NAN),
            s["min_cell_margin"],
            l["min_cell_margin"]
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
