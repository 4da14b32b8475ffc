//! One agent per process: the paper's fleet, on the integrator and on quadrotors, four
//! `gvdeploy-agent` peer processes in lockstep over the bus on loopback (inside a private
//! network namespace in CI), against the in-process run of the same file: every real position
//! at every step equal to the last bit. The quadrotors run secured (mutual TLS over QUIC, each
//! listening peer enforcing the fleet's access control, signed broadcasts), the point masses
//! over plain TCP (`--insecure`).

use gvdeploy::geometry::Vec2;
use gvdeploy::plant::Plant;
use gvdeploy::sim::Simulation;
use gvdeploy_zenoh::free_loopback_port;
use std::process::Command;
use std::time::{Duration, Instant};

/// Every real position at every step of an in-process run.
fn record<P: Plant>(mut sim: Simulation<P>) -> Vec<Vec<Vec2>> {
    let mut real = Vec::new();
    while !sim.finished() {
        real.push(sim.step().agents.iter().map(|a| a.real).collect());
    }
    real
}

#[test]
fn four_point_mass_processes_in_lockstep_equal_the_in_process_run() {
    lockstep_equals_in_process("integrator", "a5", 6.0, false);
}

#[test]
fn four_quadrotor_processes_in_lockstep_equal_the_in_process_run() {
    // the paper's whole run: 30 s, agent 4's fault at 13 s
    lockstep_equals_in_process("quadrotor", "a6", 30.0, true);
}

/// A loopback endpoint on a free port: QUIC (UDP) when secure, else TCP.
fn endpoint(secure: bool) -> String {
    if secure {
        let port = std::net::UdpSocket::bind("127.0.0.1:0")
            .and_then(|s| s.local_addr())
            .unwrap()
            .port();
        format!("quic/127.0.0.1:{port}")
    } else {
        format!("tcp/127.0.0.1:{}", free_loopback_port().unwrap())
    }
}

fn lockstep_equals_in_process(plant: &str, fleet: &str, duration: f64, secure: bool) {
    let dir = std::env::temp_dir().join(format!("gvdeploy-agents-{}-{plant}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("paper.toml");
    std::fs::write(
        &file,
        // the paper's tuning: declared on quadrotors
        format!("duration = {duration:?}\n[controller]\nguarantee = \"declared\"\n[plant]\nkind = \"{plant}\"\n"),
    )
    .unwrap();
    let keys = dir.join("keys");
    if secure {
        let hosts = ["127.0.0.1".to_string()];
        gvdeploy_zenoh::tls::generate(&keys, 4, &hosts, 1).unwrap();
        gvdeploy_zenoh::keys::generate(&keys, 4).unwrap();
    }
    let hub = endpoint(secure);
    let mut children = Vec::new();
    for id in 1..=4 {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_gvdeploy-agent"));
        cmd.arg(&file)
            .args(["--id", &id.to_string(), "--fleet", fleet]);
        cmd.arg("--out").arg(&dir);
        if secure {
            cmd.arg("--keys").arg(&keys);
        } else {
            cmd.arg("--insecure");
        }
        if id == 1 {
            cmd.args(["--listen", &hub]);
        } else {
            let own = endpoint(secure);
            cmd.args(["--listen", &own, "--connect", &hub]);
        }
        children.push(cmd.spawn().unwrap());
    }
    let started = Instant::now();
    for mut c in children {
        loop {
            if let Some(status) = c.try_wait().unwrap() {
                assert!(status.success(), "{status}");
                break;
            }
            if started.elapsed() > Duration::from_secs(120) {
                let _ = c.kill();
                panic!("an agent process did not finish");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }
    // the in-process run of the same file
    let loaded = gvdeploy_scenario::load(&file).unwrap();
    let plan = loaded.plan().unwrap();
    let real = record(Simulation::flown(plan, |_| 0).unwrap());
    for id in 1..=4 {
        let path = gvdeploy_scenario::record::agent_record_path(&dir, id);
        let rows = gvdeploy_scenario::record::read_agent_record(&path).unwrap();
        assert_eq!(rows.len(), real.len(), "agent {id}");
        for (k, row) in rows.iter().enumerate() {
            let x = Vec2::new(row.real[0], row.real[1]);
            assert!(
                x == real[k][id - 1],
                "agent {id}, step {k}: {x:?} vs {:?}",
                real[k][id - 1]
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// An agent whose endpoint reaches nobody says so, naming the endpoint, and exits with the
/// transport's code 4 once its join time is up (it waited for members, then stepped alone on its
/// neighbours' starts, saying nothing).
#[test]
fn an_agent_that_reaches_nobody_says_where_it_looked_and_exits_4() {
    let end = format!("tcp/127.0.0.1:{}", free_loopback_port().unwrap());
    let paper = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/paper.toml");
    for mode in ["client", "peer"] {
        let t = Instant::now();
        let out = Command::new(env!("CARGO_BIN_EXE_gvdeploy-agent"))
            .arg(&paper)
            .args([
                "--id",
                "1",
                "--fleet",
                "e1",
                "--insecure",
                "--join-ms",
                "1500",
            ])
            .args(["--mode", mode, "--connect", &end])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(4), "{mode}: {err}");
        assert!(
            err.contains(&format!("nothing answered at {end} (")),
            "{mode}: {err}"
        );
        assert!(
            !err.contains("zenoh::net") && !err.contains(".rs:"),
            "{mode}: {err}"
        );
        assert!(
            t.elapsed() < Duration::from_secs(20),
            "{mode}: {:?}",
            t.elapsed()
        );
    }
}
