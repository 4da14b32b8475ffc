//! `gvdeploy sweep`: one CSV row per run, a summary with percentiles, the margins' histogram,
//! `[sweep]` draws, exit 3 naming the seed of an unsafe run, and clear refusals.

mod common;

use common::{examples, gvdeploy, scratch, stderr};
use std::path::Path;
use std::process::Output;

/// `gvdeploy sweep FILE --runs RUNS --out OUT --quiet` with `extra` arguments.
fn sweep(file: &Path, runs: &str, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "sweep",
        file.to_str().unwrap(),
        "--runs",
        runs,
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    args.extend_from_slice(extra);
    gvdeploy(&args)
}

#[test]
fn a_sweep_of_the_papers_scenario_writes_rows_summary_and_histogram() {
    let dir = scratch("sweep");
    let file = dir.join("paper.toml");
    let text = std::fs::read_to_string(examples().join("paper.toml")).unwrap();
    // the fault's start and size drawn anew for every run
    std::fs::write(
        &file,
        format!("{text}\n[sweep]\nfault_start = [5.0, 20.0]\nfault_magnitude = [0.5, 1.0]\nworkspace_jitter = 0.3\n"),
    )
    .unwrap();
    let out = dir.join("out");
    let run = sweep(&file, "6", &out, &["--jobs", "2"]);
    assert!(run.status.success(), "{}", stderr(&run));
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 7, "{csv}");
    assert!(rows[0].starts_with("seed,status,min_cell_margin"));
    let mut seeds: Vec<u64> = rows[1..]
        .iter()
        .map(|r| r.split(',').next().unwrap().parse().unwrap())
        .collect();
    seeds.sort_unstable();
    assert_eq!(seeds, vec![1, 2, 3, 4, 5, 6]);
    assert!(
        rows[1..]
            .iter()
            .all(|r| r.split(',').nth(1) == Some("safe")),
        "{csv}"
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep_summary.json")).unwrap())
            .unwrap();
    assert_eq!(s["runs"], 6);
    assert_eq!(s["safe"], 6);
    let p = &s["min_cell_margin"];
    assert!(
        p["p0"].as_f64().unwrap() <= p["p50"].as_f64().unwrap()
            && p["p50"].as_f64().unwrap() <= p["p100"].as_f64().unwrap()
    );
    assert!(out.join("margins.svg").exists() && out.join("margins.png").exists());
    // the same seeds give the same rows, whatever the number of workers
    let again = dir.join("again");
    let run = sweep(&file, "6", &again, &["--jobs", "1"]);
    assert!(run.status.success());
    let sorted = |p: &std::path::Path| {
        let mut v: Vec<String> = std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .map(String::from)
            .collect();
        v.sort();
        v
    };
    assert_eq!(
        sorted(&out.join("sweep.csv")),
        sorted(&again.join("sweep.csv"))
    );
}

#[test]
fn an_unsafe_run_fails_the_sweep_and_names_its_seed() {
    let dir = scratch("sweep-unsafe");
    // agent 4's sensor biased by 3 m, declared beyond its rectangle: unsafe whatever the seed
    let file = dir.join("beyond.toml");
    std::fs::write(
        &file,
        "duration = 15.0\nseed = 5\n[[faults]]\nagent = 4\nstart = 13.0\nkind = \"constant_bias\"\nbias = [3.0, 0.0]\nbeyond_rectangle = true\n[plant]\nkind = \"integrator\"\n",
    )
    .unwrap();
    let out = dir.join("out");
    let run = sweep(&file, "2", &out, &[]);
    let err = stderr(&run);
    assert_eq!(run.status.code(), Some(3), "{err}");
    assert!(
        err.contains("replay the first, exactly as flown, with `gvdeploy run")
            && err.contains("runs/seed-5.toml`"),
        "{err}"
    );
    // the breach is the declared study's, not a broken guarantee: said so
    assert!(
        err.contains("2 of 2 runs had a breach, each by an agent flying a fault declared beyond its rectangle")
            && err.contains("none broke a guarantee")
            && !err.contains("broke their guarantee"),
        "{err}"
    );
    assert_eq!(err.trim_end().lines().count(), 1);
}

#[test]
fn bad_sweep_settings_are_refused() {
    let dir = scratch("sweep-bad");
    let file = dir.join("bad.toml");
    std::fs::write(&file, "[sweep]\nfault_magnitude = [0.5, 1.5]\n").unwrap();
    let run = gvdeploy(&["sweep", file.to_str().unwrap(), "--runs", "2", "--quiet"]);
    assert_eq!(run.status.code(), Some(2));
    assert!(
        stderr(&run).contains("bad.toml:2: sweep.fault_magnitude: [0.5, 1.5] is out of range"),
        "{}",
        stderr(&run)
    );
    let run = gvdeploy(&["sweep", file.to_str().unwrap(), "--runs", "0"]);
    assert_eq!(run.status.code(), Some(2));
}

/// Issue 21: an unsafe run of a sweep whose `[sweep]` draws fault starts and workspace vertices
/// is written as `runs/seed-S.toml`, the scenario exactly as flown, and `gvdeploy run` of that
/// file reproduces its row; the draws are in `sweep.csv`.
#[test]
fn a_sweeps_unsafe_run_replays_exactly_from_its_file() {
    let dir = scratch("sweep-replay");
    let file = dir.join("drawn.toml");
    std::fs::write(
        &file,
        "duration = 16.0\nseed = 1\n[[faults]]\nagent = 4\nstart = 13.0\nkind = \"constant_bias\"\nbias = [3.0, 0.0]\nbeyond_rectangle = true\n[plant]\nkind = \"integrator\"\n[sweep]\nfault_start = [2.0, 12.0]\nworkspace_jitter = 0.3\n",
    )
    .unwrap();
    let out = dir.join("out");
    let run = sweep(&file, "3", &out, &["--jobs", "2"]);
    let err = stderr(&run);
    assert_eq!(run.status.code(), Some(3), "{err}");
    let kept = out.join("runs").join("seed-1.toml");
    assert!(
        err.contains(&format!("`gvdeploy run {}`", kept.display())),
        "{err}"
    );
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert!(csv.lines().next().unwrap().contains(",draws,"), "{csv}");
    for seed in 1..=3u64 {
        let row = csv
            .lines()
            .find(|r| r.starts_with(&format!("{seed},unsafe,")))
            .unwrap_or_else(|| panic!("{csv}"));
        assert!(
            row.contains("faults[1].start=") && row.contains("workspace.vertices=[["),
            "{row}"
        );
        let margin: f64 = row.split(',').nth(2).unwrap().parse().unwrap();
        let replay = dir.join(format!("replay-{seed}"));
        let scenario = out.join("runs").join(format!("seed-{seed}.toml"));
        let o = gvdeploy(&[
            "run",
            scenario.to_str().unwrap(),
            "--out",
            replay.to_str().unwrap(),
            "--quiet",
        ]);
        assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
        let s = common::summary(&replay);
        let replayed = s["min_cell_margin"].as_f64().unwrap();
        assert_eq!(
            format!("{replayed:.6}"),
            format!("{margin:.6}"),
            "seed {seed}"
        );
    }
    // --keep all writes every run
    let all = dir.join("all");
    let _ = sweep(&file, "2", &all, &["--keep", "all"]);
    assert!(all.join("runs").join("seed-2.toml").exists());
}
