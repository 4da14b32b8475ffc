//! `gvdeploy design` prints the paper's tube and draws Fig. 2.

mod common;

use common::gvdeploy;

#[test]
fn prints_the_papers_tube() {
    let svg = std::env::temp_dir().join(format!("gvdeploy-fig2-{}.svg", std::process::id()));
    let out = gvdeploy(&["design", "--svg", svg.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((v["P"][0][0].as_f64().unwrap() - 21.5831).abs() < 1e-4);
    assert!((v["K"][1][1].as_f64().unwrap() + 4.6818).abs() < 1e-3);
    assert_eq!(v["Ts"].as_f64(), Some(0.2));
    for key in ["S_tilde", "S", "S_sum", "KS", "U_tightened", "W_tightened"] {
        assert_eq!(v[key].as_array().unwrap().len(), 4, "{key}");
    }
    let s_max = v["S"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p[0].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!((s_max - 0.4272).abs() < 1e-4);
    assert!(v["rpi"]["s"].as_u64().unwrap() >= 1 && v["rpi"]["epsilon"].as_f64().unwrap() <= 1e-6);
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
}

/// Issue 21: `design --scenario` says a design's refusal as `validate` does, on the key and line.
#[test]
fn a_scenarios_design_error_names_the_key_and_line() {
    let dir = common::scratch("design-key");
    let file = dir.join("big.toml");
    std::fs::write(&file, "[fleet]\nhalf_extent = [2.0, 2.0]\n").unwrap();
    let out = gvdeploy(&["design", "--scenario", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = common::stderr(&out);
    assert!(
        err.contains("big.toml:2: fleet.half_extent: agent 1: no tube gain can exist"),
        "{err}"
    );
}
