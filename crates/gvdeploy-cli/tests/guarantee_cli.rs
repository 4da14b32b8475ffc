//! The guarantee levels from the command line: `validate --json`, the certified example, the
//! refusal of an uncertified quadrotor fleet, stacked faults, and the `trace` and `worst_case`
//! fault kinds from files.

mod common;

use common::{examples, gvdeploy, scratch, stderr, summary};
use std::path::Path;

fn validate_json(file: &Path) -> serde_json::Value {
    let out = gvdeploy(&["validate", "--json", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn validate_json_says_which_guarantee_holds() {
    let certified = validate_json(&examples().join("paper-certified.toml"));
    assert_eq!(certified["guarantee"], "rectangle");
    for a in certified["agents"].as_array().unwrap() {
        assert_eq!(a["guarantee"], "rectangle", "{a}");
        let dev = a["certified_deviation"].as_array().unwrap();
        let tube = a["tube"].as_array().unwrap();
        for (d, t) in dev.iter().zip(tube) {
            let (d, t) = (d.as_f64().unwrap(), t.as_f64().unwrap());
            // the cells are tightened by the certified box itself
            assert!((d - t).abs() < 1e-9 && d > 0.2 && d < 0.6, "{a}");
        }
        assert!(a["duty"].as_f64().unwrap() < a["headroom"].as_f64().unwrap());
    }
    let paper = validate_json(&examples().join("paper.toml"));
    assert_eq!(paper["guarantee"], "declared");
    for a in paper["agents"].as_array().unwrap() {
        assert_eq!(a["guarantee"], "declared");
        assert!(a["certified_deviation"].is_null());
    }
    let points = validate_json(&examples().join("fleet16.toml"));
    for a in points["agents"].as_array().unwrap() {
        assert_eq!(a["guarantee"], "rectangle");
        assert_eq!(a["certified_deviation"], a["tube"]);
    }
}

#[test]
fn every_example_is_rectangle_or_says_declared() {
    for entry in std::fs::read_dir(examples()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let v = validate_json(&path);
        let says_declared = text.contains("guarantee = \"declared\"");
        assert_eq!(
            v["guarantee"] == "declared",
            says_declared,
            "{}",
            path.display()
        );
    }
}

#[test]
fn the_papers_tuning_asking_for_the_rectangle_is_refused_with_a_tuning_that_passes() {
    let dir = scratch("uncertified");
    let text = std::fs::read_to_string(examples().join("paper.toml"))
        .unwrap()
        .replace("guarantee = \"declared\"", "guarantee = \"rectangle\"");
    let file = dir.join("paper.toml");
    std::fs::write(&file, text).unwrap();
    let out = gvdeploy(&["validate", file.to_str().unwrap()]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    for needle in [
        "not certified for every error in its rectangle ±[0.2, 0.2] m",
        "K = diag(-4.6818, -4.6818)",
        "does not close",
        "gain_lambda = 0.99",
        "guarantee = \"declared\"",
    ] {
        assert!(err.contains(needle), "{needle}: {err}");
    }
}

#[test]
fn faults_that_add_up_beyond_the_rectangle_are_refused() {
    let dir = scratch("stacked");
    let fault = "[[faults]]\nagent = 1\nstart = 1.0\nkind = \"constant_bias\"\nbias = [0.2, 0.2]\n";
    let file = dir.join("stacked.toml");
    std::fs::write(
        &file,
        format!("{}[plant]\nkind = \"integrator\"\n", fault.repeat(4)),
    )
    .unwrap();
    let out = gvdeploy(&["validate", file.to_str().unwrap()]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("faults[2].kind") && err.contains("add up to ±[0.4, 0.4]"),
        "{err}"
    );
}

#[test]
fn a_trace_from_a_file_and_the_worst_case_are_flown_and_replayed_exactly() {
    let dir = scratch("trace");
    std::fs::write(
        dir.join("errors.csv"),
        "t,r_x,r_y\n0.0,0.05,-0.05\n2.0,-0.2,0.2\n4.1,0.1,0.0\n",
    )
    .unwrap();
    let scenario = r#"duration = 8.0
[[faults]]
agent = 2
start = 1.0
kind = "trace"
file = "errors.csv"
[[faults]]
agent = 3
start = 0.0
kind = "worst_case"
[plant]
kind = "integrator"
"#;
    let file = dir.join("traced.toml");
    std::fs::write(&file, scenario).unwrap();
    let out_dir = dir.join("out");
    let run = |file: &Path, out: &Path| {
        let o = gvdeploy(&[
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    };
    run(&file, &out_dir);
    let steps = std::fs::read_to_string(out_dir.join("steps.jsonl")).unwrap();
    let mut worst_signs = std::collections::BTreeSet::new();
    for line in steps.lines() {
        let s: serde_json::Value = serde_json::from_str(line).unwrap();
        let t = s["t"].as_f64().unwrap();
        let err = |a: usize, i: usize| {
            let ag = &s["agents"][a];
            ag["measured"][i].as_f64().unwrap() - ag["real"][i].as_f64().unwrap()
        };
        // the trace's rows, held, from the fault's start (t counts from it)
        let expected = match t - 1.0 {
            d if d < -1e-9 => [0.0, 0.0],
            d if d < 2.0 - 1e-9 => [0.05, -0.05],
            d if d < 4.1 - 1e-9 => [-0.2, 0.2],
            _ => [0.1, 0.0],
        };
        for (i, e) in expected.iter().enumerate() {
            assert!(
                (err(1, i) - e).abs() < 1e-9,
                "t = {t}: {} vs {e}",
                err(1, i)
            );
        }
        let w = err(2, 0);
        assert!((w.abs() - 0.2).abs() < 1e-9, "t = {t}: {w}");
        worst_signs.insert(w > 0.0);
    }
    assert_eq!(worst_signs.len(), 2, "the worst case switches sign");
    let s = summary(&out_dir);
    assert_eq!(s["safe"], true);
    // the scenario as run carries the trace inline, and replays the same run
    let again = dir.join("again");
    run(&out_dir.join("scenario.toml"), &again);
    let replayed = std::fs::read_to_string(again.join("steps.jsonl")).unwrap();
    assert_eq!(steps, replayed);
    // a malformed row is refused, naming the file and its line
    std::fs::write(dir.join("errors.csv"), "t,r_x,r_y\n0,0.1,0.1\nx,1,2\n").unwrap();
    let o = gvdeploy(&["validate", file.to_str().unwrap()]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("faults[1].file") && err.contains("errors.csv:3:"),
        "{err}"
    );
}
