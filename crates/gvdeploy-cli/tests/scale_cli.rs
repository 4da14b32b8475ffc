//! The command line for large fleets: the same run on any number of threads, the full record
//! only for the agents asked for, a limited communication range, and clear refusals.

mod common;

use common::{gvdeploy, scratch, stderr};

fn run(file: &str, out: &std::path::Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["run", file, "--out", out.to_str().unwrap(), "--quiet"];
    args.extend_from_slice(extra);
    gvdeploy(&args)
}

#[test]
fn the_range_example_is_the_same_on_one_and_two_threads() {
    let dir = scratch("threads");
    let (one, two) = (dir.join("one"), dir.join("two"));
    for (out, threads) in [(&one, "1"), (&two, "2")] {
        let r = run("../../examples/range.toml", out, &["--threads", threads]);
        assert!(r.status.success(), "{}", stderr(&r));
    }
    for f in ["steps.jsonl", "positions.csv"] {
        let a = std::fs::read(one.join(f)).unwrap();
        assert!(a == std::fs::read(two.join(f)).unwrap(), "{f} differs");
    }
    // 30 agents × 201 steps, one row each, and a header
    let rows = std::fs::read_to_string(one.join("positions.csv")).unwrap();
    assert_eq!(rows.lines().count(), 1 + 30 * 201);
    let bad = gvdeploy(&["run", "--threads", "0", "--quiet"]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn detail_agents_choose_the_full_record() {
    let dir = scratch("detail");
    let file = dir.join("detail.toml");
    let text = "duration = 1.0\n[fleet]\ncount = 4\n[plant]\nkind = \"integrator\"\n[output]\ndetail_agents = [3, 1]\n";
    std::fs::write(&file, text).unwrap();
    let r = run(file.to_str().unwrap(), &dir.join("out"), &[]);
    assert!(r.status.success(), "{}", stderr(&r));
    let steps = std::fs::read_to_string(dir.join("out/steps.jsonl")).unwrap();
    let first: serde_json::Value = serde_json::from_str(steps.lines().next().unwrap()).unwrap();
    let ids: Vec<u64> = (first["agents"].as_array().unwrap().iter())
        .map(|a| a["id"].as_u64().unwrap())
        .collect();
    assert_eq!(ids, [1, 3]);
    std::fs::write(&file, text.replace("[3, 1]", "[5]")).unwrap();
    let r = gvdeploy(&["validate", file.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(2));
    assert!(
        stderr(&r).contains(":7: output.detail_agents: 5 is not an agent; allowed: 1 to 4"),
        "{}",
        stderr(&r)
    );
}

/// Fig. 4's agents follow the rule of `detail_agents`: one beyond the fleet is refused, not
/// silently left out of the figure.
#[test]
fn fig4_agents_beyond_the_fleet_are_refused_like_detail_agents() {
    let dir = scratch("fig4");
    let file = dir.join("fig4.toml");
    let text = "duration = 1.0\n[fleet]\ncount = 4\n[plant]\nkind = \"integrator\"\n[output]\nfig4_agents = [2, 99]\n";
    std::fs::write(&file, text).unwrap();
    let r = gvdeploy(&["validate", file.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(2));
    assert!(
        stderr(&r).contains(":7: output.fig4_agents: 99 is not an agent; allowed: 1 to 4"),
        "{}",
        stderr(&r)
    );
}

#[test]
fn a_range_too_short_and_a_fleet_too_big_are_refused_in_one_line() {
    let dir = scratch("refusals");
    let file = dir.join("short.toml");
    std::fs::write(&file, "[controller]\ncomm_range = 0.5\n").unwrap();
    let r = gvdeploy(&["validate", file.to_str().unwrap()]);
    let err = stderr(&r);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert!(
        err.contains(":2: controller.comm_range: 0.5 m leaves no room"),
        "{err}"
    );
    std::fs::write(&file, "[fleet]\ncount = 100001\n").unwrap();
    let r = gvdeploy(&["validate", file.to_str().unwrap()]);
    assert!(
        stderr(&r).contains("allowed: 1 to 100000 agents"),
        "{}",
        stderr(&r)
    );
    // 100 agents recorded in full over 10^7 steps: hundreds of GiB, refused before any work
    let big = dir.join("big.toml");
    std::fs::write(
        &big,
        "duration = 2000000.0\n[workspace]\nvertices = [[0.0, 0.0], [100.0, 0.0], [100.0, 100.0], [0.0, 100.0]]\n[fleet]\ncount = 100\n[plant]\nkind = \"integrator\"\n",
    )
    .unwrap();
    let r = run(big.to_str().unwrap(), &dir.join("big-out"), &[]);
    let err = stderr(&r);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert!(err.contains("GiB are available"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1);
    assert!(!dir.join("big-out").exists());
}

/// Issue 21: a fleet of more than 40 agents gets the median and the worst agent of each column,
/// not a row per agent (summary.json still has every agent); a zero prints as `0`.
#[test]
fn a_large_fleets_table_is_summarised() {
    let dir = common::scratch("table2000");
    let out = common::gvdeploy(&[
        "run",
        common::examples().join("fleet2000.toml").to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--duration",
        "0.2",
        "--quiet",
    ]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.lines().count() < 15, "{text}");
    assert!(
        text.contains("2000 agents (each in summary.json)"),
        "{text}"
    );
    assert!(
        text.contains("off model (1) [m]    median 0, worst 0 (agent"),
        "{text}"
    );
    assert!(!text.contains("0.00e0"), "{text}");
    let s = common::summary(&dir);
    assert_eq!(s["final"].as_array().unwrap().len(), 2000);
}
