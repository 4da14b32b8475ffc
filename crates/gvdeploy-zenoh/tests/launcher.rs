//! `gvdeploy run --transport zenoh` end to end: a router process and one agent process per
//! agent on loopback (inside a private network namespace in CI, `.ci/run`), the records merged
//! into the run's outputs, checked against the in-process run and against properties computed
//! here from the merged record (not by the library's cell code): cells pairwise disjoint at
//! every step, no violation, convergence.
//!
//! The `gvdeploy` binary comes from the command-line crate: the test command builds it first
//! (`scripts/test.sh`); it is looked for beside `gvdeploy-agent`.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn bin_dir() -> PathBuf {
    let agent = PathBuf::from(env!("CARGO_BIN_EXE_gvdeploy-agent"));
    agent.parent().unwrap().to_path_buf()
}

fn gvdeploy() -> Command {
    let exe = bin_dir().join("gvdeploy");
    assert!(
        exe.is_file(),
        "{} is missing: build the command line first (cargo build -p gvdeploy-cli, or the test command)",
        exe.display()
    );
    let mut c = Command::new(exe);
    c.env("GVDEPLOY_BIN_DIR", bin_dir());
    c
}

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gvdeploy-launch-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}

/// Runs `gvdeploy run` with `args`; returns its summary.
fn run(args: &[&str], out: &Path) -> Value {
    let o = gvdeploy()
        .arg("run")
        .args(args)
        .arg("--out")
        .arg(out)
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "gvdeploy run {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn the_papers_run_over_zenoh_in_lockstep_equals_the_in_process_run() {
    let (local, zenoh) = (out_dir("local"), out_dir("zenoh"));
    let paper = example("paper.toml");
    let paper = paper.to_str().unwrap();
    let mut a = run(&[paper], &local);
    let mut b = run(&[paper, "--transport", "zenoh"], &zenoh);
    let t = b.as_object_mut().unwrap().remove("transport").unwrap();
    assert_eq!(t["processes"], 4);
    assert_eq!(t["stale_broadcasts"], 0);
    assert_eq!(planned_once(&zenoh.join("agents"), 4), 4);
    assert_eq!(t["security"], "mutual-tls+acl+signed");
    for s in [&mut a, &mut b] {
        s.as_object_mut().unwrap().remove("wall_time_s");
    }
    // every number, every final position, to the last bit (serde_json reads floats exactly)
    assert_eq!(a, b);
    // the paper's figure; its last bits follow OpenBLAS's kernel for the CPU (gvdeploy's blas.rs)
    let margin = a["min_cell_margin"].as_f64().unwrap();
    assert!((margin - 0.6468805518).abs() < 1e-9, "{margin}");
    for f in [
        "steps.jsonl",
        "positions.csv",
        "trajectory.csv",
        "fig3.svg",
        "fig4.svg",
    ] {
        let (x, y) = (std::fs::read(local.join(f)), std::fs::read(zenoh.join(f)));
        assert!(x.unwrap() == y.unwrap(), "{f} differs");
    }
    for i in 1..=4 {
        assert!(zenoh.join(format!("agents/agent-{i}.jsonl")).is_file());
    }
    let _ = std::fs::remove_dir_all(&local);
    let _ = std::fs::remove_dir_all(&zenoh);
}

/// Obstacles come from the scenario file to every agent process: the town block over Zenoh in
/// lockstep is the in-process run, to the bit.
#[test]
fn the_town_among_its_buildings_over_zenoh_in_lockstep_equals_the_in_process_run() {
    let (local, zenoh) = (out_dir("town-local"), out_dir("town-zenoh"));
    let town = example("town.toml");
    let town = town.to_str().unwrap();
    let args = [town, "--duration", "4", "--plant", "integrator"];
    let mut a = run(&args, &local);
    let mut b = run(&[&args[..], &["--transport", "zenoh"]].concat(), &zenoh);
    assert_eq!(
        b.as_object_mut().unwrap().remove("transport").unwrap()["processes"],
        12
    );
    for s in [&mut a, &mut b] {
        s.as_object_mut().unwrap().remove("wall_time_s");
    }
    assert_eq!(a, b);
    for f in ["steps.jsonl", "positions.csv", "fig3.svg"] {
        let (x, y) = (std::fs::read(local.join(f)), std::fs::read(zenoh.join(f)));
        assert!(x.unwrap() == y.unwrap(), "{f} differs");
    }
    let _ = std::fs::remove_dir_all(&local);
    let _ = std::fs::remove_dir_all(&zenoh);
}

/// Issue 37: the centroid objective and the density come from the scenario file to every agent
/// process, and the merge reports the coverage cost: `examples/coverage.toml` over Zenoh in
/// lockstep is the in-process run, to the bit.
#[test]
fn the_coverage_example_over_zenoh_in_lockstep_equals_the_in_process_run() {
    let (local, zenoh) = (out_dir("coverage-local"), out_dir("coverage-zenoh"));
    let file = example("coverage.toml");
    let args = [file.to_str().unwrap(), "--duration", "2"];
    let mut a = run(&args, &local);
    let mut b = run(&[&args[..], &["--transport", "zenoh"]].concat(), &zenoh);
    b.as_object_mut().unwrap().remove("transport");
    for s in [&mut a, &mut b] {
        s.as_object_mut().unwrap().remove("wall_time_s");
    }
    assert!(a["coverage_cost_final"].is_f64());
    assert_eq!(a, b);
    let (x, y) = (
        std::fs::read(local.join("steps.jsonl")),
        std::fs::read(zenoh.join("steps.jsonl")),
    );
    assert!(x.unwrap() == y.unwrap(), "steps.jsonl differs");
    let _ = std::fs::remove_dir_all(&local);
    let _ = std::fs::remove_dir_all(&zenoh);
}

/// `run --transport ros2` in lockstep: each vehicle in a process of its own, its pose in and
/// its command out over ROS 2 topics; with nothing lost, the outputs are the in-process run's.
#[test]
fn the_paper_and_sixteen_agents_over_ros2_in_lockstep_equal_the_in_process_runs() {
    for (name, outputs) in [
        (
            "paper.toml",
            &["steps.jsonl", "positions.csv", "trajectory.csv", "fig3.svg"][..],
        ),
        (
            "fleet16.toml",
            &["steps.jsonl", "positions.csv", "fig3.svg"][..],
        ),
    ] {
        let (local, ros) = (
            out_dir(&format!("{name}-local")),
            out_dir(&format!("{name}-ros2")),
        );
        let file = example(name);
        let file = file.to_str().unwrap();
        let mut a = run(&[file], &local);
        let mut b = run(&[file, "--transport", "ros2"], &ros);
        let t = b.as_object_mut().unwrap().remove("transport").unwrap();
        assert_eq!(t["kind"], "ros2");
        assert_eq!(t["poses_missing"], 0);
        assert_eq!(t["stale_broadcasts"], 0);
        for s in [&mut a, &mut b] {
            s.as_object_mut().unwrap().remove("wall_time_s");
        }
        assert_eq!(a, b, "{name}");
        for f in outputs {
            let (x, y) = (std::fs::read(local.join(f)), std::fs::read(ros.join(f)));
            assert!(x.unwrap() == y.unwrap(), "{name}: {f} differs");
        }
        let n = a["agents"].as_u64().unwrap();
        for i in 1..=n {
            assert!(ros.join(format!("agents/vehicle-{i}.jsonl")).is_file());
        }
        assert_eq!(planned_once(&ros.join("agents"), n), 2 * n, "{name}");
        let _ = std::fs::remove_dir_all(&local);
        let _ = std::fs::remove_dir_all(&ros);
    }
}

/// The processes of a distributed run of `n` agents that flew the plan the launcher handed them
/// (each says on its log whether it was handed the plan or planned the fleet); none planned.
fn planned_once(dir: &Path, n: u64) -> u64 {
    let mut handed = 0;
    for who in ["agent", "vehicle"] {
        for i in 1..=n {
            let Ok(log) = std::fs::read_to_string(dir.join(format!("{who}-{i}.log"))) else {
                continue;
            };
            assert!(
                !log.contains("planned the fleet"),
                "{who} {i} planned: {log}"
            );
            handed += u64::from(log.contains("the plan handed in"));
        }
    }
    handed
}

/// The area of the intersection of two convex polygons (Sutherland–Hodgman, written here).
fn overlap(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    if a.len() < 3 || b.len() < 3 {
        return 0.0;
    }
    let mut poly: Vec<[f64; 2]> = a.to_vec();
    // orientation of b
    let area = |p: &[[f64; 2]]| {
        (0..p.len())
            .map(|i| {
                let (u, v) = (p[i], p[(i + 1) % p.len()]);
                u[0] * v[1] - v[0] * u[1]
            })
            .sum::<f64>()
            / 2.0
    };
    let sign = area(b).signum();
    for i in 0..b.len() {
        let (p, q) = (b[i], b[(i + 1) % b.len()]);
        let side =
            |x: [f64; 2]| sign * ((q[0] - p[0]) * (x[1] - p[1]) - (q[1] - p[1]) * (x[0] - p[0]));
        let mut next = Vec::new();
        for j in 0..poly.len() {
            let (u, v) = (poly[j], poly[(j + 1) % poly.len()]);
            let (su, sv) = (side(u), side(v));
            if su >= 0.0 {
                next.push(u);
            }
            if (su >= 0.0) != (sv >= 0.0) {
                let s = su / (su - sv);
                next.push([u[0] + s * (v[0] - u[0]), u[1] + s * (v[1] - u[1])]);
            }
        }
        poly = next;
        if poly.len() < 3 {
            return 0.0;
        }
    }
    area(&poly).abs()
}

fn pairs(v: &Value) -> Vec<[f64; 2]> {
    (v.as_array().unwrap().iter())
        .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
        .collect()
}

/// Checks a merged run under faults: no violation of the monitor (every real position in its
/// own cell); at every step of `steps.jsonl` the live agents' cells pairwise disjoint (computed
/// here); at the end every nominal within `centre_bar` of its Chebyshev centre.
fn check_faulted(summary: &Value, out: &Path, label: &str, centre_bar: f64) {
    assert_eq!(
        summary["safe"], true,
        "{label}: {}",
        summary["first_violation"]
    );
    assert!(
        summary["min_cell_margin"].as_f64().unwrap() > 0.0,
        "{label}"
    );
    let text = std::fs::read_to_string(out.join("steps.jsonl")).unwrap();
    let mut checked = 0;
    for line in text.lines() {
        let step: Value = serde_json::from_str(line).unwrap();
        let agents = step["agents"].as_array().unwrap();
        let cells: Vec<Vec<[f64; 2]>> = agents.iter().map(|a| pairs(&a["cell"])).collect();
        for i in 0..cells.len() {
            for j in i + 1..cells.len() {
                let o = overlap(&cells[i], &cells[j]);
                assert!(
                    o < 1e-9,
                    "{label}, t = {}: cells {i}, {j} overlap by {o}",
                    step["t"]
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 100, "{label}");
    let stale = summary["transport"]["stale_broadcasts"].as_u64().unwrap();
    assert!(
        stale > 50,
        "{label}: only {stale} stale broadcasts: were faults injected?"
    );
    // convergence, not to the lossless run's end: under loss an agent takes another path, and
    // the fleet may settle in other cells
    let mut farthest = 0.0_f64;
    for f in summary["final"].as_array().unwrap() {
        let d = f["dist_nominal_chebyshev"].as_f64().unwrap();
        assert!(
            d < centre_bar,
            "{label}: agent {}: {d} from its centre (bar {centre_bar})",
            f["id"]
        );
        farthest = farthest.max(d);
    }
    println!("{label}: safe, margin {}, farthest from its centre {farthest:.3} m, {checked} cell pairs disjoint, {stale} stale broadcasts, transport {}", summary["min_cell_margin"], summary["transport"]);
}

#[test]
fn ten_percent_loss_and_fifty_ms_jitter_keep_the_paper_and_sixteen_agents_safe() {
    let faults = [
        "--transport",
        "zenoh",
        "--loss",
        "0.1",
        "--jitter-ms",
        "50",
        "--deadline-ms",
        "150",
        "--fault-seed",
        "7",
    ];
    let paper = out_dir("paper-faults");
    let s = run(&faults, &paper);
    check_faulted(&s, &paper, "paper", 0.2);
    let fleet = example("fleet16.toml");
    let fleet = fleet.to_str().unwrap();
    let out16 = out_dir("fleet16-faults");
    // every agent flies the leash (on under injected faults): nobody brakes
    let mut args = vec![fleet];
    args.extend(faults);
    let s = run(&args, &out16);
    assert!(s["transport"]["leash_m"].as_f64().is_some_and(|m| m > 0.0));
    assert_eq!(s["transport"]["braked_steps"], 0);
    check_faulted(&s, &out16, "fleet16", 0.6);
    for d in ["paper-faults", "fleet16-faults"] {
        let _ = std::fs::remove_dir_all(out_dir(d));
    }
}

/// One protocol: `gvdeploy run --loss` in process and the same run over Zenoh in lockstep lose
/// the same broadcasts (one seeded stream per link and step) and hear the same, so every output
/// is the same to the bit but the transport's own figures (wall times, processes).
#[test]
fn lossy_runs_in_process_equal_the_lockstep_runs_over_zenoh_byte_for_byte() {
    let faults = ["--loss", "0.1", "--jitter-ms", "50", "--fault-seed", "7"];
    for (name, plant) in [("paper.toml", None), ("fleet16.toml", Some("integrator"))] {
        let file = example(name);
        let mut args = vec![file.to_str().unwrap()];
        args.extend(faults);
        if let Some(p) = plant {
            args.extend(["--plant", p]);
        }
        let (local, zenoh) = (out_dir("lossy-local"), out_dir("lossy-zenoh"));
        let mut a = run(&args, &local);
        args.extend(["--transport", "zenoh"]);
        let mut b = run(&args, &zenoh);
        let (ta, tb) = (a["transport"].clone(), b["transport"].clone());
        for key in [
            "stale_broadcasts",
            "held_broadcasts",
            "kept_cells",
            "braked_steps",
            "ack_steps",
            "leash_m",
            "loss",
            "fault_seed",
        ] {
            assert_eq!(ta[key], tb[key], "{name}: transport.{key}");
        }
        assert_eq!(ta["kind"], "local");
        assert!(
            ta["stale_broadcasts"].as_u64().unwrap() > 50,
            "{name}: {ta}"
        );
        for s in [&mut a, &mut b] {
            let o = s.as_object_mut().unwrap();
            o.remove("wall_time_s");
            o.remove("transport");
        }
        assert_eq!(a, b, "{name}: the summaries differ");
        for f in ["steps.jsonl", "positions.csv"] {
            let (x, y) = (std::fs::read(local.join(f)), std::fs::read(zenoh.join(f)));
            assert!(x.unwrap() == y.unwrap(), "{name}: {f} differs");
        }
        println!("{name} at 10 % loss: in process and over Zenoh equal; {ta}");
        let _ = std::fs::remove_dir_all(&local);
        let _ = std::fs::remove_dir_all(&zenoh);
    }
}

#[test]
fn agent_three_killed_at_ten_seconds_leaves_a_complete_record_and_a_safe_fleet() {
    let out = out_dir("kill");
    let s = run(&["--transport", "zenoh", "--kill", "3@10"], &out);
    assert_eq!(s["safe"], true, "{}", s["first_violation"]);
    let lost = &s["transport"]["lost_agents"];
    assert_eq!(lost.as_array().unwrap().len(), 1);
    assert_eq!(lost[0]["agent"], 3);
    assert_eq!(lost[0]["last_t"].as_f64().unwrap(), 10.0);
    // agent 3's record: every step up to its death, complete and in order
    let text = std::fs::read_to_string(out.join("agents/agent-3.jsonl")).unwrap();
    assert!(text.ends_with('\n'));
    let ks: Vec<u64> = (text.lines())
        .map(|l| {
            serde_json::from_str::<Value>(l).unwrap()["k"]
                .as_u64()
                .unwrap()
        })
        .collect();
    assert_eq!(ks, (0..=50).collect::<Vec<u64>>());
    // the others finished, took agent 3 stale until its death was known (a killed process closes
    // no QUIC connection: its lease, 2 s, ends it; max_stale steps meanwhile), held it from then
    // on, and reached their centres
    let t = &s["transport"];
    let (held, stale) = (
        t["held_broadcasts"].as_u64().unwrap(),
        t["stale_broadcasts"].as_u64().unwrap(),
    );
    assert!(
        held + stale >= 3 * 100 && held >= 3 * 95,
        "held {held}, stale {stale}"
    );
    for f in s["final"].as_array().unwrap() {
        if f["id"] != 3 {
            assert!(f["dist_nominal_chebyshev"].as_f64().unwrap() < 0.05, "{f}");
        }
    }
    let steps = std::fs::read_to_string(out.join("steps.jsonl")).unwrap();
    let last: Value = serde_json::from_str(steps.lines().last().unwrap()).unwrap();
    let ids: Vec<u64> = (last["agents"].as_array().unwrap().iter())
        .map(|a| a["id"].as_u64().unwrap())
        .collect();
    assert_eq!(ids, [1, 2, 4], "steps.jsonl lists the live agents");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_paused_agent_slows_the_lockstep_fleet_but_leaves_it_safe() {
    // SIGSTOP agent 2 at 4 s for 1.5 s of wall time: the others wait for it (a late agent,
    // not a lost message) instead of growing its rectangle past their cells
    let out = out_dir("pause");
    let s = run(
        &[
            "--transport",
            "zenoh",
            "--pause",
            "2@4+1.5",
            "--deadline-ms",
            "200",
        ],
        &out,
    );
    assert_eq!(s["safe"], true, "{}", s["first_violation"]);
    assert_eq!(s["transport"]["lost_agents"].as_array().unwrap().len(), 0);
    for f in s["final"].as_array().unwrap() {
        assert!(f["dist_nominal_chebyshev"].as_f64().unwrap() < 0.05, "{f}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_real_time_clock_steps_every_period() {
    let out = out_dir("realtime");
    let s = run(
        &[
            "--transport",
            "zenoh",
            "--clock",
            "realtime",
            "--duration",
            "3",
        ],
        &out,
    );
    assert_eq!(s["safe"], true, "{}", s["first_violation"]);
    let t = &s["transport"];
    let median = t["step_ms_median"].as_f64().unwrap();
    assert!(
        (180.0..220.0).contains(&median),
        "a step every {median} ms, Ts = 200 ms"
    );
    assert_eq!(t["clock"], "realtime");
    // under the real-time clock every agent flies the leash (a broadcast may be late)
    assert!(t["leash_m"].as_f64().is_some_and(|m| m > 0.0), "{t}");
    if t["stale_broadcasts"] == 0 {
        // every broadcast in time: the same run as in process under the same clock
        let args = ["--duration", "3", "--clock", "realtime"];
        let local = run(&args, &out_dir("realtime-local"));
        assert_eq!(s["final"], local["final"]);
    }
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(out_dir("realtime-local"));
}

#[test]
fn transport_options_without_zenoh_and_bad_values_are_refused_in_one_line() {
    for (args, needle) in [
        (vec!["--deadline-ms", "100"], "need --transport zenoh"),
        (vec!["--kill", "3@1"], "need --transport zenoh"),
        (vec!["--loss", "1.5"], "--loss must be"),
        (vec!["--ack-steps", "0"], "0 is not in 1..=100"),
        (
            vec!["--leash", "0"],
            "'0' is not a leash; allowed: off, or a length",
        ),
        (
            vec!["--transport", "zenoh", "--leash", "nope"],
            "'nope' is not a leash",
        ),
        (
            vec!["--transport", "zenoh", "--ack-steps", "0"],
            "0 is not in 1..=100",
        ),
        (
            vec!["--transport", "zenoh", "--loss", "1.5"],
            "--loss must be",
        ),
        (
            vec!["--transport", "zenoh", "--kill", "9@1"],
            "allowed 1 to 4",
        ),
        (vec!["--transport", "zenoh", "--kill", "x"], "AGENT@TIME"),
        (vec!["--insecure"], "need --transport zenoh"),
        (
            vec!["--transport", "zenoh", "--router", "tcp/127.0.0.1:7447"],
            "plain tcp/ only with --insecure",
        ),
        (
            vec![
                "--transport",
                "zenoh",
                "--insecure",
                "--router",
                "quic/127.0.0.1:7447",
            ],
            "allowed tcp/",
        ),
    ] {
        let out = out_dir("refused");
        let o = gvdeploy()
            .arg("run")
            .args(&args)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(needle) && err.lines().count() == 1,
            "{args:?}: {err}"
        );
        assert!(!out.join("summary.json").exists());
    }
}

/// A fleet started by hand (four `gvdeploy-agent` processes, no launcher, as on four vehicles)
/// leaves only `agent-N.jsonl`; `gvdeploy merge` turns them into the run's outputs, equal to the
/// in-process run's (summary but wall time and transport, `steps.jsonl` and `positions.csv`
/// byte for byte), and refuses a directory that lacks a record or a scenario in one line.
#[test]
fn a_fleet_started_by_hand_is_merged_into_the_outputs_of_the_in_process_run() {
    let dir = out_dir("by-hand");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("mission.toml");
    let text = "duration = 3.0\n[plant]\nkind = \"integrator\"\n[output]\nfigures = false\n";
    std::fs::write(&file, text).unwrap();
    let records = dir.join("records");
    let plan = dir.join("plan.json");
    let o = gvdeploy()
        .args(["validate", file.to_str().unwrap(), "--write-plan"])
        .arg(&plan)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // the paper's plan is not this mission's: refused in one line, before any link
    let paper_plan = dir.join("paper-plan.json");
    let paper = example("paper.toml");
    let o = gvdeploy()
        .args(["validate", paper.to_str().unwrap(), "--write-plan"])
        .arg(&paper_plan)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = Command::new(env!("CARGO_BIN_EXE_gvdeploy-agent"))
        .arg(&file)
        .args(["--id", "1", "--fleet", "5eed", "--insecure", "--plan"])
        .arg(&paper_plan)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("is the plan of another scenario"), "{err}");
    let hub = format!(
        "tcp/127.0.0.1:{}",
        gvdeploy_zenoh::free_loopback_port().unwrap()
    );
    let mut children = Vec::new();
    for id in 1..=4 {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_gvdeploy-agent"));
        cmd.arg(&file)
            .args(["--id", &id.to_string(), "--fleet", "5eed", "--insecure"])
            .arg("--out")
            .arg(&records)
            .stderr(std::process::Stdio::piped());
        // three agents fly the plan written once, the fourth plans the fleet itself
        if id < 4 {
            cmd.arg("--plan").arg(&plan);
        }
        if id == 1 {
            cmd.args(["--listen", &hub]);
        } else {
            let own = format!(
                "tcp/127.0.0.1:{}",
                gvdeploy_zenoh::free_loopback_port().unwrap()
            );
            cmd.args(["--listen", &own, "--connect", &hub]);
        }
        children.push(cmd.spawn().unwrap());
    }
    for (i, c) in children.into_iter().enumerate() {
        let o = c.wait_with_output().unwrap();
        let log = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{log}");
        let said = if i < 3 {
            "the plan handed in"
        } else {
            "planned the fleet"
        };
        assert!(log.contains(said), "agent {}: {log}", i + 1);
    }
    let merge = |args: &[&str]| {
        gvdeploy()
            .arg("merge")
            .arg(&records)
            .args(args)
            .output()
            .unwrap()
    };
    let refused = merge(&["--quiet"]);
    assert_eq!(refused.status.code(), Some(2));
    let err = String::from_utf8_lossy(&refused.stderr);
    assert!(
        err.contains("holds no scenario.toml; allowed: --scenario FILE"),
        "{err}"
    );
    let (merged, local) = (dir.join("merged"), dir.join("local"));
    let o = merge(&[
        "--scenario",
        file.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut b: Value =
        serde_json::from_str(&std::fs::read_to_string(merged.join("summary.json")).unwrap())
            .unwrap();
    let mut a = run(&[file.to_str().unwrap()], &local);
    let t = b.as_object_mut().unwrap().remove("transport").unwrap();
    assert_eq!(
        (t["processes"].as_u64(), t["clock"].as_str()),
        (Some(4), Some("unknown"))
    );
    for s in [&mut a, &mut b] {
        s.as_object_mut().unwrap().remove("wall_time_s");
    }
    assert_eq!(a, b);
    for f in ["steps.jsonl", "positions.csv"] {
        let (x, y) = (std::fs::read(local.join(f)), std::fs::read(merged.join(f)));
        assert!(x.unwrap() == y.unwrap(), "{f} differs");
    }
    std::fs::remove_file(records.join("agent-4.jsonl")).unwrap();
    let o = merge(&[
        "--scenario",
        file.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("has no agent-4.jsonl; allowed: the records of all 4 agents"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every number of two `steps.jsonl` files, pairwise: the largest difference (both files the
/// same shape).
fn largest_difference(a: &Path, b: &Path) -> f64 {
    fn walk(x: &Value, y: &Value, worst: &mut f64) {
        match (x, y) {
            (Value::Number(p), Value::Number(q)) => {
                *worst = worst.max((p.as_f64().unwrap() - q.as_f64().unwrap()).abs());
            }
            (Value::Array(p), Value::Array(q)) => {
                assert_eq!(p.len(), q.len());
                p.iter().zip(q).for_each(|(p, q)| walk(p, q, worst));
            }
            (Value::Object(p), Value::Object(q)) => {
                assert_eq!(p.len(), q.len());
                p.iter().for_each(|(k, v)| walk(v, &q[k], worst));
            }
            (p, q) => assert_eq!(p, q),
        }
    }
    let (a, b) = (
        std::fs::read_to_string(a).unwrap(),
        std::fs::read_to_string(b).unwrap(),
    );
    assert_eq!(a.lines().count(), b.lines().count());
    let mut worst = 0.0_f64;
    for (x, y) in a.lines().zip(b.lines()) {
        let (x, y): (Value, Value) = (
            serde_json::from_str(x).unwrap(),
            serde_json::from_str(y).unwrap(),
        );
        walk(&x, &y, &mut worst);
    }
    worst
}

/// What the PX4 side of a run says on its logs: every agent had its vehicle in offboard and
/// armed before step 0, and no stand-in saw a heartbeat gap above 0.5 s while flying.
fn px4_engaged(dir: &Path, n: u64) {
    for i in 1..=n {
        let agent = std::fs::read_to_string(dir.join(format!("agent-{i}.log"))).unwrap();
        assert!(
            agent.contains("PX4 in offboard and armed"),
            "agent {i}: {agent}"
        );
        assert!(!agent.contains("left offboard"), "agent {i}: {agent}");
        let vehicle = std::fs::read_to_string(dir.join(format!("vehicle-{i}.log"))).unwrap();
        let gap: u64 = (vehicle
            .split("largest heartbeat gap while offboard and armed ")
            .nth(1))
        .and_then(|r| r.split(' ').next())
        .and_then(|ms| ms.parse().ok())
        .unwrap_or_else(|| panic!("vehicle {i}: {vehicle}"));
        assert!(gap <= 500, "vehicle {i}: a heartbeat gap of {gap} ms");
    }
}

/// `run --transport px4` in lockstep: each agent flies a PX4 stand-in over PX4's Zenoh topics
/// (offboard velocity control, point-mass loop). PX4's messages carry float32 positions and
/// velocities, so the run is the in-process run up to float32 rounding, not to the bit: every
/// number of `steps.jsonl` within 1e-5 (m, m/s), the same convergence, the same safety.
#[test]
fn the_paper_and_sixteen_agents_over_px4_stand_ins_in_lockstep_are_the_in_process_runs() {
    for name in ["paper.toml", "fleet16.toml"] {
        let (local, px4) = (
            out_dir(&format!("{name}-px4-local")),
            out_dir(&format!("{name}-px4")),
        );
        let file = example(name);
        let args = [file.to_str().unwrap(), "--plant", "integrator"];
        let a = run(&args, &local);
        let b = run(&[&args[..], &["--transport", "px4"]].concat(), &px4);
        let t = &b["transport"];
        assert_eq!(
            (t["kind"].as_str(), t["poses_missing"].as_u64()),
            (Some("px4"), Some(0))
        );
        for key in ["time_to_converge_s", "converged", "fallback_steps"] {
            assert_eq!(a[key], b[key], "{name}: {key}");
        }
        let margin = |s: &Value| s["min_cell_margin"].as_f64().unwrap();
        assert!(
            (margin(&a) - margin(&b)).abs() < 1e-5 && margin(&b) > 0.0,
            "{name}"
        );
        let worst = largest_difference(&local.join("steps.jsonl"), &px4.join("steps.jsonl"));
        println!("{name} over PX4 stand-ins: largest difference from in process {worst:.2e}");
        assert!(worst < 1e-5, "{name}: {worst}");
        px4_engaged(&px4.join("agents"), a["agents"].as_u64().unwrap());
        let _ = std::fs::remove_dir_all(&local);
        let _ = std::fs::remove_dir_all(&px4);
    }
}

/// Two agents `--io px4` fly two PX4 stand-ins on a loopback router in real time: offboard and
/// armed before step 0, no heartbeat gap above 0.5 s, every setpoint the agent's command in NED
/// (float32), each real position inside its cell at every step (the monitor's), and each
/// measured position within 0.15 m of its Chebyshev centre at the end.
#[test]
fn two_agents_fly_two_px4_stand_ins_in_real_time() {
    let dir = out_dir("px4-realtime");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("two.toml");
    let text = "duration = 10.0\n[plant]\nkind = \"integrator\"\n[output]\nfigures = false\n[[agents]]\ninitial = [-2.2, -0.5]\nhalf_extent = [0.2, 0.2]\n[[agents]]\ninitial = [2.2, 0.5]\nhalf_extent = [0.2, 0.2]\n";
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let s = run(
        &[
            file.to_str().unwrap(),
            "--transport",
            "px4",
            "--clock",
            "realtime",
        ],
        &out,
    );
    assert_eq!(s["transport"]["kind"], "px4");
    assert!(s["min_cell_margin"].as_f64().unwrap() > 0.0, "{s}");
    let agents = out.join("agents");
    px4_engaged(&agents, 2);
    let last: Value = serde_json::from_str(
        std::fs::read_to_string(out.join("steps.jsonl"))
            .unwrap()
            .lines()
            .last()
            .unwrap(),
    )
    .unwrap();
    for a in last["agents"].as_array().unwrap() {
        let (y, c) = (point(&a["measured"]), point(&a["chebyshev"]));
        let d = ((y[0] - c[0]).powi(2) + (y[1] - c[1]).powi(2)).sqrt();
        assert!(d <= 0.15, "agent {}: {d:.3} m from its centre", a["id"]);
    }
    // every command the stand-in flew is one the agent sent, as float32 (east, north)
    for i in 1..=2 {
        let sent: Vec<[f64; 2]> = lines(&agents.join(format!("agent-{i}.jsonl")))
            .map(|l| point(&l["command"]))
            .collect();
        for l in lines(&agents.join(format!("vehicle-{i}.jsonl"))) {
            if l["command"].is_null() {
                continue;
            }
            let c = point(&l["command"]);
            let f32s = |v: [f64; 2]| [v[0] as f32 as f64, v[1] as f32 as f64];
            assert!(
                c == [0.0, 0.0] || sent.iter().any(|&v| f32s(v) == c),
                "vehicle {i}: {c:?}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn point(v: &Value) -> [f64; 2] {
    [v[0].as_f64().unwrap(), v[1].as_f64().unwrap()]
}

fn lines(path: &Path) -> impl Iterator<Item = Value> {
    let text = std::fs::read_to_string(path).unwrap();
    let lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    lines.into_iter()
}

/// `run --transport ros2 --clock realtime`: each vehicle process flies its agent's command of
/// step `k` over the period that follows it (model (1) on the wall clock), so the paper in real
/// time is safe with the in-process run's margin. Until 2026-12-25 the vehicle flew the newest
/// command half a period before the agent's step, one step late, and that loop was unstable
/// (the paper left its cells by 0.66 m at 6.4 s).
#[test]
fn vehicles_in_real_time_fly_each_command_over_its_own_period() {
    let paper = example("paper.toml");
    let args = [
        paper.to_str().unwrap(),
        "--plant",
        "integrator",
        "--duration",
        "4",
    ];
    let local = run(&args, &out_dir("ros2-rt-local"));
    let out = out_dir("ros2-rt");
    let s = run(
        &[&args[..], &["--transport", "ros2", "--clock", "realtime"]].concat(),
        &out,
    );
    // at most each agent's first pose, which may come before the vehicle is up
    assert!(
        s["transport"]["poses_missing"].as_u64().unwrap() <= 4,
        "{s}"
    );
    assert_eq!(s["safe"], true);
    let margin = |s: &Value| s["min_cell_margin"].as_f64().unwrap();
    assert!(
        (margin(&s) - margin(&local)).abs() < 1e-9,
        "{} vs {}",
        margin(&s),
        margin(&local)
    );
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(out_dir("ros2-rt-local"));
}

/// A PX4 whose pilot takes over mid-run (the stand-in's `--hold-at`: it leaves offboard and
/// holds): its agent holds too — from then on no measurement, the blind step — and says so on
/// its log; the fleet, started by hand as peers, stays safe.
#[test]
fn an_agent_whose_px4_leaves_offboard_holds_and_says_so() {
    let dir = out_dir("px4-hold");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("two.toml");
    let text = "duration = 3.0\n[plant]\nkind = \"integrator\"\n[output]\nfigures = false\n[[agents]]\ninitial = [-2.2, -0.5]\nhalf_extent = [0.2, 0.2]\n[[agents]]\ninitial = [2.2, 0.5]\nhalf_extent = [0.2, 0.2]\n";
    std::fs::write(&file, text).unwrap();
    let records = dir.join("records");
    let port = || gvdeploy_zenoh::free_loopback_port().unwrap();
    let hub = format!("tcp/127.0.0.1:{}", port());
    let spawn = |bin: &str, id: usize, extra: &[&str]| {
        let mut cmd = Command::new(bin);
        cmd.arg(&file)
            .args(["--id", &id.to_string(), "--io", "px4", "--insecure"])
            .arg("--out")
            .arg(&records)
            .args(extra)
            .stderr(std::process::Stdio::piped());
        cmd.spawn().unwrap()
    };
    let agent = env!("CARGO_BIN_EXE_gvdeploy-agent");
    let vehicle = env!("CARGO_BIN_EXE_gvdeploy-vehicle");
    let own = format!("tcp/127.0.0.1:{}", port());
    let mut children = vec![
        spawn(agent, 1, &["--fleet", "5eed", "--listen", &hub]),
        spawn(
            agent,
            2,
            &["--fleet", "5eed", "--listen", &own, "--connect", &hub],
        ),
    ];
    // the vehicles once the agents listen (a client does not retry its first connection)
    std::thread::sleep(std::time::Duration::from_millis(1500));
    children.push(spawn(vehicle, 1, &["--mode", "client", "--connect", &hub]));
    let held = ["--mode", "client", "--connect", &hub, "--hold-at", "1.0"];
    children.push(spawn(vehicle, 2, &held));
    let logs: Vec<String> = (children.into_iter())
        .map(|c| {
            let o = c.wait_with_output().unwrap();
            let log = String::from_utf8_lossy(&o.stderr).to_string();
            assert!(o.status.success(), "{log}");
            log
        })
        .collect();
    assert!(
        logs[1].contains("step 5: the PX4 left offboard or disarmed; holding"),
        "{}",
        logs[1]
    );
    assert!(!logs[0].contains("left offboard"), "{}", logs[0]);
    let lines: Vec<Value> = lines(&records.join("agent-2.jsonl")).collect();
    for l in &lines {
        let blind = l["pose_missing"].as_bool().unwrap_or(false);
        assert_eq!(blind, l["k"].as_u64().unwrap() >= 5, "{l}");
    }
    let merged = dir.join("merged");
    let o = gvdeploy()
        .arg("merge")
        .arg(&records)
        .args(["--scenario", file.to_str().unwrap(), "--quiet", "--out"])
        .arg(&merged)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(merged.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(
        (
            s["safe"].as_bool(),
            s["transport"]["poses_missing"].as_u64()
        ),
        (Some(true), Some(11))
    );
    let _ = std::fs::remove_dir_all(&dir);
}
