//! The campaign for steps without a measurement (an agent whose vehicle's pose stopped
//! arriving, `Simulation::step_poses`): seeded random point-mass fleets asking for the
//! rectangle guarantee, each agent's error attacked over its whole rectangle (random corners,
//! switching every step), and random windows in which agents get no pose at all (some until the
//! end). Judged by the exact cell inequality (6) with (9)–(10) on the logged nominals, the tube
//! (18) around the nominal, and the braking: after a long window without poses the command is
//! back to rest. `GVDEPLOY_CAMPAIGN=N` sets the number of fleets (default 200).

mod campaign_common;
use campaign_common::{cases, random_workspace};

use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::plant::Plant;
use gvdeploy::rng::SplitMix64;
use gvdeploy::sim::{AgentSpec, Guarantee, PlantModel, Scenario, Simulation};
use gvdeploy::voronoi::UncertainRect;
use nalgebra::Matrix2;

fn random_scenario(rng: &mut SplitMix64) -> Scenario {
    let mut s = Scenario::paper();
    s.controller.guarantee = Guarantee::Rectangle;
    s.plant = PlantModel::PointMass;
    s.workspace = random_workspace(rng, 5.0, 10.0);
    let count = 2 + (rng.next_u64() % 5) as usize;
    s.agents = (0..count)
        .map(|_| AgentSpec {
            initial: None,
            half_extent: Vec2::new(rng.range(0.0, 0.25), rng.range(0.0, 0.25)),
        })
        .collect();
    s.faults.clear();
    let tube = &mut s.controller.tube;
    tube.ts = [0.1, 0.2, 0.25][(rng.next_u64() % 3) as usize];
    tube.v_max = Vec2::new(rng.range(2.0, 6.0), rng.range(2.0, 6.0));
    tube.l = Matrix2::identity() * [1.0, 0.5, 0.3][(rng.next_u64() % 3) as usize];
    tube.gain_rho = rng.range(0.5, 1.0);
    tube.gain_lambda = [0.1, 0.5, 0.9][(rng.next_u64() % 3) as usize];
    s.controller.agent.mpc.input_change =
        [None, Some(0.05), Some(0.1)][(rng.next_u64() % 3) as usize];
    s.controller.agent.objective_rate = [0.2, 1.0, 5.0][(rng.next_u64() % 3) as usize];
    s.seed = rng.next_u64() % 100_000;
    s.duration = 15.0;
    s
}

/// Per agent and step, whether its pose arrives: windows of 1 to 40 steps without, from random
/// steps; about one agent in four goes silent for good.
fn silences(rng: &mut SplitMix64, agents: usize, steps: usize) -> Vec<Vec<bool>> {
    (0..agents)
        .map(|_| {
            let mut arrives = vec![true; steps];
            let windows = rng.next_u64() % 4;
            for _ in 0..windows {
                let from = (rng.next_u64() as usize) % steps;
                let len = 1 + (rng.next_u64() % 40) as usize;
                arrives[from..(from + len).min(steps)].fill(false);
            }
            if rng.uniform() < 0.25 {
                let from = (rng.next_u64() as usize) % steps;
                arrives[from..].fill(false);
            }
            arrives
        })
        .collect()
}

#[test]
fn steps_without_poses_keep_every_vehicle_in_its_tube_and_its_cell_and_brake_to_rest() {
    let mut rng = SplitMix64::new(0xB11D);
    let (mut flown, mut blind_steps, mut long_windows) = (0, 0usize, 0usize);
    for case in 0..cases(200) {
        let s = random_scenario(&mut rng);
        let Ok(plan) = s.clone().plan() else { continue };
        let tubes: Vec<ConvexPolygon> = plan.designs().iter().map(|d| d.tube().clone()).collect();
        let Ok(mut sim) = Simulation::flown(plan, |_| 0) else {
            continue;
        };
        flown += 1;
        let n = s.agents.len();
        let halves: Vec<Vec2> = s.agents.iter().map(|a| a.half_extent).collect();
        let arrives = silences(&mut rng, n, sim.total_steps());
        let mut silent_for = vec![0usize; n];
        let mut poses = vec![None; n];
        let mut k = 0;
        while !sim.finished() {
            for (i, pose) in poses.iter_mut().enumerate() {
                // the attack: a random corner of the rectangle at every step
                let r = halves[i];
                let sign = |rng: &mut SplitMix64| if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
                let e = Vec2::new(sign(&mut rng) * r.x, sign(&mut rng) * r.y);
                let real = sim.plants()[i].position();
                *pose = arrives[i][k].then_some(real + e);
            }
            let step = sim.step_poses(&poses).unwrap();
            let rects: Vec<UncertainRect> = (step.agents.iter().zip(&halves))
                .map(|(a, &h)| UncertainRect::new(a.nominal, h).unwrap())
                .collect();
            for (i, a) in step.agents.iter().enumerate() {
                let p = a.real;
                let label = format!("case {case}, agent {i}, step {k} ({:?})", a.outcome);
                assert!(
                    s.workspace.margin(p) >= -1e-9,
                    "{label}: outside the workspace"
                );
                for (j, other) in rects.iter().enumerate() {
                    if j != i {
                        // (6) with (9)–(10): the exact guaranteed cell
                        assert!(
                            rects[i].gv_slack(other, p) >= -1e-9,
                            "{label}: outside its cell"
                        );
                    }
                }
                assert!(
                    tubes[i].margin(p - a.nominal) >= -1e-9,
                    "{label}: outside its tube"
                );
                if poses[i].is_none() {
                    blind_steps += 1;
                    silent_for[i] += 1;
                    assert!(
                        a.measured.x.is_nan(),
                        "{label}: a missing pose is recorded NaN"
                    );
                } else {
                    silent_for[i] = 0;
                }
                if silent_for[i] == 40 {
                    // braked: the vehicle at rest (its command back to zero)
                    long_windows += 1;
                    assert!(
                        a.command.norm() < 1e-3,
                        "{label}: still {} m/s",
                        a.command.norm()
                    );
                }
            }
            k += 1;
        }
        assert!(
            sim.monitor().safe(),
            "case {case}: the monitor saw a violation"
        );
    }
    println!("{flown} fleets flown, {blind_steps} agent steps without a pose, {long_windows} windows of 40 steps ending at rest");
    assert!(flown >= cases(200) / 2 && blind_steps > 1000);
}
