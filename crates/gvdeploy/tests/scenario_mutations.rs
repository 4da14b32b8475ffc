//! A seeded campaign of single-parameter mutations: every range rule of `Scenario::plan`
//! refuses exactly the values that an independent statement of the rule refuses, and blames that
//! parameter.

use gvdeploy::geometry::Vec2;
use gvdeploy::rng::SplitMix64;
use gvdeploy::sim::{Fault, FaultKind, Param, PlantModel, Scenario, ScenarioError};
use nalgebra::Matrix2;

/// One parameter drawn from a range that straddles its rule: (the mutation, whether the rule
/// allows it, the parameter to blame).
/// A change to a scenario.
type Edit = Box<dyn Fn(&mut Scenario)>;

fn mutation(rng: &mut SplitMix64) -> (Edit, bool, Param) {
    let pick = (rng.next_u64() % 8) as usize;
    let x = rng.range(-1.5, 1.5);
    match pick {
        0 => (
            Box::new(move |s| s.controller.tube.ts = x),
            x > 0.0,
            Param::Ts,
        ),
        1 => (
            Box::new(move |s| s.controller.agent.mpc.terminal_lambda = x),
            x > 0.0 && x <= 1.0,
            Param::TerminalLambda,
        ),
        2 => (
            Box::new(move |s| s.controller.tube.gain_lambda = x),
            x > 0.0 && x < 1.0,
            Param::GainLambda,
        ),
        3 => (
            Box::new(move |s| s.controller.agent.objective_rate = x),
            x >= 0.0,
            Param::ObjectiveRate,
        ),
        4 => {
            // L = diag(x + 1, x + 1): I − L = −x I, Schur iff |x| < 1
            let l = Matrix2::identity() * (x + 1.0);
            (
                Box::new(move |s| s.controller.tube.l = l),
                x.abs() < 1.0,
                Param::L,
            )
        }
        5 => {
            let r = Matrix2::new(1.0, x, x, 1.0); // eigenvalues 1 ± x
            (
                Box::new(move |s| s.controller.agent.mpc.r = r),
                x.abs() < 1.0,
                Param::R,
            )
        }
        6 => {
            let b = Vec2::new(0.3 * x, 0.1);
            let f = Fault {
                beyond_rectangle: false,
                agent: 1,
                start: 2.0,
                kind: FaultKind::ConstantBias(b),
            };
            (
                Box::new(move |s| s.faults = vec![f.clone()]),
                (0.3 * x).abs() <= 0.2,
                Param::FaultBias { fault: 0 },
            )
        }
        _ => {
            let h = (20.0 * x).round() as i64;
            let horizon = h.unsigned_abs() as usize;
            (
                Box::new(move |s| s.controller.agent.mpc.horizon = horizon),
                (1..=50).contains(&horizon),
                Param::Horizon,
            )
        }
    }
}

#[test]
fn every_range_rule_matches_its_statement_on_random_mutations() {
    let mut rng = SplitMix64::new(2026);
    let (mut refused, mut accepted) = (0, 0);
    for case in 0..160 {
        let (edit, allowed, param) = mutation(&mut rng);
        let mut s = Scenario::paper();
        s.plant = PlantModel::PointMass;
        s.duration = 1.0;
        edit(&mut s);
        let blamed = match s.clone().plan() {
            Err(ScenarioError::Invalid { param: p, .. }) => Some(p),
            _ => None,
        };
        if allowed {
            assert_ne!(
                blamed,
                Some(param),
                "case {case}: {param} refused though allowed"
            );
            accepted += 1;
        } else {
            assert_eq!(
                blamed,
                Some(param),
                "case {case}: {param} accepted though not allowed"
            );
            refused += 1;
        }
    }
    assert!(
        refused > 40 && accepted > 40,
        "{refused} refused, {accepted} accepted"
    );
}
