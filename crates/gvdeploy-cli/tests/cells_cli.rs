//! `gvdeploy cells` end to end: output shape, the SVG, and clear errors with exit code 2.

mod common;

use common::gvdeploy_with_input as gvdeploy;

const TWO: &str = r#"{"workspace": [[-5,-5],[5,-5],[5,5],[-5,5]],
  "agents": [{"center": [-2, -1], "half_extent": [0.2, 0.2]}, {"center": [2, 1], "half_extent": [0.2, 0.3]}]}"#;

#[test]
fn prints_cells_in_agent_order_and_draws_the_svg() {
    let dir = std::env::temp_dir().join(format!("gvdeploy-cells-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("fig1.svg");
    let (code, out, err) = gvdeploy(&["cells", "--svg", svg.to_str().unwrap()], TWO);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let cells = v["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 2);
    for c in cells {
        assert!(c["area"].as_f64().unwrap() > 10.0);
        assert!(c["vertices"].as_array().unwrap().len() >= 4);
        assert_eq!(c["chebyshev_center"].as_array().unwrap().len(), 2);
        assert!(c["chebyshev_radius"].as_f64().unwrap() > 1.0);
    }
    assert!(cells[0]["chebyshev_center"][0].as_f64().unwrap() < 0.0);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.starts_with("<svg") && text.contains("stroke-dasharray") || text.contains("<polyline")
    );
    // a finer tolerance enlarges the cells
    let (_, fine, _) = gvdeploy(&["cells", "--tolerance", "1e-4"], TWO);
    let f: serde_json::Value = serde_json::from_str(&fine).unwrap();
    assert!(f["cells"][0]["area"].as_f64().unwrap() > cells[0]["area"].as_f64().unwrap());
}

#[test]
fn empty_cells_have_no_vertices_and_a_null_centre() {
    // two disjoint rectangles 0.1 m apart in a workspace too small for the first to have a cell
    let input = r#"{"workspace": [[-1.5,-1.5],[4,-1.5],[4,1.5],[-1.5,1.5]],
      "agents": [{"center": [0, 0], "half_extent": [1, 1]}, {"center": [2.1, 0], "half_extent": [1, 1]}]}"#;
    let (code, out, err) = gvdeploy(&["cells"], input);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["cells"][0]["vertices"].as_array().unwrap().len(), 0);
    assert!(v["cells"][0]["chebyshev_center"].is_null());
    assert_eq!(v["cells"][0]["area"].as_f64(), Some(0.0));
}

/// Issue 21: overlapping rectangles and centres outside the workspace are refused (they used to
/// give empty cells with exit 0), agents counted from 1.
#[test]
fn overlapping_rectangles_and_outside_centres_are_refused() {
    let cases = [
        (
            r#"{"workspace": [[0,0],[4,0],[4,4],[0,4]], "agents": [{"center": [3, 3], "half_extent": [0.2, 0.2]}, {"center": [1, 1], "half_extent": [0.5, 0.5]}, {"center": [1.5, 1.2], "half_extent": [0.5, 0.5]}]}"#,
            "agents[2] and agents[3]: their rectangles intersect",
        ),
        (
            r#"{"workspace": [[0,0],[4,0],[4,4],[0,4]], "agents": [{"center": [1, 1], "half_extent": [0.2, 0.2]}, {"center": [5, 1], "half_extent": [0.2, 0.2]}]}"#,
            "agents[2].center [5, 1] is outside the workspace",
        ),
    ];
    for (input, needle) in cases {
        let (code, out, err) = gvdeploy(&["cells"], input);
        assert_eq!(code, 2, "{err}");
        assert!(out.is_empty() && err.contains(needle), "{err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
}

#[test]
fn bad_input_gets_one_line_and_exit_code_2() {
    let cases: &[(&str, &[&str], &str)] = &[
        ("{not json", &[], "malformed"),
        (r#"{"workspace": [[0,0],[1,0],[1,1],[0,1]]}"#, &[], "agents"),
        (
            r#"{"workspace": [[0,0],[1,0],[1,1],[0,1],[0.5,0.5]], "agents": []}"#,
            &[],
            "not convex",
        ),
        (
            r#"{"workspace": [[0,0],[1,1],[2,2]], "agents": []}"#,
            &[],
            "degenerate",
        ),
        (
            r#"{"workspace": [[0,0],[1,0],[1,1]], "agents": [{"center": [0.5,0.2], "half_extent": [-0.1, 0.1]}]}"#,
            &[],
            "agents[1]",
        ),
        (
            r#"{"workspace": [[0,0],[1,0],[1,1]], "agents": [{"center": [0.5,0.2], "half_extent": [0.1]}]}"#,
            &[],
            "malformed",
        ),
        (
            r#"{"workspace": [[0,0],[1,0],[1,1]], "agents": [], "extra": 1}"#,
            &[],
            "unknown field",
        ),
        (
            r#"{"workspace": [[0,0],[1,0],[1,1]], "agents": []}"#,
            &["--tolerance", "0"],
            "--tolerance",
        ),
        (
            r#"{"workspace": [[0,0],[1,0],[1,1]], "agents": []}"#,
            &["--tolerance", "NaN"],
            "--tolerance",
        ),
        (
            r#"{"workspace": [[0,0],[1,0],[1,1]], "agents": []}"#,
            &["--input", "/nonexistent/x.json"],
            "cannot read",
        ),
        (
            r#"{"workspace": [[0,0],[1,0],[1,1]], "agents": []}"#,
            &["--svg", "/nonexistent/dir/x.svg"],
            "cannot write",
        ),
    ];
    for (input, extra, needle) in cases {
        let mut args = vec!["cells"];
        args.extend_from_slice(extra);
        let (code, out, err) = gvdeploy(&args, input);
        assert_eq!(code, 2, "{input} {extra:?}: {err}");
        assert!(
            err.contains(needle),
            "{input}: expected '{needle}' in: {err}"
        );
        assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
        assert!(!err.contains("panicked"));
        assert!(out.is_empty(), "nothing printed on error");
    }
}
