//! Issue 36: a sweep split into shards (`--shard I/M`, a Slurm array task's environment, a
//! Kubernetes Indexed Job's) and merged is byte for byte the sweep one machine runs, its
//! Parquet file included; bad merges are refused with one line and nothing written.

mod common;

use common::{gvdeploy, gvdeploy_in, scratch, stderr};
use std::path::{Path, PathBuf};
use std::process::Output;

const SCENARIO: &str = include_str!("data/sweep_beyond.toml");

fn sweep(file: &Path, runs: u64, out: &Path, extra: &[&str], env: &[(&str, &str)]) -> Output {
    let runs = runs.to_string();
    let mut args = vec![
        "sweep",
        file.to_str().unwrap(),
        "--runs",
        &runs,
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    args.extend_from_slice(extra);
    gvdeploy_in(&args, env)
}

fn merge(shards: &[PathBuf], out: &Path) -> Output {
    let mut args = vec!["sweep".to_string(), "merge".into()];
    args.extend(shards.iter().map(|p| p.display().to_string()));
    args.extend(["--out".into(), out.display().to_string()]);
    gvdeploy(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

/// The folders `dir/shard-*`, sorted (what a shell's glob gives).
fn glob(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = (std::fs::read_dir(dir).unwrap().flatten())
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("shard-")
        })
        .collect();
    v.sort();
    v
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The summary without its wall time.
fn summary(dir: &Path) -> serde_json::Value {
    let mut s: serde_json::Value =
        serde_json::from_slice(&read(&dir.join("sweep_summary.json"))).unwrap();
    s.as_object_mut().unwrap().remove("wall_time_s");
    s
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = match std::fs::read_dir(dir) {
        Ok(d) => d
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect(),
        Err(_) => Vec::new(),
    };
    v.sort();
    v
}

/// Asserts that `merged` holds exactly what `one` (a one-machine sweep) holds.
fn assert_same_sweep(one: &Path, merged: &Path) {
    for f in ["sweep.csv", "sweep.parquet", "margins.svg", "margins.png"] {
        assert!(read(&one.join(f)) == read(&merged.join(f)), "{f} differs");
    }
    assert_eq!(summary(one), summary(merged));
    assert_eq!(names(one), names(merged));
    let runs = names(&one.join("runs"));
    assert_eq!(runs, names(&merged.join("runs")));
    for r in &runs {
        assert!(
            read(&one.join("runs").join(r)) == read(&merged.join("runs").join(r)),
            "runs/{r} differs"
        );
    }
}

/// The one-machine sweep of SCENARIO (`runs`, `--keep all`) in `dir/one`: its exit code.
fn one_machine(dir: &Path, runs: u64) -> (PathBuf, PathBuf, Option<i32>) {
    let file = dir.join("sweep.toml");
    std::fs::write(&file, SCENARIO).unwrap();
    let one = dir.join("one");
    let run = sweep(&file, runs, &one, &["--keep", "all"], &[]);
    assert!(matches!(run.status.code(), Some(0 | 3)), "{}", stderr(&run));
    (file, one, run.status.code())
}

#[test]
fn an_indexed_jobs_three_shards_merge_into_the_one_machine_sweep() {
    let dir = scratch("shards-k8s");
    let (file, one, code) = one_machine(&dir, 8);
    let csv = String::from_utf8(read(&one.join("sweep.csv"))).unwrap();
    // in seed order, some runs unsafe and some safe, so that both kinds cross the merge
    let seeds: Vec<u64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(seeds, (40..48).collect::<Vec<_>>());
    assert!(csv.contains(",unsafe,") && csv.contains(",safe,"), "{csv}");
    assert_eq!(code, Some(3));
    let parts = dir.join("parts");
    for i in 0..3 {
        let index = i.to_string();
        let run = sweep(
            &file,
            8,
            &parts,
            &["--keep", "all", "--shards", "3"],
            &[("JOB_COMPLETION_INDEX", &index)],
        );
        assert!(matches!(run.status.code(), Some(0 | 3)), "{}", stderr(&run));
        assert!(
            stderr(&run).contains(&format!(
                "shard {i} of 3 (from JOB_COMPLETION_INDEX={i}, --shards 3)"
            )),
            "{}",
            stderr(&run)
        );
    }
    let shards = glob(&parts);
    assert_eq!(shards.len(), 3);
    // each shard's rows and kept runs are one machine's for its seeds, in order
    let mut rows = Vec::new();
    for s in &shards {
        let text = String::from_utf8(read(&s.join("sweep.csv"))).unwrap();
        rows.extend(text.lines().skip(1).map(String::from));
        for r in names(&s.join("runs")) {
            assert!(read(&s.join("runs").join(&r)) == read(&one.join("runs").join(&r)));
        }
        let record: serde_json::Value =
            serde_json::from_slice(&read(&s.join("shard.json"))).unwrap();
        assert_eq!(record["runs"], 8);
        assert_eq!(record["shard"]["count"], 3);
        assert_eq!(record["scenario_sha256"].as_str().map(str::len), Some(64));
    }
    assert_eq!(
        rows,
        csv.lines().skip(1).map(String::from).collect::<Vec<_>>()
    );
    let merged = dir.join("merged");
    let run = merge(&shards, &merged);
    assert_eq!(run.status.code(), code, "{}", stderr(&run));
    assert!(
        stderr(&run).contains(&format!("`gvdeploy run {}", merged.join("runs").display())),
        "{}",
        stderr(&run)
    );
    assert_same_sweep(&one, &merged);
    // the folder holding the shards merges the same
    let again = dir.join("again");
    assert_eq!(merge(&[parts], &again).status.code(), code);
    assert_same_sweep(&one, &again);
}

#[test]
fn a_slurm_arrays_tasks_numbered_from_one_merge_into_the_one_machine_sweep() {
    let dir = scratch("shards-slurm");
    let (file, one, code) = one_machine(&dir, 9);
    let parts = dir.join("parts");
    // `sbatch --array=1-4`: tasks 1 to 4, SLURM_ARRAY_TASK_MIN 1
    for id in 1..=4 {
        let id = id.to_string();
        let env = [
            ("SLURM_ARRAY_TASK_ID", id.as_str()),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
        ];
        let run = sweep(&file, 9, &parts, &["--keep", "all"], &env);
        assert!(matches!(run.status.code(), Some(0 | 3)), "{}", stderr(&run));
        assert!(
            stderr(&run).contains("SLURM_ARRAY_TASK_COUNT=4"),
            "{}",
            stderr(&run)
        );
    }
    let shards = glob(&parts);
    let sizes: Vec<usize> = (shards.iter())
        .map(|s| {
            String::from_utf8(read(&s.join("sweep.csv")))
                .unwrap()
                .lines()
                .count()
                - 1
        })
        .collect();
    assert_eq!(sizes, vec![2, 2, 2, 3]);
    let merged = dir.join("merged");
    assert_eq!(merge(&shards, &merged).status.code(), code);
    assert_same_sweep(&one, &merged);
    // a shard run again alone, shown in a log (not a terminal): a progress line with its rate
    let file_arg = file.to_str().unwrap();
    let out = parts.to_str().unwrap();
    let args = [
        "sweep", file_arg, "--runs", "9", "--shard", "3/4", "--out", out, "--keep", "all",
    ];
    let rerun = gvdeploy_in(&args, &[]);
    let err = stderr(&rerun);
    assert!(
        err.contains("gvdeploy: shard 3 of 4: 3/3 runs, ") && err.contains(" runs/s, ETA 0 s, "),
        "{err}"
    );
    assert_eq!(
        merge(&glob(&parts), &dir.join("merged-again"))
            .status
            .code(),
        code
    );
    assert_same_sweep(&one, &dir.join("merged-again"));
}

/// Asserts that merging `shards` into a fresh folder exits 2 with one line containing `says`,
/// and writes nothing.
fn refused(shards: &[PathBuf], dir: &Path, says: &str) {
    let out = dir.join("refused");
    let run = merge(shards, &out);
    let err = stderr(&run);
    assert_eq!(run.status.code(), Some(2), "{err}");
    assert!(err.contains(says), "{says:?} not in {err}");
    assert_eq!(
        err.trim_end()
            .lines()
            .filter(|l| l.contains("error"))
            .count(),
        1,
        "{err}"
    );
    assert!(names(&out).is_empty(), "{:?}", names(&out));
}

#[test]
fn bad_merges_are_refused_and_write_nothing() {
    let dir = scratch("shards-bad");
    let file = dir.join("sweep.toml");
    std::fs::write(&file, SCENARIO).unwrap();
    let shard = |runs: u64, spec: &str, out: &str| {
        let run = sweep(&file, runs, &dir.join(out), &["--shard", spec], &[]);
        assert!(matches!(run.status.code(), Some(0 | 3)), "{}", stderr(&run));
        glob(&dir.join(out))
    };
    shard(6, "0/3", "a");
    let a = shard(6, "2/3", "a");
    assert_eq!(a.len(), 2, "{a:?}");
    refused(&a, &dir, &format!("1 of 3 shards missing (1): rerun each with `gvdeploy sweep {} --runs 6 --shard I/3 --out {}`", file.display(), dir.join("a").display()));
    refused(
        &[a[0].clone(), a[0].clone(), a[1].clone()],
        &dir,
        "shard 0 of 3 is given twice",
    );
    let b = shard(7, "1/3", "b");
    refused(
        &[a[0].clone(), b[0].clone(), a[1].clone()],
        &dir,
        "shards of different --runs N",
    );
    let c = shard(6, "1/2", "c");
    refused(
        &[a[0].clone(), c[0].clone()],
        &dir,
        "shards of different numbers of shards M",
    );
    let other = dir.join("other.toml");
    std::fs::write(&other, SCENARIO.replace("seed = 40", "seed = 41")).unwrap();
    let run = gvdeploy_in(
        &[
            "sweep",
            other.to_str().unwrap(),
            "--runs",
            "6",
            "--shard",
            "1/3",
            "--out",
            dir.join("d").to_str().unwrap(),
            "--quiet",
        ],
        &[],
    );
    assert!(matches!(run.status.code(), Some(0 | 3)));
    let d = glob(&dir.join("d"));
    refused(
        &[a[0].clone(), d[0].clone(), a[1].clone()],
        &dir,
        "is a shard of another scenario",
    );
    // a shard that died before it finished is missing, named with the command that reruns it
    std::fs::create_dir_all(dir.join("a").join("shard-1-of-3")).unwrap();
    refused(&glob(&dir.join("a")), &dir, "1 of 3 shards missing (1)");
    refused(
        &[dir.join("nowhere")],
        &dir,
        "is not a finished shard of a sweep",
    );
}

#[test]
fn shard_settings_that_cannot_be_are_refused() {
    let dir = scratch("shards-flags");
    let file = dir.join("sweep.toml");
    std::fs::write(&file, SCENARIO).unwrap();
    let out = dir.join("out");
    type Case<'a> = (&'a [&'a str], &'a [(&'a str, &'a str)], &'a str);
    let cases: [Case; 6] = [
        (
            &["--shard", "3/3"],
            &[],
            "shard 3 of 3 does not exist: shards count from 0, to 2",
        ),
        (&["--shard", "1-3"], &[], "is not I/M"),
        (
            &["--shard", "0/3"],
            &[],
            "--runs 2 cannot be split into 3 shards",
        ),
        (
            &["--shards", "2"],
            &[],
            "--shards M needs JOB_COMPLETION_INDEX",
        ),
        (
            &[],
            &[("JOB_COMPLETION_INDEX", "1")],
            "JOB_COMPLETION_INDEX=1 is set but not --shards M",
        ),
        (
            &[],
            &[("SLURM_ARRAY_TASK_ID", "2")],
            "SLURM_ARRAY_TASK_ID is set but not SLURM_ARRAY_TASK_COUNT",
        ),
    ];
    for (flags, env, says) in cases {
        let run = sweep(&file, 2, &out, flags, env);
        assert_eq!(run.status.code(), Some(2), "{flags:?} {env:?}");
        assert!(
            stderr(&run).contains(says),
            "{says:?} not in {}",
            stderr(&run)
        );
        assert!(names(&out).is_empty());
    }
}
