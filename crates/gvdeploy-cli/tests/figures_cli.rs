//! Issue 21: figures that explain — one palette read back from Fig. 3's key (SVG) and from the
//! replay page, pairwise distinct for twenty agents; numbered agents past twenty; the key beside
//! the plot with every line style; Fig. 2 with its position and input sets on their own axes.

mod common;

use common::{gvdeploy, scratch};
use std::path::Path;

/// `(colour, label)` of each swatch of an SVG key: a `<rect … fill="#RRGGBB"` followed by its
/// `<text>` label.
fn swatches(svg: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for chunk in svg.split("<rect ").skip(1) {
        let Some(at) = chunk.find("fill=\"#") else {
            continue;
        };
        let colour = chunk[at + 7..at + 13].to_lowercase();
        // the label: the text element right after the rectangle
        let rest = &chunk[at..];
        let Some(text) = rest.find("/>\n<text").map(|k| &rest[k + 3..]) else {
            continue;
        };
        if let (Some(open), Some(close)) = (text.find(">\n"), text.find("\n</text>")) {
            if open < close {
                out.push((colour, text[open + 2..close].to_string()));
            }
        }
    }
    out
}

/// The replay page's palette: its `COLORS` array.
fn replay_colours(html: &str) -> Vec<String> {
    let at = html.find("const COLORS = ").unwrap() + "const COLORS = ".len();
    let end = at + html[at..].find(']').unwrap();
    html[at + 1..end]
        .split(',')
        .map(|c| {
            c.trim()
                .trim_matches('"')
                .trim_start_matches('#')
                .to_lowercase()
        })
        .collect()
}

/// CIE L*a*b* of an sRGB colour `rrggbb` (D65).
fn lab(hex: &str) -> [f64; 3] {
    let ch = |k: usize| {
        let u = f64::from(u8::from_str_radix(&hex[2 * k..2 * k + 2], 16).unwrap()) / 255.0;
        if u > 0.04045 {
            ((u + 0.055) / 1.055).powf(2.4)
        } else {
            u / 12.92
        }
    };
    let (r, g, b) = (ch(0), ch(1), ch(2));
    let x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
    let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    let z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
    let f = |t: f64| {
        if t > 0.008856 {
            t.cbrt()
        } else {
            7.787 * t + 16.0 / 116.0
        }
    };
    [
        116.0 * f(y) - 16.0,
        500.0 * (f(x) - f(y)),
        200.0 * (f(y) - f(z)),
    ]
}

fn run(dir: &Path, file: &str, text: &str, extra: &[&str]) {
    let path = dir.join(file);
    std::fs::write(&path, text).unwrap();
    let out_dir = dir.join(file.trim_end_matches(".toml"));
    let mut args = vec![
        "run",
        path.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "--quiet",
    ];
    args.extend(extra);
    let out = gvdeploy(&args);
    assert!(out.status.success(), "{}", common::stderr(&out));
}

#[test]
fn one_palette_for_the_figures_and_the_replay_distinct_for_twenty_agents() {
    let dir = scratch("palette");
    let twenty = "duration = 1.0\n[workspace]\nvertices = [[-15, -15], [15, -15], [15, 15], [-15, 15]]\n[fleet]\ncount = 20\n[plant]\nkind = \"integrator\"\n";
    run(&dir, "twenty.toml", twenty, &["--replay"]);
    let svg = std::fs::read_to_string(dir.join("twenty/fig3.svg")).unwrap();
    let html = std::fs::read_to_string(dir.join("twenty/replay.html")).unwrap();
    let key: Vec<(String, String)> = swatches(&svg)
        .into_iter()
        .filter(|(_, l)| l.starts_with("agent "))
        .collect();
    let page = replay_colours(&html);
    assert_eq!(key.len(), 20, "{key:?}");
    assert!(page.len() >= 20);
    for (i, (colour, label)) in key.iter().enumerate() {
        assert_eq!(label, &format!("agent {}", i + 1));
        assert_eq!(
            colour,
            &page[i],
            "agent {}: Fig. 3 and the replay differ",
            i + 1
        );
    }
    for i in 0..20 {
        for j in 0..i {
            let (a, b) = (lab(&page[i]), lab(&page[j]));
            let de = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
            assert!(de >= 20.0, "agents {} and {}: ΔE {de:.1}", j + 1, i + 1);
        }
    }
    // the key says what each line style is
    for style in [
        "final cell",
        "tightened cell (cell ⊖ tube)",
        "real path",
        "nominal path",
        "Chebyshev centres",
        "start",
        "last Chebyshev centre",
    ] {
        assert!(svg.contains(&format!(">\n{style}\n</text>")), "{style}");
    }
    // past twenty agents, the figure numbers them instead of a key of repeated colours
    let more = twenty.replace("count = 20", "count = 24");
    run(&dir, "more.toml", &more, &[]);
    let svg = std::fs::read_to_string(dir.join("more/fig3.svg")).unwrap();
    assert!(!svg.contains(">\nagent 1\n</text>"));
    for k in [1, 21, 24] {
        assert!(
            svg.contains(&format!(">\n{k}\n</text>")),
            "agent {k}'s number"
        );
    }
}

#[test]
fn fig2_draws_errors_in_metres_and_inputs_in_metres_per_second() {
    let dir = scratch("fig2");
    let svg = dir.join("fig2.svg");
    let out = gvdeploy(&["design", "--svg", svg.to_str().unwrap()]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let svg = std::fs::read_to_string(svg).unwrap();
    for text in [
        "x [m]",
        "v_x [m/s]",
        "S̃ ⊕ S (tube)",
        "K S (feedback inputs)",
        "U ⊖ K S (nominal inputs)",
    ] {
        assert!(svg.contains(&format!(">\n{text}\n</text>")), "{text}");
    }
    // one SVG document, not two
    assert_eq!(svg.matches("</svg>").count(), 1);
    // the nested sets are filled opaque (translucent fills blend where they overlap into colours
    // the key does not show), each in a colour that a key swatch shows
    let attr = |el: &str, name: &str| -> Option<String> {
        let at = el.find(&format!(" {name}=\""))? + name.len() + 3;
        Some(el[at..].split('"').next()?.to_string())
    };
    let elements = |tag: &str| -> Vec<String> {
        (svg.split(&format!("<{tag} ")).skip(1))
            .map(|e| format!(" {}", e.split('>').next().unwrap()))
            .collect()
    };
    let swatches: Vec<Option<String>> = elements("rect").iter().map(|r| attr(r, "fill")).collect();
    let fills = elements("polygon");
    assert_eq!(fills.len(), 6, "six sets");
    for p in &fills {
        assert_eq!(attr(p, "opacity").as_deref(), Some("1"), "{p}");
        assert!(
            swatches.contains(&attr(p, "fill")),
            "no key swatch shows {p}"
        );
    }
}

#[test]
fn cells_svg_numbers_the_agents() {
    let dir = scratch("cells-svg");
    let input = dir.join("in.json");
    std::fs::write(
        &input,
        r#"{"workspace": [[-5,-5],[5,-5],[5,5],[-5,5]], "agents": [{"center": [-2, -2], "half_extent": [0.3, 0.3]}, {"center": [2, 2], "half_extent": [0.3, 0.3]}, {"center": [2, -2], "half_extent": [0.5, 0.2]}]}"#,
    )
    .unwrap();
    let svg = dir.join("cells.svg");
    let out = gvdeploy(&[
        "cells",
        "--input",
        input.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let svg = std::fs::read_to_string(svg).unwrap();
    for k in 1..=3 {
        assert!(svg.contains(&format!(">\n{k}\n</text>")), "agent {k}");
    }
}

/// Obstacles have an entry of their own in Fig. 3's key, drawn as they are (dark), apart from
/// the cells' (light); a figure without obstacles has none.
#[test]
fn obstacles_have_their_own_key_entry_apart_from_the_cells() {
    let dir = scratch("obstacle-key");
    let town = std::fs::read_to_string(common::examples().join("town.toml")).unwrap();
    let town = town.replace("duration = 40.0", "duration = 2.0");
    run(&dir, "town.toml", &town, &[]);
    run(
        &dir,
        "open.toml",
        "duration = 2.0\n[plant]\nkind = \"integrator\"\n",
        &[],
    );
    let key = |name: &str| std::fs::read_to_string(dir.join(name).join("fig3.svg")).unwrap();
    let (town, open) = (key("town"), key("open"));
    for style in ["final cell", "obstacle", "tightened cell (cell ⊖ tube)"] {
        assert!(town.contains(&format!(">\n{style}\n</text>")), "{style}");
    }
    assert!(!open.contains(">\nobstacle\n</text>"));
}

/// The width and height of a PNG file (its IHDR chunk).
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (be(16), be(20))
}

/// A long thin workspace gets a strip of a figure, not a square of blank paper (the corridor's
/// 40 × 4 m once left 85 % of the canvas blank), tall enough for its whole key; and a fleet too
/// crowded for a colour key still says what its lines and dots are.
#[test]
fn fig3_fits_the_workspaces_shape_and_a_crowded_fleet_has_a_key() {
    let dir = scratch("fig3-shape");
    let corridor = std::fs::read_to_string(common::examples().join("corridor.toml")).unwrap();
    let corridor = corridor.replace("duration = 60.0", "duration = 1.0")
        + "\n[plant]\nkind = \"integrator\"\n";
    run(&dir, "corridor.toml", &corridor, &[]);
    let (w, h) = png_size(&dir.join("corridor/fig3.png"));
    assert!(h * 2 <= w, "a 40 × 4 m corridor in a {w} × {h} canvas");
    let svg = std::fs::read_to_string(dir.join("corridor/fig3.svg")).unwrap();
    // every line of the key fits (the last one is drawn)
    assert!(
        svg.contains(">\nlast Chebyshev centre\n</text>"),
        "the key is cut"
    );
    let crowded = "duration = 0.4\n[workspace]\nvertices = [[-40, -40], [40, -40], [40, 40], [-40, 40]]\n[fleet]\ncount = 150\n[plant]\nkind = \"integrator\"\n[output]\ndetail_agents = [1]\n";
    run(&dir, "crowded.toml", crowded, &[]);
    let svg = std::fs::read_to_string(dir.join("crowded/fig3.svg")).unwrap();
    for entry in ["final cell", "last real position", "real path"] {
        assert!(svg.contains(&format!(">\n{entry}\n</text>")), "{entry}");
    }
}
