//! Scenario files: the examples run safely, bad files get exit code 2 with the key named, and
//! `init` then `run` reproduces the default run.

mod common;

use common::{examples, gvdeploy, scratch as tmp};

#[test]
fn every_example_runs_and_satisfies_the_safety_monitor() {
    for name in ["paper", "hexagon8", "fleet20", "corridor"] {
        let file = examples().join(format!("{name}.toml"));
        let out_dir = tmp(name);
        let v = gvdeploy(&["validate", file.to_str().unwrap()]);
        assert!(
            v.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&v.stderr)
        );
        let out = gvdeploy(&[
            "run",
            file.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
            "--json",
            "--decimation",
            "100",
        ]);
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let margin = s["min_cell_margin"].as_f64().unwrap();
        println!(
            "{name}: {} agents, margin {margin:.4}, fallbacks {}, clamped {}",
            s["agents"], s["fallback_steps"], s["clamped_steps"]
        );
        assert!(margin >= 0.0, "{name}: margin {margin}");
        assert_eq!(s["fallback_steps"], 0, "{name}");
        // the examples finish deploying (corridor did not: its farthest agent was 5.58 m from
        // its centre at 60 s); fleet20's faults move its cells until its last seconds
        if name != "fleet20" {
            assert_eq!(s["converged"], true, "{name}: {}", s["time_to_converge_s"]);
        }
    }
}

#[test]
fn init_then_run_gives_the_default_summary() {
    let dir = tmp("init");
    let file = dir.join("scenario.toml");
    let init = gvdeploy(&["init", file.to_str().unwrap()]);
    assert!(init.status.success());
    let strip = |o: std::process::Output| {
        let mut v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v.as_object_mut().unwrap().remove("wall_time_s");
        v
    };
    let a = strip(gvdeploy(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        dir.join("a").to_str().unwrap(),
        "--json",
        "--decimation",
        "50",
    ]));
    let b = strip(gvdeploy(&[
        "run",
        "--out",
        dir.join("b").to_str().unwrap(),
        "--json",
        "--decimation",
        "50",
    ]));
    assert_eq!(a, b);
    // a second init does not overwrite
    let again = gvdeploy(&["init", file.to_str().unwrap()]);
    assert_eq!(again.status.code(), Some(2));
}

/// (file contents, text the one-line error must contain)
const BAD: &[(&str, &str)] = &[
    ("duration = ", "scenario.toml:1"),
    ("durration = 3.0", "unknown field `durration`"),
    ("[controller]\nhorizonn = 5", "horizonn"),
    ("[controller]\nhorizon = \"five\"", "controller.horizon"),
    ("duration = -1.0", "duration"),
    ("[controller]\nTs = 0.0", "controller.Ts"),
    ("[controller]\nhorizon = 0", "controller.horizon"),
    ("[controller]\nhorizon = 500", "controller.horizon"),
    (
        "[workspace]\nvertices = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0], [2.0, 1.0]]",
        "not convex",
    ),
    (
        "[workspace]\nvertices = [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]",
        "degenerate",
    ),
    (
        "[workspace]\nvertices = [[0.0, 0.0], [1.0, 1.0]]",
        "workspace",
    ),
    (
        "[workspace]\nvertices = [[0.0, 0.0], [nan, 1.0], [2.0, 0.0]]",
        "workspace",
    ),
    ("[fleet]\nhalf_extent = [-0.1, 0.2]", "fleet.half_extent"),
    ("[[agents]]\ninitial = [9.0, 0.0]", "agents[1].initial"),
    (
        "[[agents]]\ninitial = [1.0, 1.0]\n[[agents]]\ninitial = [1.1, 1.0]",
        "agent",
    ),
    ("[controller]\ngain_rho = 0.56", "rho = 0.56"),
    (
        "[workspace]\nvertices = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]",
        "workspace",
    ),
    (
        "[[faults]]\nagent = 9\nstart = 1.0\nkind = \"noise\"",
        "faults[1].agent",
    ),
    (
        "[[faults]]\nagent = 1\nstart = 1.0\nkind = \"gremlins\"",
        "faults[1].kind",
    ),
    (
        "[[faults]]\nagent = 1\nstart = -1.0\nkind = \"noise\"",
        "faults[1].start",
    ),
    (
        "[[faults]]\nagent = 1\nstart = 1.0\nkind = \"constant_bias\"\nbias = [0.5, 0.0]",
        "faults[1].bias",
    ),
    (
        "[[faults]]\nagent = 1\nstart = 1.0\nkind = \"constant_bias\"",
        "bias",
    ),
    (
        "[controller]\nterminal_lambda = 1.5",
        "controller.terminal_lambda",
    ),
    ("[controller]\ngain_lambda = 1.0", "controller.gain_lambda"),
    ("[controller]\nR = [[0.0, 0.0], [0.0, 1.0]]", "controller.R"),
    ("[controller]\nQ = [[1.0, 2.0], [0.0, 1.0]]", "controller.Q"),
    ("[controller]\nL = [[2.5, 0.0], [0.0, 1.0]]", "controller.L"),
    ("[plant]\nkind = \"blimp\"", "plant.kind"),
    ("[controller]\nv_max = [0.0, 5.0]", "controller.v_max"),
    (
        "[controller]\nobjective_rate = -0.2",
        "controller.objective_rate",
    ),
    ("[output]\ndecimation = 0", "output.decimation"),
    ("[fleet]\ncount = 0", "fleet.count"),
    (
        "[controller]\nchord_tolerance = 0.0",
        "controller.chord_tolerance",
    ),
    (
        "[controller]\nqp_solver = \"simplex\"",
        "controller.qp_solver",
    ),
    ("[plant.quadrotor]\nmass = -1.4", "plant.quadrotor.mass"),
    ("[plant.quadrotor]\nmass = 10.0", "plant.quadrotor.mass"),
    ("[fleet]\ncount = 1\n[[agents]]\n[[agents]]", "fleet.count"),
    ("duration = 0.1", "duration"),
    ("seed = -3", "seed"),
    (
        "[controller]\nv_max = [2.5, 2.5]",
        "rho must be at least about 1.13",
    ),
    (
        "[controller]\nv_max = [0.5, 0.5]\ngain_rho = 6.0",
        "controller.v_max: agent 1: no tube gain can exist",
    ),
];

#[test]
fn malformed_and_infeasible_scenarios_get_exit_code_2_naming_the_key() {
    let dir = tmp("bad");
    assert!(BAD.len() >= 25);
    for (i, (text, needle)) in BAD.iter().enumerate() {
        let case = dir.join(format!("case{i}"));
        std::fs::create_dir_all(&case).unwrap();
        let file = case.join("scenario.toml");
        std::fs::write(&file, text).unwrap();
        let out_dir = case.join("out");
        for cmd in ["validate", "run"] {
            let mut args = vec![cmd, file.to_str().unwrap()];
            if cmd == "run" {
                args.extend(["--out", out_dir.to_str().unwrap(), "--quiet"]);
            }
            let out = gvdeploy(&args);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(
                out.status.code(),
                Some(2),
                "case {i} ({cmd}) `{text}`: {err}"
            );
            assert!(
                err.contains(needle),
                "case {i} ({cmd}) `{text}`: expected `{needle}` in: {err}"
            );
            assert!(
                err.contains("scenario.toml"),
                "case {i}: the file is named: {err}"
            );
            assert_eq!(err.trim().lines().count(), 1, "case {i}: one line: {err}");
            assert!(!err.contains("panicked"));
            assert!(
                !out_dir.join("summary.json").exists(),
                "case {i}: no output left"
            );
        }
    }
}

/// Issue 21: warnings, not refusals, for a fault that never starts, a trajectory over a
/// gigabyte and a sweep whose runs are all the same; none for the paper.
#[test]
fn what_a_scenario_probably_does_not_mean_is_said_on_standard_error() {
    let dir = tmp("warnings");
    let late = dir.join("late.toml");
    std::fs::write(
        &late,
        "duration = 10.0\n[[faults]]\nagent = 1\nstart = 20.0\nkind = \"constant_bias\"\nbias = [0.1, 0.0]\n[plant]\nkind = \"integrator\"\n",
    )
    .unwrap();
    let v = gvdeploy(&["validate", late.to_str().unwrap()]);
    assert!(v.status.success());
    let err = String::from_utf8_lossy(&v.stderr);
    assert!(
        err.contains("gvdeploy: warning: faults[1] starts at 20 s, not before the run's end (10 s): it never acts"),
        "{err}"
    );
    let long = dir.join("long.toml");
    std::fs::write(
        &long,
        "duration = 30000.0\n[controller]\nguarantee = \"declared\"\n",
    )
    .unwrap();
    let v = gvdeploy(&["validate", long.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&v.stderr);
    assert!(v.status.success(), "{err}");
    assert!(
        err.contains("trajectory.csv will be about 19.2 GB"),
        "{err}"
    );
    let fixed = dir.join("fixed.toml");
    std::fs::write(
        &fixed,
        "duration = 1.0\n[[agents]]\ninitial = [-2.0, -2.0]\n[[agents]]\ninitial = [2.0, 2.0]\n[fleet]\ncount = 2\n[plant]\nkind = \"integrator\"\n",
    )
    .unwrap();
    let out = dir.join("sweep");
    let s = gvdeploy(&[
        "sweep",
        fixed.to_str().unwrap(),
        "--runs",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    let err = String::from_utf8_lossy(&s.stderr);
    assert!(s.status.success(), "{err}");
    assert!(err.contains("every run of this sweep is the same"), "{err}");
    let paper = gvdeploy(&["validate", examples().join("paper.toml").to_str().unwrap()]);
    assert!(
        paper.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&paper.stderr)
    );
}

/// Issue 21: Fig. 4 shows the agents with faults (fleet20: 1, 7, 12, 20), the paper's its agents
/// 2 and 4 (`[output] fig4_agents`), and the key is read back from the SVG's legend.
#[test]
fn fig4_shows_the_faulty_agents_unless_told_otherwise() {
    let legend = |svg: &str, agent: usize| svg.contains(&format!(">\nagent {agent}\n</text>"));
    let dir = tmp("fig4");
    let out = dir.join("fleet20");
    let run = gvdeploy(&[
        "run",
        examples().join("fleet20.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--duration",
        "2",
        "--quiet",
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let svg = std::fs::read_to_string(out.join("fig4.svg")).unwrap();
    for a in [1, 7, 12, 20] {
        assert!(legend(&svg, a), "agent {a}");
    }
    assert!(!legend(&svg, 2));
    let out = dir.join("paper");
    let run = gvdeploy(&[
        "run",
        examples().join("paper.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--duration",
        "1",
        "--quiet",
    ]);
    assert!(run.status.success());
    let svg = std::fs::read_to_string(out.join("fig4.svg")).unwrap();
    assert!(legend(&svg, 2) && legend(&svg, 4) && !legend(&svg, 1) && !legend(&svg, 3));
}

/// Counts in the singular where there is one, the plant named as `run` names it, and a single
/// agent without a distance to nobody (issue 34's "1 faults", "Quadrotor plant", "inf m").
#[test]
fn texts_count_in_words_and_name_the_plant_as_run_does() {
    let dir = tmp("one-agent");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("one.toml");
    std::fs::write(
        &file,
        "duration = 1.0\n[fleet]\ncount = 1\n[plant]\nkind = \"integrator\"\n",
    )
    .unwrap();
    let text = |out: std::process::Output| String::from_utf8_lossy(&out.stdout).into_owned();
    let v = text(gvdeploy(&["validate", file.to_str().unwrap()]));
    assert!(
        v.contains("ok — 1 agent, 0 faults, point-mass plant,"),
        "{v}"
    );
    let paper = text(gvdeploy(&[
        "validate",
        examples().join("paper.toml").to_str().unwrap(),
    ]));
    assert!(
        paper.contains("ok — 4 agents, 1 fault, quadrotor plant,"),
        "{paper}"
    );
    let out = dir.join("out");
    let r = text(gvdeploy(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]));
    assert!(
        r.starts_with("1 agent, point-mass plant,") && r.contains(", no other agent,"),
        "{r}"
    );
    assert!(!r.contains("inf m"), "{r}");
    let _ = std::fs::remove_dir_all(&dir);
}
