//! `Scenario::plan` in the library: each invalid scenario of the command line's list of
//! malformed files, built as a `Scenario` struct, gets its typed error from `plan()` and the
//! same from `Simulation::new`.

use gvdeploy::design::{DesignError, TightenedSet};
use gvdeploy::geometry::{ConvexPolygon, GeometryError, Vec2};
use gvdeploy::plant::PointMass;
use gvdeploy::sim::{
    AgentSpec, Fault, FaultKind, Invalid, Param, PlantModel, QuadrotorParam, Scenario,
    ScenarioError, Simulation,
};
use gvdeploy::voronoi::CellApproximation;
use nalgebra::Matrix2;

type Check = fn(&ScenarioError) -> bool;

fn with(edit: impl FnOnce(&mut Scenario)) -> Scenario {
    let mut s = Scenario::paper();
    edit(&mut s);
    s
}

fn invalid(e: &ScenarioError, want: Param) -> Option<Invalid> {
    match e {
        ScenarioError::Invalid { param, reason } if *param == want => Some(*reason),
        _ => None,
    }
}

fn out_of_range(e: &ScenarioError, want: Param) -> bool {
    matches!(
        invalid(e, want),
        Some(Invalid::OutOfRange { .. } | Invalid::VectorOutOfRange { .. })
    )
}

fn square(h: f64) -> ConvexPolygon {
    ConvexPolygon::centered_box(Vec2::zeros(), Vec2::new(h, h)).unwrap()
}

/// The command line's cases that a `Scenario` can hold, by their index in its list, with the
/// typed error each must give.
fn cases() -> Vec<(usize, Scenario, Check)> {
    let fault = |kind| Fault {
        beyond_rectangle: false,
        agent: 0,
        start: 1.0,
        kind,
    };
    let noise = FaultKind::UniformNoise {
        half_extent: Vec2::new(0.2, 0.2),
    };
    vec![
        (4, with(|s| s.duration = -1.0), |e| {
            out_of_range(e, Param::Duration)
        }),
        (5, with(|s| s.controller.tube.ts = 0.0), |e| {
            out_of_range(e, Param::Ts)
        }),
        (6, with(|s| s.controller.agent.mpc.horizon = 0), |e| {
            out_of_range(e, Param::Horizon)
        }),
        (7, with(|s| s.controller.agent.mpc.horizon = 500), |e| {
            out_of_range(e, Param::Horizon)
        }),
        (
            9,
            with(|s| {
                let line = [
                    Vec2::new(0.0, 0.0),
                    Vec2::new(1.0, 1.0),
                    Vec2::new(2.0, 2.0),
                ];
                s.workspace = ConvexPolygon::from_points(&line).unwrap();
            }),
            |e| {
                matches!(
                    invalid(e, Param::Workspace),
                    Some(Invalid::DegenerateWorkspace { vertices: 2 })
                )
            },
        ),
        (
            10,
            with(|s| {
                let two = [Vec2::new(0.0, 0.0), Vec2::new(1.0, 1.0)];
                s.workspace = ConvexPolygon::from_points(&two).unwrap();
            }),
            |e| {
                matches!(
                    invalid(e, Param::Workspace),
                    Some(Invalid::DegenerateWorkspace { .. })
                )
            },
        ),
        (
            12,
            with(|s| {
                s.agents
                    .iter_mut()
                    .for_each(|a| a.half_extent = Vec2::new(-0.1, 0.2))
            }),
            |e| out_of_range(e, Param::HalfExtent { agent: 0 }),
        ),
        (
            13,
            with(|s| s.agents[0].initial = Some(Vec2::new(9.0, 0.0))),
            |e| {
                matches!(
                    invalid(e, Param::Initial { agent: 0 }),
                    Some(Invalid::OutsideWorkspace { .. })
                )
            },
        ),
        (
            14,
            with(|s| {
                s.agents.truncate(2);
                s.agents[0].initial = Some(Vec2::new(1.0, 1.0));
                s.agents[1].initial = Some(Vec2::new(1.1, 1.0));
                s.faults.clear();
            }),
            |e| matches!(e, ScenarioError::InfeasibleStart { agent: Some(_) }),
        ),
        (
            15,
            with(|s| s.controller.tube.gain_rho = 0.56),
            |e| match e {
                ScenarioError::Design {
                    agent: 0,
                    source:
                        DesignError::LmiInfeasible {
                            rho,
                            lambda,
                            rho_min: Some(min),
                        },
                } => *rho == 0.56 && *lambda == 0.1 && (min - 0.5657).abs() < 1e-3,
                _ => false,
            },
        ),
        (
            16,
            with(|s| {
                s.workspace = ConvexPolygon::rectangle(Vec2::zeros(), Vec2::new(1.0, 1.0)).unwrap()
            }),
            |e| {
                matches!(
                    e,
                    ScenarioError::Design {
                        agent: 0,
                        source: DesignError::EmptyTightenedSet {
                            set: TightenedSet::Workspace,
                            ..
                        }
                    }
                )
            },
        ),
        (
            17,
            with(|s| {
                s.faults = vec![Fault {
                    beyond_rectangle: false,
                    agent: 8,
                    ..fault(noise.clone())
                }]
            }),
            |e| {
                matches!(
                    invalid(e, Param::FaultAgent { fault: 0 }),
                    Some(Invalid::NotAnAgent { agent: 8, count: 4 })
                )
            },
        ),
        (
            19,
            with(|s| {
                s.faults = vec![Fault {
                    beyond_rectangle: false,
                    start: -1.0,
                    ..fault(noise.clone())
                }]
            }),
            |e| out_of_range(e, Param::FaultStart { fault: 0 }),
        ),
        (
            20,
            with(|s| s.faults = vec![fault(FaultKind::ConstantBias(Vec2::new(0.5, 0.0)))]),
            |e| {
                matches!(
                    invalid(e, Param::FaultBias { fault: 0 }),
                    Some(Invalid::ExceedsRectangle { agent: 0, .. })
                )
            },
        ),
        (
            22,
            with(|s| s.controller.agent.mpc.terminal_lambda = 1.5),
            |e| out_of_range(e, Param::TerminalLambda),
        ),
        (23, with(|s| s.controller.tube.gain_lambda = 1.0), |e| {
            out_of_range(e, Param::GainLambda)
        }),
        (
            24,
            with(|s| s.controller.agent.mpc.r = Matrix2::new(0.0, 0.0, 0.0, 1.0)),
            |e| {
                matches!(
                    invalid(e, Param::R),
                    Some(Invalid::NotPositiveDefinite { .. })
                )
            },
        ),
        (
            25,
            with(|s| s.controller.agent.mpc.q = Matrix2::new(1.0, 2.0, 0.0, 1.0)),
            |e| matches!(invalid(e, Param::Q), Some(Invalid::NotSymmetric)),
        ),
        (
            26,
            with(|s| s.controller.tube.l = Matrix2::new(2.5, 0.0, 0.0, 1.0)),
            |e| matches!(invalid(e, Param::L), Some(Invalid::ObserverNotSchur { spectral_radius }) if (spectral_radius - 1.5).abs() < 1e-12),
        ),
        (
            28,
            with(|s| s.controller.tube.v_max = Vec2::new(0.0, 5.0)),
            |e| out_of_range(e, Param::VMax),
        ),
        (
            29,
            with(|s| s.controller.agent.objective_rate = -0.2),
            |e| out_of_range(e, Param::ObjectiveRate),
        ),
        (31, with(|s| s.agents.clear()), |e| {
            matches!(e, ScenarioError::NoAgents)
        }),
        (
            32,
            with(|s| s.controller.agent.approximation = CellApproximation::Tolerance(0.0)),
            |e| out_of_range(e, Param::ChordTolerance),
        ),
        (
            34,
            with(|s| {
                if let PlantModel::Quadrotor(q) = &mut s.plant {
                    q.mass = -1.4;
                }
            }),
            |e| out_of_range(e, Param::Quadrotor(QuadrotorParam::Mass)),
        ),
        (
            35,
            with(|s| {
                if let PlantModel::Quadrotor(q) = &mut s.plant {
                    q.mass = 10.0;
                }
            }),
            |e| matches!(invalid(e, Param::Quadrotor(QuadrotorParam::Mass)), Some(Invalid::HoverDutyTooHigh { duty }) if duty > 1.0),
        ),
        (37, with(|s| s.duration = 0.1), |e| {
            matches!(
                invalid(e, Param::Duration),
                Some(Invalid::ShorterThanTs { .. })
            )
        }),
        (
            39,
            with(|s| s.controller.tube.v_max = Vec2::new(2.5, 2.5)),
            |e| match e {
                ScenarioError::Design {
                    source:
                        DesignError::LmiInfeasible {
                            rho_min: Some(min), ..
                        },
                    ..
                } => (min - 1.1314).abs() < 1e-3,
                _ => false,
            },
        ),
        (
            40,
            with(|s| {
                s.controller.tube.v_max = Vec2::new(0.5, 0.5);
                s.controller.tube.gain_rho = 6.0;
            }),
            |e| match e {
                ScenarioError::Design {
                    source:
                        DesignError::DisturbanceBeyondInput {
                            disturbance, reach, ..
                        },
                    ..
                } => (disturbance - 0.4).abs() < 1e-9 && (reach - 0.1).abs() < 1e-9,
                _ => false,
            },
        ),
    ]
}

#[test]
fn each_invalid_scenario_gets_its_typed_error_without_the_cli() {
    let cases = cases();
    for (index, scenario, check) in &cases {
        let e = scenario
            .clone()
            .plan()
            .expect_err(&format!("case {index} accepted"));
        assert!(check(&e), "case {index}: validate gave {e:?}");
        let e = Simulation::new(scenario.clone(), PointMass::new)
            .err()
            .unwrap_or_else(|| panic!("case {index}: Simulation::new accepted"));
        assert!(check(&e), "case {index}: Simulation::new gave {e:?}");
        // every error is one line that names what is wrong; a wrapped error is its source
        assert_eq!(e.to_string().lines().count(), 1, "case {index}: {e}");
        if let ScenarioError::Design { source, .. } = &e {
            let cause = std::error::Error::source(&e).map(|c| c.to_string());
            assert_eq!(cause, Some(source.to_string()), "case {index}");
        }
    }
    // the rest of the list cannot be written as a `Scenario`: TOML syntax and unknown keys
    // (0–2), a string where a number goes (3), unknown names of a fault kind, plant or solver
    // (18, 27, 33), a fault without its bias (21), an output setting (30), a count below the
    // agents listed (36), a negative seed (38, a u64); and a workspace the geometry refuses to
    // build (8, 11), which is the constructor's error:
    let dented = [
        Vec2::new(0.0, 0.0),
        Vec2::new(4.0, 0.0),
        Vec2::new(4.0, 4.0),
        Vec2::new(0.0, 4.0),
        Vec2::new(2.0, 1.0),
    ];
    assert_eq!(
        ConvexPolygon::from_boundary(&dented),
        Err(GeometryError::NonConvex { index: 4 })
    );
    let nan = [
        Vec2::new(0.0, 0.0),
        Vec2::new(f64::NAN, 1.0),
        Vec2::new(2.0, 0.0),
    ];
    assert!(matches!(
        ConvexPolygon::from_boundary(&nan),
        Err(GeometryError::NotFinite { .. })
    ));
    // together, the whole list of 41
    let unrepresentable = [0, 1, 2, 3, 18, 21, 27, 30, 33, 36, 38];
    let mut all: Vec<usize> = cases.iter().map(|c| c.0).collect();
    all.extend([8, 11]);
    all.extend(unrepresentable);
    all.sort_unstable();
    assert_eq!(all, (0..41).collect::<Vec<_>>());
}

#[test]
fn the_fleet_wide_failure_blames_no_agent() {
    // 12 agents in a 5 m square: their tubes fit by area (18.9 of 25 m²), but no random start
    // with disjoint tightened cells is found
    let s = with(|s| {
        s.workspace = square(2.5);
        s.agents = vec![
            AgentSpec {
                initial: None,
                half_extent: Vec2::new(0.2, 0.2),
            };
            12
        ];
        s.faults.clear();
        s.plant = PlantModel::PointMass;
    });
    let e = s.clone().plan().unwrap_err();
    assert!(
        matches!(e, ScenarioError::InfeasibleStart { agent: None }),
        "{e:?}"
    );
    assert_eq!(e.param(), None);
}

#[test]
fn expensive_inputs_are_refused_before_the_expensive_work() {
    // a finer chord tolerance than the workspace's size allows
    let s = with(|s| s.controller.agent.approximation = CellApproximation::Tolerance(1e-12));
    let e = s.clone().plan().unwrap_err();
    assert!(
        matches!(invalid(&e, Param::ChordTolerance), Some(Invalid::ToleranceTooFine { min, .. }) if (min - 1e-6 * 200f64.sqrt()).abs() < 1e-12),
        "{e:?}"
    );
    // a workspace of 2,000 vertices
    let ring: Vec<Vec2> = (0..2000)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 2000.0;
            Vec2::new(10.0 * t.cos(), 10.0 * t.sin())
        })
        .collect();
    let s = with(|s| s.workspace = ConvexPolygon::from_points(&ring).unwrap());
    let e = s.clone().plan().unwrap_err();
    assert!(
        matches!(
            invalid(&e, Param::Workspace),
            Some(Invalid::TooManyVertices {
                vertices: 2000,
                max: 1024
            })
        ),
        "{e:?}"
    );
    // 1,000 agents whose tubes alone cover more than the workspace
    let s = with(|s| {
        s.workspace = ConvexPolygon::rectangle(Vec2::zeros(), Vec2::new(10.0, 10.0)).unwrap();
        s.agents = vec![s.agents[0].clone(); 1000];
        s.faults.clear();
    });
    match s.clone().plan().unwrap_err() {
        ScenarioError::FleetDoesNotFit {
            agents,
            needed,
            area,
        } => {
            assert_eq!(agents, 1000);
            assert!((area - 100.0).abs() < 1e-9 && needed > 1500.0, "{needed}");
        }
        e => panic!("{e:?}"),
    }
}
