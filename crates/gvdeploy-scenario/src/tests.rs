//! Scenario parsing without a process: the paper's file is the paper's scenario, keys are
//! placed on their lines, and the library's errors come back naming the file's keys.

use super::*;
use gvdeploy::geometry::Vec2;
use gvdeploy::sim::{FaultKind, Param, PlantModel};

const PAPER: &str = include_str!("../../../examples/paper.toml");

#[test]
fn the_papers_file_is_the_papers_scenario() {
    let file = parse(PAPER, "paper.toml").unwrap();
    assert_eq!(file.scenario, Scenario::paper());
    // the file-less run's outputs: the defaults, with the paper's Fig. 4 agents 2 and 4
    assert_eq!(file.output, crate::ScenarioFile::paper().output);
    assert_eq!(file.output.fig4_agents, Some(vec![1, 3]));
    let defaults = OutputSpec {
        fig4_agents: None,
        ..file.output.clone()
    };
    assert_eq!(defaults, OutputSpec::default());
}

#[test]
fn keys_are_placed_on_their_lines() {
    let text = "seed = 3\n\n[controller]\nhorizon = 7\n[[agents]]\nhalf_extent = [0.1, 0.1]\n[[agents]]\ninitial = [1.0, 2.0]\n";
    let file = parse(text, "s.toml").unwrap();
    assert_eq!(file.keys.line("seed"), Some(1));
    assert_eq!(file.keys.line("controller.horizon"), Some(4));
    assert_eq!(file.keys.line("agents[1].half_extent"), Some(6));
    assert_eq!(file.keys.line("agents[2].initial"), Some(8));
    assert_eq!(file.scenario.controller.agent.mpc.horizon, 7);
    assert_eq!(file.scenario.agents.len(), 2);
    // agent 2 takes the fleet's (the paper's) rectangle; its key is the fleet's
    assert_eq!(
        file.keys.key_of(Param::HalfExtent { agent: 1 }),
        "fleet.half_extent"
    );
    assert_eq!(
        file.keys.key_of(Param::HalfExtent { agent: 0 }),
        "agents[1].half_extent"
    );
}

#[test]
fn sections_convert_to_the_library_types() {
    let text = r#"
[plant]
kind = "integrator"
[fleet]
count = 3
half_extent = [0.1, 0.2]
[[faults]]
agent = 2
start = 1.5
kind = "drift"
rate = [0.01, 0.0]
[controller]
chord_tolerance = 0.01
"#;
    let file = parse(text, "s.toml").unwrap();
    let sc = &file.scenario;
    assert_eq!(sc.plant, PlantModel::PointMass);
    assert_eq!(sc.agents.len(), 3);
    assert_eq!(sc.faults[0].agent, 1);
    assert_eq!(
        sc.faults[0].kind,
        FaultKind::Drift {
            rate: gvdeploy::geometry::Vec2::new(0.01, 0.0),
            limit: gvdeploy::geometry::Vec2::new(0.1, 0.2)
        }
    );
}

/// (text, the error line must contain) for errors found before any design runs.
const BAD: &[(&str, &str)] = &[
    (
        "[controller]\nTs = 0.0",
        "s.toml:2: controller.Ts: 0 is out of range; allowed: a finite number > 0",
    ),
    (
        "\n[controller]\nhorizon = 0",
        "s.toml:3: controller.horizon: 0 is out of range",
    ),
    (
        "[fleet]\nhalf_extent = [-0.1, 0.2]",
        "s.toml:2: fleet.half_extent: [-0.1, 0.2] is out of range",
    ),
    (
        "[[agents]]\ninitial = [9.0, 0.0]",
        "s.toml:2: agents[1].initial: [9, 0] is outside the workspace",
    ),
    (
        "[[faults]]\nagent = 9\nstart = 1.0\nkind = \"noise\"",
        "s.toml:2: faults[1].agent: 9 is not an agent; allowed: 1 to 4",
    ),
    (
        "[[faults]]\nagent = 1\nstart = 1.0\nkind = \"constant_bias\"\nbias = [0.5, 0.0]",
        "s.toml:5: faults[1].bias: [0.5, 0] exceeds agent 1's rectangle",
    ),
    (
        "[controller]\nL = [[2.5, 0.0], [0.0, 1.0]]",
        "s.toml:2: controller.L: I − L must be Schur stable",
    ),
    (
        "[controller]\nTs = 1e-7",
        "s.toml:2: controller.Ts: 30 s of Ts = 0.0000001 s is 3e8 control steps; allowed: at most 1e7",
    ),
    (
        "duration = 1e7",
        "s.toml:1: duration: 10000000 s of Ts = 0.2 s is 5e7 control steps",
    ),
    (
        "duration = 0.1",
        "s.toml:1: duration: 0.1 s is shorter than one control period Ts = 0.2 s",
    ),
    (
        "[plant.quadrotor]\nmass = 10.0",
        "s.toml:2: plant.quadrotor.mass: hover needs duty cycles of 2.044 > 1",
    ),
    (
        "[controller]\nR = [[0.0, 0.0], [0.0, 1.0]]",
        "s.toml:2: controller.R: must be positive definite",
    ),
    (
        "[workspace]\nvertices = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]]\n[fleet]\ncount = 30\n[plant]\nkind = \"integrator\"",
        "s.toml:4: fleet.count: no random feasible start found for 30 agents",
    ),
];

#[test]
fn library_errors_name_the_files_keys() {
    for (text, want) in BAD {
        let file = parse(text, "s.toml").unwrap();
        let err = file.plan().unwrap_err().to_string();
        assert!(err.contains(want), "`{text}`: {err}");
        assert_eq!(err.lines().count(), 1);
    }
}

#[test]
fn a_key_that_its_fault_kind_does_not_use_is_refused_not_dropped() {
    let fault = |body: &str| format!("[[faults]]\nagent = 1\nstart = 1.0\n{body}");
    let cases = [
        (
            "kind = \"constant_bias\"\nbias = [0.1, 0.0]\nrate = [0.01, 0.0]",
            "s.toml:6: faults[1].rate: kind \"constant_bias\" does not use `rate`; its keys: `bias`",
        ),
        (
            "kind = \"worst_case\"\nhalf_extent = [0.1, 0.1]",
            "s.toml:5: faults[1].half_extent: kind \"worst_case\" does not use `half_extent`; its keys: none",
        ),
        (
            "kind = \"noise\"\nlimit = [0.1, 0.1]",
            "s.toml:5: faults[1].limit: kind \"noise\" does not use `limit`; its keys: `half_extent`",
        ),
    ];
    for (body, want) in cases {
        let err = parse(&fault(body), "s.toml").unwrap_err().to_string();
        assert_eq!(err, want);
    }
    assert!(parse(
        &fault("kind = \"drift\"\nrate = [0.01, 0.0]\nlimit = [0.1, 0.1]"),
        "s.toml"
    )
    .is_ok());
}

#[test]
fn toml_errors_are_one_line_with_the_key() {
    let err = parse("[controller]\nhorizon = \"five\"", "s.toml")
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("s.toml:2: controller.horizon: "), "{err}");
    let err = parse(
        "[[agents]]\n[[agents]]  # the second\ninitial = [1.0]",
        "s.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(err.starts_with("s.toml:3: agents[2].initial: "), "{err}");
    let both = "[[faults]]\nagent = 1\nstart = 1.0\nkind = \"trace\"\nfile = \"x.csv\"\nerrors = [[0.0, 0.0, 0.0]]";
    let err = parse(both, "s.toml").unwrap_err().to_string();
    assert_eq!(
        err,
        "s.toml:6: faults[1].errors: `file` and `errors` both given; a trace takes one of them"
    );
    let err = parse("[fleet]\ncount = 1.5", "s.toml")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("expected an integer") && !err.contains("i64"),
        "{err}"
    );
    // a huge line is not echoed whole
    let long = format!("x = [{}", "1, ".repeat(100_000));
    let err = parse(&long, "s.toml").unwrap_err().to_string();
    assert!(
        err.len() < 500 && err.lines().count() == 1,
        "{} bytes",
        err.len()
    );
    let err = parse("durration = 3.0\n", "s.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("unknown field `durration`"), "{err}");
    let err = parse("[plant]\nkind = \"bl\u{7}imp\"", "s.toml")
        .unwrap_err()
        .to_string();
    assert!(!err.chars().any(|c| c.is_control()), "{err:?}");
    assert_eq!(err.lines().count(), 1);
}

fn same_file(a: &ScenarioFile, b: &ScenarioFile) -> bool {
    a.scenario == b.scenario
        && a.quadrotor == b.quadrotor
        && a.output == b.output
        && a.sweep == b.sweep
}

#[test]
fn every_example_survives_to_toml_and_back_to_the_last_bit() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "toml") {
            let file = load(&p).unwrap();
            let text = to_toml(&file).unwrap();
            let back = parse(&text, "written.toml")
                .unwrap_or_else(|e| panic!("{}: {e}\n{text}", p.display()));
            assert!(same_file(&file, &back), "{}", p.display());
            n += 1;
        }
    }
    assert!(n >= 6);
}

#[test]
fn random_scenarios_survive_to_toml_and_back() {
    // a seeded campaign over every field the writer knows: awkward floats, faults of each
    // kind, optional keys on and off, both plants
    let mut rng = gvdeploy::rng::SplitMix64::new(2024);
    for case in 0..300 {
        let mut file = ScenarioFile::paper();
        let sc = &mut file.scenario;
        let mut r = |lo: f64, hi: f64| rng.range(lo, hi);
        sc.duration = r(0.2, 100.0);
        sc.seed = (r(0.0, 1.0) * 1e15) as u64;
        for a in &mut sc.agents {
            a.half_extent = Vec2::new(r(0.0, 0.4), r(0.0, 0.4));
            a.initial = (case % 2 == 0).then(|| Vec2::new(r(-4.0, 4.0), r(-4.0, 4.0)));
        }
        sc.faults = (0..case % 4)
            .map(|k| gvdeploy::sim::Fault {
                agent: k % 4,
                start: r(0.0, 30.0),
                kind: match k % 3 {
                    0 => FaultKind::ConstantBias(Vec2::new(r(-0.2, 0.2), r(-0.2, 0.2))),
                    1 => FaultKind::Drift {
                        rate: Vec2::new(r(-0.1, 0.1), r(-0.1, 0.1)),
                        limit: Vec2::new(r(0.0, 0.2), r(0.0, 0.2)),
                    },
                    _ => FaultKind::UniformNoise {
                        half_extent: Vec2::new(r(0.0, 0.2), r(0.0, 0.2)),
                    },
                },
                beyond_rectangle: k == 2,
            })
            .collect();
        let c = &mut sc.controller;
        c.tube.ts = r(0.05, 0.5);
        c.tube.gain_rho = r(0.1, 0.99);
        c.agent.mpc.horizon = 1 + case % 20;
        c.agent.mpc.q[(0, 1)] = r(-1.0, 1.0);
        c.agent.mpc.input_change = (case % 3 == 0).then(|| r(0.01, 2.0));
        c.comm_range = (case % 5 == 0).then(|| r(1.0, 20.0));
        c.h_max = (case % 7 == 0).then(|| r(0.3, 1.0));
        if case % 2 == 1 {
            c.agent.approximation = gvdeploy::voronoi::CellApproximation::Tolerance(r(1e-4, 0.1));
        }
        if case % 3 == 1 {
            sc.plant = PlantModel::PointMass;
            file.quadrotor.mass = r(0.1, 2.0);
        }
        file.output.decimation = 1 + case % 9;
        file.output.detail_agents = (case % 4 == 0).then(|| vec![0, 2]);
        file.output.directory = format!("out \"{case}\"\\x").into();
        if case % 6 == 0 {
            file.sweep.fault_start = Some((r(0.0, 5.0), r(5.0, 10.0)));
            file.sweep.workspace_jitter = Some(r(0.0, 0.5));
        }
        let text = to_toml(&file).unwrap();
        let back =
            parse(&text, "written.toml").unwrap_or_else(|e| panic!("case {case}: {e}\n{text}"));
        assert!(same_file(&file, &back), "case {case}:\n{text}");
    }
    let mut big = ScenarioFile::paper();
    big.scenario.seed = u64::MAX;
    assert!(to_toml(&big)
        .unwrap_err()
        .to_string()
        .contains("does not fit"));
}

/// The core's outcome, status and violation enums serialise by their names (feature `serde`)
/// and read back; an unknown name is refused naming the allowed ones.
#[test]
fn outcomes_statuses_and_violations_round_trip_by_name() {
    use gvdeploy::agent::{Fallback, StepOutcome};
    use gvdeploy::qp::QpStatus;
    use gvdeploy::sim::{Violation, ViolationKind};
    let outcomes = [
        StepOutcome::Optimal,
        StepOutcome::Fallback(Fallback::PlanTail),
        StepOutcome::Fallback(Fallback::Hold),
        StepOutcome::Fallback(Fallback::Recover),
    ];
    for o in outcomes {
        let text = serde_json::to_string(&o).unwrap();
        assert_eq!(text, format!("\"{}\"", o.name()));
        assert_eq!(serde_json::from_str::<StepOutcome>(&text).unwrap(), o);
    }
    for s in [
        QpStatus::Optimal,
        QpStatus::Infeasible,
        QpStatus::MaxIterations,
        QpStatus::NumericalError,
    ] {
        let text = serde_json::to_string(&s).unwrap();
        assert_eq!(serde_json::from_str::<QpStatus>(&text).unwrap(), s);
    }
    let e = serde_json::from_str::<StepOutcome>("\"fly\"").unwrap_err();
    assert!(
        e.to_string()
            .contains("allowed: optimal, plan_tail, hold, recover"),
        "{e}"
    );
    let v = Violation {
        t: 13.4,
        agent: 3,
        kind: ViolationKind::OutsideCell { margin: -0.3 },
    };
    let text = serde_json::to_string(&v).unwrap();
    assert!(text.contains("\"kind\":\"outside_cell\""), "{text}");
    assert_eq!(serde_json::from_str::<Violation>(&text).unwrap(), v);
}

/// The public functions refuse with a typed error: its kind, file, line and key, and the one
/// line the command line prints.
#[test]
fn refusals_are_typed_with_kind_file_line_and_key() {
    use crate::FileErrorKind;
    let e = crate::parse("[controller]\nhorizon = \"ten\"\n", "s.toml").unwrap_err();
    assert_eq!(e.kind, FileErrorKind::Toml);
    assert_eq!(e.key.as_deref(), Some("controller.horizon"));
    assert_eq!((e.file.as_deref(), e.line), (Some("s.toml"), Some(2)));
    let file = crate::parse("[controller]\ngain_rho = 0.56\n", "s.toml").unwrap();
    let e = file.plan().unwrap_err();
    assert_eq!(e.kind, FileErrorKind::Invalid);
    assert_eq!(
        (e.key.as_deref(), e.line),
        (Some("controller.gain_rho"), Some(2))
    );
    assert!(e
        .to_string()
        .starts_with("s.toml:2: controller.gain_rho: agent 1: the tube-gain LMIs"));
    assert!(e.what.starts_with("agent 1: the tube-gain LMIs"));
    let e = crate::load(std::path::Path::new("/nonexistent/s.toml")).unwrap_err();
    assert_eq!((e.kind, e.key.as_deref()), (FileErrorKind::Read, None));
    assert!(e.to_string().starts_with("cannot read /nonexistent/s.toml"));
}

/// `summary.json` reads back to the same summary, and writes again to the same text.
#[test]
fn a_summary_reads_back_as_written() {
    use crate::summary::{Progress, Summary};
    use gvdeploy::sim::{PlantModel, Scenario, Simulation};
    let mut sc = Scenario::paper();
    sc.duration = 2.0;
    sc.plant = PlantModel::PointMass;
    let mut sim = Simulation::flown(sc.clone().plan().unwrap(), |_| 0).unwrap();
    let mut progress = Progress::new(sc.controller.ts());
    while !sim.finished() {
        progress.observe(sim.step());
    }
    let s = Summary::new(
        &sc,
        sim.monitor(),
        &progress,
        sim.last_record(),
        sim.total_steps(),
        0,
        0.5,
    );
    let text = serde_json::to_string_pretty(&s).unwrap();
    let back = Summary::parse(&text).unwrap();
    assert_eq!(back, s);
    assert_eq!(serde_json::to_string_pretty(&back).unwrap(), text);
}

#[test]
fn obstacles_read_write_back_and_are_refused_at_their_line() {
    let town = include_str!("../../../examples/town.toml");
    let file = parse(town, "town.toml").unwrap();
    assert_eq!(file.scenario.obstacles.len(), 5);
    // written back (scenario.toml) and read again: the same scenario
    let again = parse(&to_toml(&file).unwrap(), "scenario.toml").unwrap();
    assert_eq!(again.scenario, file.scenario);
    // none: no [[obstacles]] in the written file
    assert!(!to_toml(&parse(PAPER, "paper.toml").unwrap())
        .unwrap()
        .contains("obstacles"));
    let outside = town.replacen(
        "[[-2.5, -2.0], [2.5, -2.0]",
        "[[-22.5, -2.0], [2.5, -2.0]",
        1,
    );
    let e = parse(&outside, "t.toml")
        .unwrap()
        .plan()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("t.toml:16: obstacles[1].vertices: the obstacle is not inside"),
        "{e}"
    );
    let concave =
        "[[obstacles]]\nvertices = [[0.0, 0.0], [2.0, 0.0], [1.0, 0.5], [2.0, 2.0], [0.0, 2.0]]\n";
    let e = parse(concave, "c.toml").unwrap_err().to_string();
    assert!(
        e.contains("c.toml:2: obstacles[1].vertices: the obstacle is not convex"),
        "{e}"
    );
}

#[test]
fn an_endless_file_is_refused_at_its_limit_not_read_until_memory_runs_out() {
    let zero = std::path::Path::new("/dev/zero");
    if !zero.exists() {
        return;
    }
    let err = load(zero).unwrap_err().to_string();
    assert!(err.contains("/dev/zero is larger than 64 MiB"), "{err}");
}
