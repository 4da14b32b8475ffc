//! Issue 37 from the command line: `examples/coverage.toml` as shipped reports the locational
//! cost at every step, and it agrees with a fine-grid integration written here from the file's
//! own numbers (read with the `toml` crate, the density's formula written out again: nothing
//! shared with the library's cubature); without a `[density]` nothing is added.

mod common;

use common::{examples, gvdeploy, scratch, stderr};

/// The file's density at `q`, time `t`: floor + Σ w N(q; μ + v t, Σ).
fn density(file: &toml::Value, q: [f64; 2], t: f64) -> f64 {
    let d = &file["density"];
    let mut v = d["floor"].as_float().unwrap();
    for g in d["gaussians"].as_array().unwrap() {
        let pair = |key: &str| {
            g.get(key)
                .and_then(|p| p.as_array())
                .map(|p| [p[0].as_float().unwrap(), p[1].as_float().unwrap()])
        };
        let cov = match (pair("sigma"), g.get("covariance")) {
            (Some(s), _) => [[s[0] * s[0], 0.0], [0.0, s[1] * s[1]]],
            (None, Some(c)) => {
                let row = |i: usize| {
                    let r = c[i].as_array().unwrap();
                    [r[0].as_float().unwrap(), r[1].as_float().unwrap()]
                };
                [row(0), row(1)]
            }
            _ => panic!("a gaussian without sigma or covariance"),
        };
        let (m, vel) = (
            pair("mean").unwrap(),
            pair("velocity").unwrap_or([0.0, 0.0]),
        );
        let w = g.get("weight").and_then(|w| w.as_float()).unwrap_or(1.0);
        let d = [q[0] - m[0] - vel[0] * t, q[1] - m[1] - vel[1] * t];
        let det = cov[0][0] * cov[1][1] - cov[0][1] * cov[1][0];
        let inv = [
            [cov[1][1] / det, -cov[0][1] / det],
            [-cov[1][0] / det, cov[0][0] / det],
        ];
        let quad = d[0] * (inv[0][0] * d[0] + inv[0][1] * d[1])
            + d[1] * (inv[1][0] * d[0] + inv[1][1] * d[1]);
        v += w * (-0.5 * quad).exp() / (std::f64::consts::TAU * det.sqrt());
    }
    v
}

/// `gvdeploy run FILE --out OUT --quiet`.
fn run_quiet(file: &std::path::Path, out: &std::path::Path) -> std::process::Output {
    gvdeploy(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ])
}

/// The real positions of a `steps.jsonl` line.
fn reals(line: &serde_json::Value) -> Vec<[f64; 2]> {
    (line["agents"].as_array().unwrap().iter())
        .map(|a| {
            [
                a["real"][0].as_f64().unwrap(),
                a["real"][1].as_f64().unwrap(),
            ]
        })
        .collect()
}

/// `∫ min_i ‖q − x_i‖² φ(q) dq` over the square `[−5, 5]²` by a 1000 × 1000 midpoint grid.
fn grid_cost(real: &[[f64; 2]], phi: impl Fn([f64; 2]) -> f64) -> f64 {
    let step = 0.01;
    let mut sum = 0.0;
    for i in 0..1000 {
        for j in 0..1000 {
            let q = [
                -5.0 + (i as f64 + 0.5) * step,
                -5.0 + (j as f64 + 0.5) * step,
            ];
            let near = (real
                .iter()
                .map(|p| (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)))
            .fold(f64::INFINITY, f64::min);
            sum += near * phi(q) * step * step;
        }
    }
    sum
}

#[test]
fn the_reported_coverage_cost_matches_a_fine_grid() {
    let dir = scratch("coverage");
    let path = examples().join("coverage.toml");
    let out = dir.join("out");
    let run = run_quiet(&path, &out);
    assert!(run.status.success(), "{}", stderr(&run));
    let file: toml::Value = toml::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let steps = std::fs::read_to_string(out.join("steps.jsonl")).unwrap();
    let lines: Vec<serde_json::Value> = steps
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert!(lines.iter().all(|l| l["coverage_cost"].is_f64()));
    // the example's square, a 1000 × 1000 midpoint grid, at the start, a middle and the end
    for line in [&lines[0], &lines[lines.len() / 2], &lines[lines.len() - 1]] {
        let t = line["t"].as_f64().unwrap();
        let grid = grid_cost(&reals(line), |q| density(&file, q, t));
        let reported = line["coverage_cost"].as_f64().unwrap();
        assert!(
            (reported - grid).abs() <= 0.01 * grid,
            "t {t}: reported {reported}, grid {grid}"
        );
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let last = lines.last().unwrap()["coverage_cost"].as_f64().unwrap();
    assert_eq!(summary["coverage_cost_final"].as_f64(), Some(last));
    assert!(summary["coverage_cost_ratio"].as_f64().unwrap() >= 1.0 - 1e-9);
    assert!(summary["safe"].as_bool().unwrap());
    // each agent's distance to the centroid it aims at, which convergence is judged by
    let last_agents = lines.last().unwrap()["agents"].as_array().unwrap().clone();
    for (f, a) in summary["final"]
        .as_array()
        .unwrap()
        .iter()
        .zip(&last_agents)
    {
        assert_eq!(f["centroid"], a["centroid"]);
        let (n, c) = (&f["nominal"], &f["centroid"]);
        let d = ((n[0].as_f64().unwrap() - c[0].as_f64().unwrap()).powi(2)
            + (n[1].as_f64().unwrap() - c[1].as_f64().unwrap()).powi(2))
        .sqrt();
        assert!((f["dist_nominal_centroid"].as_f64().unwrap() - d).abs() < 1e-12);
    }
    // seen: the density under the cells of Fig. 3, the cost against time
    let fig3 = std::fs::read_to_string(out.join("fig3.svg")).unwrap();
    assert!(fig3.contains("importance density") && fig3.contains("centroids aimed at"));
    let cost = std::fs::read_to_string(out.join("coverage.svg")).unwrap();
    assert!(cost.contains("locational cost") && out.join("coverage.png").exists());
}

#[test]
fn a_scenario_without_a_density_reports_no_cost() {
    let dir = scratch("coverage-none");
    let out = dir.join("out");
    let path = examples().join("fleet16.toml");
    let run = run_quiet(&path, &out);
    assert!(run.status.success(), "{}", stderr(&run));
    let steps = std::fs::read_to_string(out.join("steps.jsonl")).unwrap();
    assert!(!steps.contains("coverage_cost") && !steps.contains("centroid"));
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(!summary.contains("coverage_cost") && !summary.contains("centroid"));
    assert!(!out.join("coverage.svg").exists());
    let fig3 = std::fs::read_to_string(out.join("fig3.svg")).unwrap();
    assert!(!fig3.contains("importance density") && fig3.contains("Chebyshev centres"));
}

#[test]
fn bad_densities_are_refused_with_their_key_and_line() {
    let dir = scratch("coverage-bad");
    let cases = [
        ("[density]\nkind = \"gaussians\"\nfloor = 0.1\n[[density.gaussians]]\nmean = [0.0, 0.0]\nsigma = [0.0, 1.0]\n", "density.gaussians[1].sigma: [0, 1] is out of range"),
        ("[density]\nkind = \"gaussians\"\n[[density.gaussians]]\nmean = [0.0, 0.0]\nsigma = [1.0, 1.0]\nweight = -2.0\n", "density.gaussians[1].weight"),
        ("[density]\nkind = \"heat\"\n", "density.kind: \"heat\" is not a density; allowed: \"uniform\", \"gaussians\""),
        ("[density]\nkind = \"gaussians\"\n", "the density is zero everywhere"),
        ("[controller]\nobjective = \"centre\"\n", "controller.objective: \"centre\" is not a known objective; allowed: \"chebyshev\", \"centroid\""),
    ];
    for (k, (text, says)) in cases.iter().enumerate() {
        let file = dir.join(format!("bad{k}.toml"));
        std::fs::write(&file, text).unwrap();
        let run = gvdeploy(&["validate", file.to_str().unwrap()]);
        assert_eq!(run.status.code(), Some(2), "{text}");
        assert!(
            stderr(&run).contains(says),
            "{says:?} not in {}",
            stderr(&run)
        );
    }
}

/// `kind = "grid"`: a raster from a CSV (the northmost row first) over an extent; the reported
/// cost against a fine grid of the same raster read here, `scenario.toml` (the raster inline)
/// flying the same steps, and the refusals at their keys.
#[test]
fn a_raster_density_from_a_csv_reports_its_cost_and_round_trips() {
    let dir = scratch("coverage-grid");
    let (rows, cols) = (8usize, 10usize);
    let value = |r: usize, c: usize| 0.01 + ((r * 7 + c * 3) % 11) as f64 / 10.0;
    let csv: Vec<String> = (0..rows)
        .map(|r| {
            (0..cols)
                .map(|c| format!("{}", value(r, c)))
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect();
    std::fs::write(dir.join("map.csv"), csv.join("\n") + "\n").unwrap();
    let file = dir.join("grid.toml");
    std::fs::write(&file, "duration = 3.0\nseed = 2\n[fleet]\ncount = 5\nhalf_extent = [0.2, 0.2]\n[plant]\nkind = \"integrator\"\n[controller]\nobjective = \"centroid\"\n[density]\nkind = \"grid\"\nfile = \"map.csv\"\nextent = [[-5.0, -5.0], [5.0, 5.0]]\n").unwrap();
    let out = dir.join("out");
    let run = run_quiet(&file, &out);
    assert!(run.status.success(), "{}", stderr(&run));
    let steps = std::fs::read_to_string(out.join("steps.jsonl")).unwrap();
    let last: serde_json::Value = serde_json::from_str(steps.lines().last().unwrap()).unwrap();
    // the raster at q: row 0 of the file is the north
    let phi = |q: [f64; 2]| {
        let c = (((q[0] + 5.0) / 10.0 * cols as f64) as usize).min(cols - 1);
        let r = (((5.0 - q[1]) / 10.0 * rows as f64) as usize).min(rows - 1);
        value(r, c)
    };
    let grid = grid_cost(&reals(&last), phi);
    let reported = last["coverage_cost"].as_f64().unwrap();
    assert!(
        (reported - grid).abs() <= 0.01 * grid,
        "reported {reported}, grid {grid}"
    );
    // the scenario as written (the raster inline) flies the same
    let again = dir.join("again");
    let scenario = out.join("scenario.toml");
    let run = run_quiet(&scenario, &again);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(
        std::fs::read(out.join("steps.jsonl")).unwrap()
            == std::fs::read(again.join("steps.jsonl")).unwrap()
    );
    let text = std::fs::read_to_string(&file).unwrap();
    let cases = [
        (
            text.replace("[[-5.0, -5.0]", "[[-4.0, -5.0]"),
            "density.extent: the grid does not cover the workspace",
        ),
        (
            text.replace("file = \"map.csv\"", "values = [[1.0, 2.0], [3.0]]"),
            "density.values: row 2 has 1 values, the first 2",
        ),
        (
            text.replace("file = \"map.csv\"", "values = [[1.0, -2.0]]"),
            "density.values: row 1, column 2: -2 is not a finite value",
        ),
        (text.replace("map.csv", "missing.csv"), "density.file"),
    ];
    for (k, (bad, says)) in cases.iter().enumerate() {
        let path = dir.join(format!("bad{k}.toml"));
        std::fs::write(&path, bad).unwrap();
        let run = gvdeploy(&["validate", path.to_str().unwrap()]);
        assert_eq!(run.status.code(), Some(2));
        assert!(
            stderr(&run).contains(says),
            "{says:?} not in {}",
            stderr(&run)
        );
    }
}
