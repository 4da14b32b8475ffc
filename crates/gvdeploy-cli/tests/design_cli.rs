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

/// `design --help` says that the tube depends on the workspace's shape, and the numbers it
/// quotes are what `design` prints for those workspaces.
#[test]
fn design_help_says_the_tube_follows_the_workspace_and_its_numbers_hold() {
    let help = common::gvdeploy(&["design", "--help"]);
    let text = String::from_utf8_lossy(&help.stdout);
    assert!(
        help.status.success() && text.contains("depends on the workspace's shape"),
        "{text}"
    );
    assert!(text.contains("K = diag(-4.68, -4.68)") && text.contains("K = diag(-4.50, -4.76)"));
    let dir = common::scratch("design-shape");
    let file = dir.join("ws.toml");
    let ws = "[workspace]\nvertices = [[-6.0, -4.0], [6.0, -4.0], [6.0, 4.0], [-6.0, 4.0]]\n[plant]\nkind = \"integrator\"\n";
    std::fs::write(&file, ws).unwrap();
    for (args, want) in [
        (vec!["design"], [-4.68, -4.68]),
        (
            vec!["design", "--scenario", file.to_str().unwrap()],
            [-4.50, -4.76],
        ),
    ] {
        let out = common::gvdeploy(&args);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        for (i, w) in want.iter().enumerate() {
            let k = v["K"][i][i].as_f64().unwrap();
            assert!((k - w).abs() < 0.005, "{args:?}: K[{i}][{i}] = {k}");
        }
    }
}
