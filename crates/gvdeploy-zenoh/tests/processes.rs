//! One agent per process: the paper's fleet on the integrator, four `gvdeploy-agent` processes
//! in lockstep over the bus on loopback (inside a private network namespace in CI), against the
//! in-process run of the same file: every real position at every step equal to the last bit.

use gvdeploy::geometry::Vec2;
use gvdeploy::plant::PointMass;
use gvdeploy::sim::Simulation;
use gvdeploy_zenoh::free_loopback_port;
use std::process::Command;
use std::time::{Duration, Instant};

#[test]
fn four_agent_processes_in_lockstep_equal_the_in_process_run() {
    let dir = std::env::temp_dir().join(format!("gvdeploy-agents-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("paper.toml");
    std::fs::write(&file, "duration = 6.0\n[plant]\nkind = \"integrator\"\n").unwrap();
    let hub = format!("tcp/127.0.0.1:{}", free_loopback_port().unwrap());
    let mut children = Vec::new();
    for id in 1..=4 {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_gvdeploy-agent"));
        cmd.arg(&file)
            .args(["--id", &id.to_string(), "--fleet", "a5"]);
        cmd.arg("--out").arg(&dir);
        if id == 1 {
            cmd.args(["--listen", &hub]);
        } else {
            let own = format!("tcp/127.0.0.1:{}", free_loopback_port().unwrap());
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
    let plan = loaded.validate().unwrap();
    let mut sim = Simulation::from_plan(loaded.scenario.clone(), plan, PointMass::new).unwrap();
    let mut real: Vec<Vec<Vec2>> = Vec::new();
    while !sim.finished() {
        real.push(sim.step().agents.iter().map(|a| a.real).collect());
    }
    for id in 1..=4 {
        let text = std::fs::read_to_string(dir.join(format!("agent-{id}.csv"))).unwrap();
        let rows: Vec<Vec<f64>> = (text.lines().skip(1))
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), real.len(), "agent {id}");
        for (k, row) in rows.iter().enumerate() {
            let x = Vec2::new(row[2], row[3]);
            assert!(
                x == real[k][id - 1],
                "agent {id}, step {k}: {x:?} vs {:?}",
                real[k][id - 1]
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
