//! `gvdeploy run` end to end: files, their shapes, the paper's claims in the summary.

mod common;

use common::{gvdeploy, summary};
use std::path::PathBuf;

/// A fresh output directory (not created: the run creates it).
fn out_dir(name: &str) -> PathBuf {
    let d = common::scratch(&format!("run-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn integrator_run_writes_steps_summary_and_plots() {
    let dir = out_dir("integrator");
    let out = gvdeploy(&[
        "run",
        "--plant",
        "integrator",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let steps = std::fs::read_to_string(dir.join("steps.jsonl")).unwrap();
    let lines: Vec<serde_json::Value> = steps
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 151);
    let a = &lines[10]["agents"][3];
    for key in [
        "real",
        "measured",
        "estimate",
        "nominal",
        "objective",
        "chebyshev",
        "command",
    ] {
        assert_eq!(a[key].as_array().unwrap().len(), 2, "{key}");
    }
    assert_eq!(a["id"], 4);
    assert_eq!(a["qp"], "optimal");
    assert_eq!(a["plan"].as_array().unwrap().len(), 5);
    assert!(a["cell"].as_array().unwrap().len() >= 3);
    assert!(a["chebyshev_radius"].as_f64().unwrap() > 0.5);
    let s = summary(&dir);
    assert_eq!(s["agents"], 4);
    assert_eq!(s["steps"], 151);
    assert_eq!(s["duration_s"].as_f64(), Some(30.0));
    assert!(s["min_cell_margin"].as_f64().unwrap() >= 0.0);
    assert_eq!(s["fallback_steps"], 0);
    assert_eq!(s["final"].as_array().unwrap().len(), 4);
    assert!((s["final"][3]["dist_real_nominal"].as_f64().unwrap() - 0.2828).abs() < 1e-3);
    for f in ["fig3.svg", "fig3.png", "fig4.svg", "fig4.png"] {
        assert!(std::fs::metadata(dir.join(f)).unwrap().len() > 1000, "{f}");
    }
    // nothing left of the staging directory
    assert!(std::fs::read_dir(&dir).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .starts_with('.')));
}

#[test]
fn default_run_is_the_papers_quadrotor_scenario() {
    let dir = out_dir("quadrotor");
    let out = gvdeploy(&[
        "run",
        "--out",
        dir.to_str().unwrap(),
        "--json",
        "--decimation",
        "10",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let printed: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = summary(&dir);
    assert_eq!(printed, s);
    assert_eq!(s["plant"], "quadrotor");
    assert!(s["min_cell_margin"].as_f64().unwrap() >= 0.0);
    assert_eq!(s["fallback_steps"], 0);
    assert_eq!(s["clamped_steps"], 0);
    assert!(s["max_altitude_error"].as_f64().unwrap() < 0.05);
    for f in s["final"].as_array().unwrap() {
        assert!(f["dist_nominal_chebyshev"].as_f64().unwrap() < 2e-2);
        let d = f["dist_real_nominal"].as_f64().unwrap();
        if f["id"] == 4 {
            assert!((d - 0.283).abs() < 2e-2, "agent 4: {d}");
        } else {
            assert!(d < 2e-2);
        }
    }
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut rows = csv.lines();
    assert_eq!(rows.next().unwrap().split(',').count(), 18);
    // 10 ms decimation: 3001 samples of 4 agents
    assert_eq!(rows.count(), 3001 * 4);
}

#[test]
fn seed_and_duration_change_the_run_and_bad_values_are_refused() {
    let dir = out_dir("short");
    let d = dir.to_str().unwrap();
    let out = gvdeploy(&[
        "run",
        "--plant",
        "integrator",
        "--out",
        d,
        "--seed",
        "7",
        "--duration",
        "4",
        "--quiet",
    ]);
    assert!(out.status.success());
    let s = summary(&dir);
    assert_eq!(s["steps"], 21);
    assert_eq!(s["seed"], 7);
    let bad = out_dir("bad");
    for args in [
        ["--duration", "-1"],
        ["--duration", "nan"],
        ["--seed", "x"],
        ["--decimation", "0"],
    ] {
        let mut a = vec![
            "run",
            "--plant",
            "integrator",
            "--out",
            bad.to_str().unwrap(),
        ];
        a.extend_from_slice(&args);
        let out = gvdeploy(&a);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
        assert!(!bad.join("summary.json").exists());
    }
}

#[test]
fn output_switches_are_obeyed_and_stale_files_removed() {
    let dir = out_dir("switches");
    let d = dir.to_str().unwrap();
    assert!(gvdeploy(&[
        "run",
        "--plant",
        "integrator",
        "--out",
        d,
        "--quiet",
        "--duration",
        "1"
    ])
    .status
    .success());
    assert!(dir.join("fig3.png").exists());
    let file = dir.join("s.toml");
    std::fs::write(&file, "duration = 1.0\n[output]\nfigures = false\nsteps = false\n[plant]\nkind = \"integrator\"\n").unwrap();
    assert!(
        gvdeploy(&["run", file.to_str().unwrap(), "--out", d, "--quiet"])
            .status
            .success()
    );
    assert!(dir.join("summary.json").exists());
    for f in [
        "fig3.png",
        "fig3.svg",
        "fig4.png",
        "fig4.svg",
        "steps.jsonl",
    ] {
        assert!(!dir.join(f).exists(), "{f} from the earlier run is gone");
    }
}

/// A quadrotor fleet that diverges in flight (the deadbeat tube gain of a small rectangle with
/// the observer `L = I`): `validate` and `run` refuse it, naming `L` and a value that passes.
const DIVERGING: &str = r#"duration = 18.12
seed = 235130259
[workspace]
vertices = [[-4.509, 3.5398], [0.8111, 5.6748], [5.3201, 2.135], [4.509, -3.5398], [-0.8111, -5.6748], [-5.3201, -2.135]]
[fleet]
count = 3
half_extent = [0.0, 0.1594]
[controller]
guarantee = "declared"
Ts = 0.25
v_max = [2.136, 2.87]
gain_rho = 0.597701
chord_tolerance = 0.01
[plant]
kind = "quadrotor"
"#;

/// A fleet whose objective points may move at 10 m/s: the nominal inputs jump, the motors
/// saturate, and the quadrotors leave the model — a case the cascade check (measurement errors
/// only) does not yet see. The run must then say so.
/// The paper's fleet on the integrator, agent 4's sensor biased by 3 m from 13 s: beyond its
/// rectangle, declared so — a failure the guarantees do not cover, which the run must report.
const BEYOND: &str = r#"seed = 1
[[faults]]
agent = 4
start = 13.0
kind = "constant_bias"
bias = [3.0, 0.0]
beyond_rectangle = true
[plant]
kind = "integrator"
"#;

const JUMPY: &str = r#"duration = 10.0
seed = 5
[workspace]
vertices = [[-20.0, -20.0], [20.0, -20.0], [20.0, 20.0], [-20.0, 20.0]]
[fleet]
count = 6
[controller]
guarantee = "declared"
v_max = [10.0, 10.0]
objective_rate = 10.0
gain_rho = 0.6
L = [[0.5, 0.0], [0.0, 0.5]]
[plant]
kind = "quadrotor"
"#;

#[test]
fn a_diverging_quadrotor_fleet_is_refused_before_flight() {
    let dir = common::scratch("diverging");
    let file = dir.join("diverging.toml");
    std::fs::write(&file, DIVERGING).unwrap();
    for cmd in ["validate", "run"] {
        let out_dir = dir.join("out");
        let mut args = vec![cmd, file.to_str().unwrap()];
        if cmd == "run" {
            args.extend(["--out", out_dir.to_str().unwrap(), "--quiet"]);
        }
        let out = gvdeploy(&args);
        let err = common::stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{cmd}: {err}");
        assert!(
            err.contains(": controller.gain_rho: agent 1: the quadrotor cascade"),
            "{err}"
        );
        // no observer gain alone passes: with L = 0.9 I the loop is stable, but the rectangle
        // has no width on x for the lag (the lag check's own refusal, tested below)
        assert!(
            err.contains("is unstable") && err.contains("no L = l I with l from 0.9 to 0.1 passes"),
            "{err}"
        );
        assert!(!out_dir.join("summary.json").exists());
    }
}

/// Six quadrotors chasing objectives at 10 m/s: once validated, then flown away (altitude lost,
/// cells left); now refused for the lag behind model (1) that such speeds cause, with an
/// objective rate that passes — and that rate does pass.
#[test]
fn a_fast_quadrotor_fleet_is_refused_for_its_lag_with_a_rate_that_passes() {
    let dir = common::scratch("jumpy");
    let file = dir.join("jumpy.toml");
    std::fs::write(&file, JUMPY).unwrap();
    let out = gvdeploy(&["validate", file.to_str().unwrap()]);
    let err = common::stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains(":10: controller.objective_rate: agent 1: the quadrotor can lag"),
        "{err}"
    );
    let rate: f64 = err
        .split("objective_rate = ")
        .nth(1)
        .and_then(|t| t.split_whitespace().next())
        .and_then(|t| t.parse().ok())
        .unwrap();
    assert!(rate > 0.5 && rate < 10.0, "{err}");
    let passing = JUMPY.replace("objective_rate = 10.0", &format!("objective_rate = {rate}"));
    std::fs::write(&file, passing).unwrap();
    let out = gvdeploy(&["validate", file.to_str().unwrap()]);
    assert!(out.status.success(), "{}", common::stderr(&out));
}

#[test]
fn an_unsafe_run_exits_3_and_says_where_it_broke() {
    let dir = common::scratch("unsafe");
    let file = dir.join("beyond.toml");
    std::fs::write(&file, BEYOND).unwrap();
    let out_dir = dir.join("out");
    let args = [
        "run",
        file.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "--quiet",
        "--decimation",
        "100",
    ];
    let out = gvdeploy(&args);
    let err = common::stderr(&out);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(
        err.starts_with("gvdeploy: error: the run was unsafe: agent "),
        "{err}"
    );
    assert_eq!(err.trim_end().lines().count(), 1);
    let s = summary(&out_dir);
    assert_eq!(s["safe"], false);
    assert_eq!(s["beyond_guarantees"], serde_json::json!([1]));
    let v = &s["first_violation"];
    assert!(v["t"].as_f64().unwrap() > 0.0 && v["agent"].as_u64().unwrap() >= 1);
    assert!(["outside_cell", "non_finite", "altitude"].contains(&v["kind"].as_str().unwrap()));
    // Fig. 3 marks the breach, with its agent and time, and keys it
    let fig3 = std::fs::read_to_string(out_dir.join("fig3.svg")).unwrap();
    let mark = format!(
        "breach: agent {} at t = {:.2} s",
        v["agent"],
        v["t"].as_f64().unwrap()
    );
    assert!(fig3.contains(&mark), "{mark}");
    assert!(fig3.contains(">\nbreach of the cell\n</text>"));
    // the paper's run is safe, and says so
    let paper = out_dir.with_file_name("paper");
    let ok = gvdeploy(&[
        "run",
        "--out",
        paper.to_str().unwrap(),
        "--quiet",
        "--decimation",
        "100",
    ]);
    assert!(ok.status.success());
    let s = summary(&paper);
    assert_eq!(s["safe"], true);
    assert!(s["first_violation"].is_null());
    for a in s["final"].as_array().unwrap() {
        let d = a["max_model_deviation"].as_f64().unwrap();
        assert!(d > 0.0 && d < 0.3, "agent {}: {d}", a["id"]);
    }
}

/// Issue 21: the summary says how well the area is covered (the covering radius, against a
/// brute force over the workspace from the final real positions) and whether and when the fleet
/// converged.
#[test]
fn the_summary_reports_coverage_and_convergence() {
    let dir = common::scratch("coverage");
    let out = gvdeploy(&["run", "--out", dir.to_str().unwrap(), "--quiet"]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let s = summary(&dir);
    assert_eq!(s["converged"], true);
    let t = s["time_to_converge_s"].as_f64().unwrap();
    assert!(t > 0.0 && t < 30.0, "{t}");
    let real: Vec<(f64, f64)> = s["final"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| {
            (
                a["real"][0].as_f64().unwrap(),
                a["real"][1].as_f64().unwrap(),
            )
        })
        .collect();
    let mut brute = 0.0f64;
    for i in 0..=400 {
        for j in 0..=400 {
            let (x, y) = (-5.0 + i as f64 * 0.025, -5.0 + j as f64 * 0.025);
            let d = real
                .iter()
                .map(|(a, b)| ((x - a).powi(2) + (y - b).powi(2)).sqrt())
                .fold(f64::INFINITY, f64::min);
            brute = brute.max(d);
        }
    }
    let exact = s["covering_radius"].as_f64().unwrap();
    assert!(
        exact >= brute - 1e-9 && exact <= brute + 0.025,
        "{exact} vs {brute}"
    );
    assert!(
        s["chebyshev_radius_sum"].as_f64().unwrap()
            >= s["min_chebyshev_radius_sum"].as_f64().unwrap()
    );
}

/// The text summary says whether the fleet deployed, and when, as summary.json does.
#[test]
fn the_text_summary_says_whether_and_when_the_fleet_deployed() {
    for (duration, want) in [
        (
            "30",
            "deployed: every nominal within 0.05 m of its Chebyshev centre from t = 21.4 s on",
        ),
        ("5", "not deployed: at the end the farthest nominal is "),
    ] {
        let dir = out_dir(&format!("deployed-{duration}"));
        let args = ["run", "--plant", "integrator", "--duration", duration];
        let out = gvdeploy(&[&args[..], &["--out", dir.to_str().unwrap()]].concat());
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success() && text.contains(want), "{text}");
        let s = summary(&dir);
        assert_eq!(s["converged"], duration == "30", "{text}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
