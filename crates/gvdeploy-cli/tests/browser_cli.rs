//! The replay page in a real browser: Debian's Chromium, headless (`scripts/setup.sh` installs
//! it; `GVDEPLOY_CHROMIUM` names another; `GVDEPLOY_SKIP_BROWSER=1` skips these tests where no
//! browser can be installed). The page of a real run loads without a script error, opens at the
//! time `?t=` asks, draws every agent's colour (the figures' palette) at its final position at
//! the last frame and not there at the first, and changes with the time asked — also for 2,000
//! agents drawn from their compact record (`examples/fleet2000.toml`). The time a frame takes is
//! printed, for docs/benchmarks.md, and asserted nowhere.
//! Screenshots of the paper's run at 13 s and 30 s are kept in `target/tmp/replay-*.png`.

mod common;

use common::{examples, gvdeploy, run_with_replay, scratch, stderr, summary};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The page's palette (the figures' one, written into the page): its `COLORS` array.
fn page_colours(html: &str) -> Vec<[u8; 3]> {
    let at = html.find("const COLORS = ").unwrap() + "const COLORS = ".len();
    let end = at + html[at..].find(']').unwrap();
    html[at + 1..end]
        .split(',')
        .map(|c| {
            let h = c.trim().trim_matches('"').trim_start_matches('#');
            let ch = |k: usize| u8::from_str_radix(&h[2 * k..2 * k + 2], 16).unwrap();
            [ch(0), ch(1), ch(2)]
        })
        .collect()
}

fn chromium() -> Option<PathBuf> {
    if std::env::var_os("GVDEPLOY_SKIP_BROWSER").is_some() {
        return None;
    }
    let path = std::env::var_os("GVDEPLOY_CHROMIUM")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("/usr/bin/chromium"));
    assert!(
        path.is_file(),
        "no browser at {}: install Debian's chromium (scripts/setup.sh does), or set GVDEPLOY_CHROMIUM, or GVDEPLOY_SKIP_BROWSER=1",
        path.display()
    );
    Some(path)
}

fn browser(chromium: &Path, page: &Path, query: &str, out: &[&str]) -> (String, String) {
    let url = format!("file://{}?{query}", page.display());
    // in a network namespace of its own where one can be made (root): the page is a file, and
    // the browser must reach nothing
    let isolated =
        (Command::new("unshare").args(["-n", "true"]).status()).is_ok_and(|s| s.success());
    let mut cmd = if isolated {
        let mut c = Command::new("unshare");
        c.arg("-n").arg(chromium);
        c
    } else {
        Command::new(chromium)
    };
    let o = cmd
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
        ])
        .args([
            "--disable-background-networking",
            "--disable-component-update",
        ])
        .args([
            "--disable-sync",
            "--hide-scrollbars",
            "--window-size=1200,800",
        ])
        .args([
            "--virtual-time-budget=5000",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .args(out)
        .arg(url)
        .output()
        .expect("chromium runs");
    assert!(
        o.status.success(),
        "chromium: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// The page's state after its script ran: `<body data-…>` attributes.
fn state(chromium: &Path, page: &Path, query: &str) -> Vec<(String, String)> {
    let (dom, log) = browser(chromium, page, query, &["--dump-dom"]);
    assert!(!log.contains("Uncaught"), "a script error: {log}");
    let body = dom
        .split("<body")
        .nth(1)
        .and_then(|b| b.split('>').next())
        .unwrap_or("");
    let attrs: Vec<(String, String)> = (body.split("data-").skip(1))
        .filter_map(|a| {
            let (k, v) = a.split_once("=\"")?;
            Some((k.to_string(), v.split('"').next()?.to_string()))
        })
        .collect();
    assert!(attrs.iter().all(|(k, _)| k != "error"), "{attrs:?}");
    assert!(
        attrs.iter().any(|(k, v)| k == "state" && v == "ready"),
        "{attrs:?}"
    );
    attrs
}

fn get<'a>(attrs: &'a [(String, String)], key: &str) -> &'a str {
    (attrs.iter())
        .find(|(k, _)| k == key)
        .map_or("", |(_, v)| v.as_str())
}

/// RGB pixels of a screenshot.
fn pixels(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let rgb = (buf[..info.buffer_size()].chunks(channels))
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    (info.width, info.height, rgb)
}

/// Whether a pixel within `r` of `(x, y)` has colour `c` (to 40 per channel).
fn has_colour(img: &(u32, u32, Vec<u8>), (x, y): (f64, f64), c: [u8; 3], r: i64) -> bool {
    let (w, h, px) = img;
    for dy in -r..=r {
        for dx in -r..=r {
            let (i, j) = (x.round() as i64 + dx, y.round() as i64 + dy);
            if i < 0 || j < 0 || i >= *w as i64 || j >= *h as i64 {
                continue;
            }
            let at = (j as usize * *w as usize + i as usize) * 3;
            if (0..3).all(|k| (px[at + k] as i32 - c[k] as i32).abs() <= 40) {
                return true;
            }
        }
    }
    false
}

/// `(scale, ox, oy)` of a screenshot: the bounding box of the black pixels of the canvas (left
/// of the side panel, above the controls) is the workspace's.
fn outline_view(img: &(u32, u32, Vec<u8>), ws: &[[f64; 2]]) -> (f64, f64, f64) {
    let (w, _, px) = img;
    let (mut lo, mut hi) = ((u32::MAX, u32::MAX), (0u32, 0u32));
    for y in 0..740u32 {
        for x in 0..820u32.min(*w) {
            let at = (y as usize * *w as usize + x as usize) * 3;
            if px[at..at + 3].iter().all(|&c| c < 40) {
                lo = (lo.0.min(x), lo.1.min(y));
                hi = (hi.0.max(x), hi.1.max(y));
            }
        }
    }
    let xmin = ws.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
    let xmax = ws.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
    let ymax = ws.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
    let scale = (hi.0 - lo.0) as f64 / (xmax - xmin);
    (
        scale,
        lo.0 as f64 - scale * xmin,
        lo.1 as f64 + scale * ymax,
    )
}

/// Every label of the page's axes lies inside the canvas, above its controls (a label cut by the
/// canvas's edge, as fleet2000's once were, or drawn under the buttons, fails).
fn labels_in_view(attrs: &[(String, String)]) {
    let room: Vec<f64> = get(attrs, "room")
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let (w, bar) = (room[0], room[2]);
    let labels = get(attrs, "axis-labels");
    assert!(
        labels.split(';').count() >= 4,
        "axes with few labels: {labels}"
    );
    for label in labels.split(';') {
        let b: Vec<f64> = label.split(' ').map(|v| v.parse().unwrap()).collect();
        assert!(
            b[0] >= 0.0 && b[1] >= 0.0 && b[2] <= w && b[3] <= bar,
            "an axis label at {b:?} leaves the canvas ({w} wide, {bar} above the controls)"
        );
    }
}

/// Drives one run's page; returns the screenshots taken (first and last frames, and `extra`).
fn drive(chromium: &Path, dir: &Path, steps: usize, extra: &[f64]) -> Vec<PathBuf> {
    let page = dir.join("replay.html");
    let s = summary(dir);
    let duration = s["duration_s"].as_f64().unwrap();
    let last = state(chromium, &page, &format!("t={duration}&bench=1"));
    assert_eq!(get(&last, "frame"), (steps - 1).to_string());
    labels_in_view(&last);
    // the frame time is a benchmark's figure (docs/benchmarks.md), not a test's bar
    let ms: f64 = get(&last, "ms-per-frame").parse().unwrap();
    println!("{ms} ms a frame");
    assert_eq!(get(&state(chromium, &page, "t=0"), "frame"), "0");
    let mut shots = Vec::new();
    for t in [0.0, duration].iter().chain(extra) {
        let shot = dir.join(format!("replay-{t}s.png"));
        let arg = format!("--screenshot={}", shot.display());
        browser(chromium, &page, &format!("t={t}"), &[&arg]);
        shots.push(shot);
    }
    let (first, end) = (pixels(&shots[0]), pixels(&shots[1]));
    // the screenshot's own world-to-pixel map, from the workspace's black outline (the
    // viewport of --dump-dom differs from the screenshot's, so the page's cannot be used)
    let ws: Vec<[f64; 2]> = (s["workspace"].as_array().unwrap().iter())
        .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
        .collect();
    let (scale, ox, oy) = outline_view(&end, &ws);
    let to_px = |p: &serde_json::Value| {
        let (x, y) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
        (ox + scale * x, oy - scale * y)
    };
    let finals = s["final"].as_array().unwrap();
    let n = finals.len();
    let colours = page_colours(&std::fs::read_to_string(&page).unwrap());
    for (i, f) in finals.iter().enumerate() {
        let c = colours[i % colours.len()];
        let at = to_px(&f["real"]);
        assert!(
            has_colour(&end, at, c, 3),
            "agent {}: not drawn at its end",
            i + 1
        );
        if n <= colours.len() {
            // its colour is nowhere near its final position before it got there
            assert!(
                !has_colour(&first, at, c, 2),
                "agent {}: drawn at its end at t = 0",
                i + 1
            );
        }
    }
    assert!(
        first.2 != end.2,
        "the frame does not change with the time asked"
    );
    shots
}

#[test]
fn the_papers_replay_in_a_headless_browser() {
    let Some(chromium) = chromium() else { return };
    let dir = scratch("browser-paper");
    run_with_replay(None, &dir, &[]);
    let shots = drive(&chromium, &dir, 151, &[13.0]);
    // the screenshots at 13 s and 30 s are the test's artefacts
    let keep = Path::new(env!("CARGO_TARGET_TMPDIR"));
    for (shot, name) in shots[1..].iter().zip(["replay-30s.png", "replay-13s.png"]) {
        std::fs::copy(shot, keep.join(name)).unwrap();
    }
    let (mid, end) = (pixels(&shots[2]), pixels(&shots[1]));
    assert!(mid.2 != end.2);
}

#[test]
fn the_replay_of_fleet20_in_a_headless_browser() {
    let Some(chromium) = chromium() else { return };
    let dir = scratch("browser-fleet20");
    let file = examples().join("fleet20.toml");
    let out = gvdeploy(&[
        "run",
        file.to_str().unwrap(),
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let out = gvdeploy(&["replay", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    drive(&chromium, &dir, 201, &[]);
}

#[test]
fn the_compact_replay_of_2000_agents_in_a_headless_browser() {
    let Some(chromium) = chromium() else { return };
    let dir = scratch("browser-fleet2000");
    run_with_replay(Some(&examples().join("fleet2000.toml")), &dir, &[]);
    // every one of the 2,000 agents in its colour at its final position, from positions.csv
    drive(&chromium, &dir, 51, &[]);
}
