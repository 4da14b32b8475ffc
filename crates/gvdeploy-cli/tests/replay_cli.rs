//! `gvdeploy replay` and `gvdeploy run --replay`: one self-contained page (no address of any
//! network in it), under 5 MB, whose embedded record matches `steps.jsonl`, and whose script
//! runs to the last frame without an exception in a minimal DOM under Node, where Node is
//! installed (tests/browser_cli.rs drives it in a real browser); a fleet recorded in part carries
//! every agent's position from `positions.csv`.

mod common;

use common::{examples, gvdeploy, run_with_replay, scratch, stderr};
use std::path::Path;

/// The data embedded in a page.
fn data(page: &str) -> serde_json::Value {
    let start = page.find("const D = ").expect("the page's data") + "const D = ".len();
    let end = start + page[start..].find(";\n").expect("the data's end");
    serde_json::from_str(&page[start..end]).expect("the data is JSON")
}

fn node_runs(page: &Path) -> Option<String> {
    let script = page.with_extension("js");
    let text = std::fs::read_to_string(page).ok()?;
    let (i, j) = (text.find("<script>")? + 8, text.find("</script>")?);
    std::fs::write(&script, &text[i..j]).ok()?;
    let dom = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/replay/fakedom.js");
    let out = std::process::Command::new("node")
        .arg(dom)
        .arg(&script)
        .output()
        .ok()?;
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(String::from_utf8_lossy(&out.stdout).into_owned())
}

#[test]
fn the_papers_run_writes_a_self_contained_replay() {
    let dir = scratch("replay-paper");
    run_with_replay(None, &dir, &[]);
    let page = std::fs::read_to_string(dir.join("replay.html")).unwrap();
    assert!(page.len() < 5 << 20, "{} bytes", page.len());
    assert!(!page.contains("http://") && !page.contains("https://") && !page.contains(" src="));
    let d = data(&page);
    let steps = std::fs::read_to_string(dir.join("steps.jsonl")).unwrap();
    assert_eq!(d["t"].as_array().unwrap().len(), steps.lines().count());
    assert_eq!(d["agents"].as_array().unwrap().len(), 4);
    // the last frame's real positions are steps.jsonl's, to a tenth of a millimetre
    let last: serde_json::Value = serde_json::from_str(steps.lines().last().unwrap()).unwrap();
    for (i, a) in last["agents"].as_array().unwrap().iter().enumerate() {
        let f = &d["steps"][d["t"].as_array().unwrap().len() - 1][i];
        for c in 0..2 {
            let (x, y) = (f[c].as_f64().unwrap(), a["real"][c].as_f64().unwrap());
            assert!((x - y).abs() <= 5e-5, "agent {i}: {x} vs {y}");
        }
        // the tightened cell lies inside the cell: its vertices have a margin of at least 0
        assert!(f[8].as_f64().unwrap() >= 0.0);
        assert!(f[11].as_array().unwrap().len() >= 6);
    }
    assert_eq!(d["faults"][0]["agent"], 4);
    if let Some(report) = node_runs(&dir.join("replay.html")) {
        assert!(
            report.contains("frames 151 agents 4") && report.contains("t = 30.0 s"),
            "{report}"
        );
    }
}

#[test]
fn a_coverage_run_shades_its_moving_density_under_the_cells() {
    use base64::Engine;
    let dir = scratch("replay-coverage");
    run_with_replay(Some(&examples().join("coverage.toml")), &dir, &[]);
    let page = std::fs::read_to_string(dir.join("replay.html")).unwrap();
    let d = data(&page);
    let h = &d["density"];
    let (p, times) = (
        h["pixels"].as_u64().unwrap() as usize,
        h["times"].as_array().unwrap(),
    );
    // a moving density: key times from the first step to the last
    assert_eq!(times.len(), 40);
    let t = d["t"].as_array().unwrap();
    assert_eq!(times[0], t[0]);
    assert!((times[39].as_f64().unwrap() - t[t.len() - 1].as_f64().unwrap()).abs() < 1e-3);
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(h["values"].as_str().unwrap())
        .unwrap();
    assert_eq!(bytes.len(), 40 * p * p);
    assert_eq!(bytes.iter().max(), Some(&255));
    // the brightest pixel of the first key time is where the density is largest then: next to
    // one of the scenario's features, and it moves with them
    let first = &bytes[..p * p];
    let last = &bytes[39 * p * p..];
    assert_ne!(first, last, "the features move");
    assert!(
        page.contains("D.density") && d["title"].as_str().unwrap().contains("importance density")
    );
    if let Some(report) = node_runs(&dir.join("replay.html")) {
        assert!(report.contains("agents 10"), "{report}");
    }
    // a run without a density: no shading, and not its code
    let paper = scratch("replay-no-density");
    run_with_replay(None, &paper, &["--duration", "2"]);
    let page = std::fs::read_to_string(paper.join("replay.html")).unwrap();
    assert!(data(&page)["density"].is_null() && !page.contains("D.density"));
}

#[test]
fn replay_of_a_run_directory_and_its_errors() {
    let dir = scratch("replay-fleet20");
    let file = examples().join("fleet20.toml");
    let out = gvdeploy(&[
        "run",
        file.to_str().unwrap(),
        "--quiet",
        "--duration",
        "5",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let page = dir.join("page.html");
    let out = gvdeploy(&[
        "replay",
        dir.to_str().unwrap(),
        "-o",
        page.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let d = data(&std::fs::read_to_string(&page).unwrap());
    assert_eq!(d["agents"].as_array().unwrap().len(), 20);
    assert_eq!(d["t"].as_array().unwrap().len(), 26);
    if let Some(report) = node_runs(&page) {
        assert!(report.contains("agents 20"), "{report}");
    }
    // a directory without a run: one line, exit 2, nothing written
    let empty = scratch("replay-empty");
    let out = gvdeploy(&["replay", empty.to_str().unwrap()]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("scenario.toml") && err.lines().count() == 1,
        "{err}"
    );
    assert!(!empty.join("replay.html").exists());
}

#[test]
fn a_fleet_recorded_in_part_replays_every_agents_position() {
    let dir = scratch("replay-compact");
    let file = dir.join("part.toml");
    let text = "duration = 2.0\n[fleet]\ncount = 6\n[plant]\nkind = \"integrator\"\n[output]\ndetail_agents = [5, 2]\n";
    std::fs::write(&file, text).unwrap();
    let out_dir = dir.join("out");
    run_with_replay(Some(&file), &out_dir, &[]);
    let d = data(&std::fs::read_to_string(out_dir.join("replay.html")).unwrap());
    assert_eq!(d["compact"]["detail"], serde_json::json!([2, 5]));
    use base64::Engine;
    let bytes = (base64::engine::general_purpose::STANDARD)
        .decode(d["compact"]["real"].as_str().unwrap())
        .unwrap();
    let real: Vec<f32> = (bytes.chunks(4))
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    let steps = d["t"].as_array().unwrap().len();
    assert_eq!(real.len(), steps * 6 * 2);
    // every row of positions.csv, read here on its own, is in the page as the nearest f32
    let csv = std::fs::read_to_string(out_dir.join("positions.csv")).unwrap();
    let rows: Vec<Vec<f64>> = (csv.lines().skip(1))
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), steps * 6);
    for (k, row) in rows.iter().enumerate() {
        let (step, agent) = (k / 6, row[1] as usize - 1);
        assert!((row[0] - d["t"][step].as_f64().unwrap()).abs() < 1e-4);
        for c in 0..2 {
            assert_eq!(
                real[(step * 6 + agent) * 2 + c],
                row[2 + c] as f32,
                "row {k}"
            );
        }
    }
    if let Some(report) = node_runs(&out_dir.join("replay.html")) {
        assert!(report.contains("agents 6"), "{report}");
    }
    // a paper-sized fleet recorded in full carries no compact record
    let full = scratch("replay-full");
    run_with_replay(None, &full, &["--duration", "1"]);
    let d = data(&std::fs::read_to_string(full.join("replay.html")).unwrap());
    assert!(d["compact"].is_null());
}

#[test]
fn the_run_animates_into_a_gif_and_refuses_other_formats() {
    let dir = scratch("animate");
    let gif = dir.join("paper.gif");
    let out = gvdeploy(&[
        "run",
        "--quiet",
        "--duration",
        "4",
        "--animate",
        gif.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let bytes = std::fs::read(&gif).unwrap();
    assert!(bytes.starts_with(b"GIF89a") && bytes.ends_with(&[0x3b]));
    // one frame per control step of the 4 s run (21 steps, stride 1), a Graphic Control Extension each
    let frames = bytes
        .windows(3)
        .filter(|w| w == &[0x21, 0xf9, 0x04])
        .count();
    assert_eq!(frames, 21, "{frames} frames");
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert!(
        left.iter().all(|n| !n.to_string_lossy().contains(".tmp-")),
        "{left:?}"
    );
    let out = gvdeploy(&[
        "run",
        "--quiet",
        "--animate",
        dir.join("a.mp4").to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(".gif") && err.lines().count() == 1, "{err}");
}

/// `replay` of something that is not a run's output says what it is and what is allowed, in
/// one line, exit 2 (issue 34: "nope/scenario.toml is missing (rerun the scenario)").
#[test]
fn replay_of_what_is_not_a_run_says_so() {
    let dir = common::scratch("replay-not-a-run");
    let _ = std::fs::remove_dir_all(&dir);
    for (path, want) in [
        (
            dir.join("nope"),
            "does not exist; allowed: the output directory of a run",
        ),
        (
            dir.clone(),
            "has no scenario.toml, so it is not the output of a run",
        ),
    ] {
        if path == dir {
            std::fs::create_dir_all(&dir).unwrap();
        }
        let out = common::gvdeploy(&["replay", path.to_str().unwrap()]);
        let err = common::stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains(want) && err.trim().lines().count() == 1,
            "{err}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
