//! A plan handed to another process ([`PlanParts`], [`Scenario::with_plan`]): written as JSON,
//! read back and put together with its scenario, it flies the run [`Scenario::plan`]'s plan
//! flies, to the bit; parts that are not the scenario's are refused. Checked on the paper's
//! certified quadrotors, a declared quadrotor fleet, and a seeded campaign of point-mass fleets
//! with random rectangles, change limits, faults and obstacles.
#![cfg(feature = "serde")]

use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::rng::SplitMix64;
use gvdeploy::sim::{
    Fault, FaultKind, FleetPlan, Guarantee, PlanParts, Scenario, ScenarioError, Simulation,
    StepRecord,
};

/// The parts through JSON, as the launcher writes them and an agent process reads them.
fn handed(plan: &FleetPlan) -> PlanParts {
    let text = serde_json::to_string(&plan.parts()).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn run(plan: FleetPlan, steps: usize) -> Vec<StepRecord> {
    let mut sim = Simulation::flown(plan, |_| 0).unwrap();
    (0..steps).map(|_| sim.step().clone()).collect()
}

/// The plan's parts survive the trip exactly, and the plan put back together flies the same.
fn check_handed(scenario: Scenario, steps: usize) -> bool {
    let Ok(plan) = scenario.clone().plan() else {
        return false;
    };
    let parts = handed(&plan);
    assert_eq!(parts, plan.parts(), "the parts read back as written");
    let again = scenario.with_plan(parts.clone()).unwrap();
    assert_eq!(again.parts(), parts);
    assert_eq!(again.initial_positions(), plan.initial_positions());
    assert_eq!(again.input_change(), plan.input_change());
    assert_eq!(again.h_max(), plan.h_max());
    assert_eq!(
        run(again, steps),
        run(plan, steps),
        "the same run to the bit"
    );
    true
}

#[test]
fn the_papers_certified_quadrotors_fly_the_same_from_a_handed_plan() {
    assert!(check_handed(Scenario::paper(), 5));
}

#[test]
fn a_declared_quadrotor_fleet_flies_the_same_from_a_handed_plan() {
    let mut s = Scenario::paper();
    s.controller.guarantee = Guarantee::Declared;
    assert!(check_handed(s, 5));
}

fn campaign_case(rng: &mut SplitMix64, case: u64) -> Scenario {
    let n = 1 + (case % 9) as usize;
    let mut s = Scenario::grid_fleet(n, 3.0 + 2.0 * rng.uniform(), None, case);
    for a in &mut s.agents {
        // a few distinct rectangles, so that some designs are shared
        let k = rng.range(0.0, 3.0).floor();
        a.half_extent = Vec2::new(0.1 + 0.05 * k, 0.1 + 0.04 * k);
    }
    if case % 3 == 0 {
        s.controller.agent.mpc.input_change = Some(0.3 + 0.5 * rng.uniform());
    }
    if case % 4 == 1 {
        let bias = s.agents[0].half_extent * 0.5;
        let kind = FaultKind::ConstantBias(bias);
        let (start, beyond_rectangle) = (0.4, false);
        s.faults.push(Fault {
            agent: 0,
            start,
            kind,
            beyond_rectangle,
        });
    }
    if case % 5 == 2 {
        let side = s.workspace.bounding_box().unwrap().1.x;
        let c = Vec2::repeat(side * 0.5);
        let r = Vec2::repeat(0.15);
        s.obstacles = vec![ConvexPolygon::rectangle(c - r, c + r).unwrap()];
    }
    s
}

#[test]
fn a_seeded_campaign_of_fleets_flies_the_same_from_handed_plans() {
    let mut rng = SplitMix64::new(0x5eed_9a75);
    let cases = 60;
    let planned = (0..cases)
        .filter(|&case| check_handed(campaign_case(&mut rng, case), 8))
        .count();
    println!("{planned} of {cases} random scenarios planned and flown from their handed plans");
    assert!(planned >= cases as usize * 3 / 4, "only {planned} planned");
}

#[test]
fn parts_of_another_scenario_are_refused() {
    let s = Scenario::grid_fleet(4, 4.0, None, 3);
    let parts = handed(&s.clone().plan().unwrap());
    let mut other = s.clone();
    other.agents[2].half_extent *= 1.5;
    let refused = |sc: Scenario| match sc.with_plan(parts.clone()) {
        Err(ScenarioError::HandedPlan { agent }) => Some(agent),
        _ => None,
    };
    assert_eq!(refused(other), Some(2));
    let mut fewer = s.clone();
    fewer.agents.pop();
    assert!(refused(fewer).is_some());
    let mut tuned = s.clone();
    tuned.controller.tube.gain_rho = 0.5;
    assert_eq!(refused(tuned), Some(0));
    let mut flown = s;
    flown.plant = Scenario::paper().plant;
    assert!(refused(flown).is_some(), "point-mass parts for a quadrotor");
}
