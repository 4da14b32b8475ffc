//! Runs over lossy links in process ([`Simulation::with_faults`]): every agent hears the fleet
//! through the protocol every agent process runs (grown stale broadcasts, the acknowledged-motion
//! rule, kept cells). Judged by checks that do not reuse the cell code: every pair of cells of
//! every step disjoint (polygon clipping), and every real position inside the exact guaranteed
//! cell of the true nominal rectangles (6), computed here from distances to rectangles.
//! Without loss the run is the plain in-process run to the bit, and any run is the same for any
//! number of threads.
//!
//! The campaign: seeded fleets of 2 to 9 point masses, random starts, loss 0–90 %, both clocks,
//! with and without jitter, with and without a change limit.

use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::plant::{PointMass, Quadrotor};
use gvdeploy::protocol::LinkFaults;
use gvdeploy::rng::SplitMix64;
use gvdeploy::sim::{LossCounts, PlantModel, Scenario, Simulation, StepRecord};
use std::time::Duration;

fn overlap(a: &[Vec2], b: &[Vec2]) -> f64 {
    let (Ok(a), Ok(b)) = (ConvexPolygon::from_points(a), ConvexPolygon::from_points(b)) else {
        return 0.0;
    };
    if a.is_empty() || b.is_empty() {
        return 0.0;
    }
    let mut both = a;
    for h in b.halfplanes() {
        both = both.clip(&h);
    }
    both.area()
}

/// The largest pairwise overlap of cells at any step.
fn largest_overlap(records: &[StepRecord]) -> f64 {
    let mut worst = 0.0_f64;
    for r in records {
        for i in 0..r.agents.len() {
            for j in i + 1..r.agents.len() {
                worst = worst.max(overlap(&r.agents[i].cell, &r.agents[j].cell));
            }
        }
    }
    worst
}

/// Distance from `p` to the box `c ± h`, and the largest distance from `p` to a point of it.
fn box_distances(p: Vec2, c: Vec2, h: Vec2) -> (f64, f64) {
    let d = (p - c).abs();
    let near = Vec2::new((d.x - h.x).max(0.0), (d.y - h.y).max(0.0)).norm();
    (near, (d + h).norm())
}

/// The smallest slack of (6) of a real position against the true nominal rectangles of the
/// others: `min dist to R_j − max dist to R_i` (negative: outside its exact cell).
fn exact_slack(records: &[StepRecord], h: Vec2) -> f64 {
    let mut slack = f64::INFINITY;
    for r in records {
        for (i, a) in r.agents.iter().enumerate() {
            let (_, far) = box_distances(a.real, a.nominal, h);
            for (j, b) in r.agents.iter().enumerate() {
                if j != i {
                    let (near, _) = box_distances(a.real, b.nominal, h);
                    slack = slack.min(near - far);
                }
            }
        }
    }
    slack
}

/// The farthest nominal from its Chebyshev centre at the last step.
fn farthest(records: &[StepRecord]) -> f64 {
    let last = records.last().map_or(&[][..], |r| &r.agents[..]);
    (last.iter())
        .filter_map(|a| a.chebyshev.map(|c| (a.nominal - c).norm()))
        .fold(0.0, f64::max)
}

fn run<P: gvdeploy::plant::Plant>(mut sim: Simulation<P>) -> (Vec<StepRecord>, bool, LossCounts) {
    let mut records = Vec::new();
    while !sim.finished() {
        records.push(sim.step().clone());
    }
    let counts = sim.loss_counts().unwrap_or_default();
    (records, sim.monitor().safe(), counts)
}

fn loss(loss: f64, seed: u64) -> LinkFaults {
    LinkFaults {
        loss,
        seed,
        ..LinkFaults::default()
    }
}

#[test]
fn the_papers_quadrotors_stay_safe_with_ten_percent_loss() {
    let scenario = Scenario::paper();
    let PlantModel::Quadrotor(q) = scenario.plant.clone() else {
        panic!()
    };
    let sim = Simulation::new(scenario, |x| Quadrotor::new(q.clone(), x).unwrap()).unwrap();
    let (records, safe, c) = run(sim.with_faults(loss(0.1, 7), false, 2, None).unwrap());
    let exact = exact_slack(&records, Vec2::new(0.2, 0.2));
    println!(
        "paper, 10 % loss: {c:?}, final |x̄ − centre| {:.4}, exact slack {exact:.4}",
        farthest(&records)
    );
    assert!(safe && c.lost > 100 && exact > 0.0);
    assert!(largest_overlap(&records) <= 1e-9);
}

#[test]
fn sixteen_point_masses_under_loss_are_the_same_on_any_threads_and_without_loss_the_plain_run() {
    let mut s = Scenario::grid_fleet(16, 4.0, None, 5);
    s.duration = 30.0;
    s.controller.agent.mpc.input_change = Some(0.5);
    let go = |threads: usize, faults: LinkFaults| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let sim = Simulation::new(s.clone(), PointMass::new).unwrap();
            run(sim.with_faults(faults, false, 1, None).unwrap())
        })
    };
    let (records, safe, c) = go(2, loss(0.1, 11));
    let exact = exact_slack(&records, s.agents[0].half_extent);
    println!("16 agents, δ = 0.5 m/s, 10 % loss: {c:?}; safe per the monitor: {safe}; exact slack {exact:.4}, final |x̄ − centre| {:.4}", farthest(&records));
    assert!(safe && exact > 0.0 && c.lost > 1000);
    assert!(largest_overlap(&records) <= 1e-9);
    assert!(
        go(1, loss(0.1, 11)).0 == records,
        "one thread and two differ"
    );
    // no loss: the protocol hears everything at its step, nobody brakes: the plain run, to the bit
    let plain = run(Simulation::new(s.clone(), PointMass::new).unwrap()).0;
    let (lossless, _, c) = go(2, LinkFaults::default());
    assert_eq!((c.lost, c.stale, c.braked, c.kept), (0, 0, 0, 0));
    assert!(
        lossless == plain,
        "the lossless protocol is not the plain run"
    );
}

/// Case `case` of the seeded campaigns: a fleet of 2 to 9 point masses from a random start,
/// with a change limit in two cases of three (drawn from `rng`), over links losing 0–90 % with
/// jitter up to two periods; and whether it runs in real time.
fn campaign_case(rng: &mut SplitMix64, case: u64) -> (Scenario, bool, LinkFaults) {
    let n = 2 + (case % 8) as usize;
    let mut s = Scenario::grid_fleet(n, 3.0 + 2.0 * rng.uniform(), None, case);
    s.duration = 6.0;
    if case % 3 != 0 {
        s.controller.agent.mpc.input_change = Some(0.3 + 0.5 * rng.uniform());
    }
    let faults = LinkFaults {
        loss: [0.0, 0.1, 0.3, 0.6, 0.9][(case % 5) as usize],
        jitter: Duration::from_millis([0, 150, 400][(case % 3) as usize]),
        seed: case,
        ..LinkFaults::default()
    };
    (s, case % 2 == 1, faults)
}

/// Both independent checks of a run: every real position in its exact cell, every pair of cells
/// disjoint; the smallest slack of the first.
fn checked(case: u64, records: &[StepRecord], h: Vec2) -> f64 {
    let slack = exact_slack(records, h);
    assert!(
        slack >= -1e-9,
        "case {case}: a real position left its exact cell by {slack}"
    );
    let o = largest_overlap(records);
    assert!(o <= 1e-9, "case {case}: two cells overlap by {o}");
    slack
}

/// The seeded campaign: 240 fleets of 2 to 9 point masses from random starts, loss 0–90 %, both
/// clocks, jitter up to two periods, windows 1 and 2, with and without a change limit: every run
/// passes both independent checks. The monitor (every real position in the cell its agent used:
/// the agent's own guarantee) is counted, and must hold with a change limit and the window 1, a
/// point mass's default: with the window 2 a silent neighbour grows further, and 8 of the 80
/// limited runs with it breach (at 30–90 % loss, the fleet's cells disjoint all the same).
#[test]
fn a_seeded_campaign_of_lossy_fleets_keeps_every_real_position_in_its_exact_cell() {
    let mut rng = SplitMix64::new(0x5eed_1055);
    let (mut runs, mut lost, mut braked, mut kept) = (0, 0, 0, 0);
    let (mut breaches, mut breaches_limited, mut breaches_default) = (0, 0, 0);
    let mut worst = f64::INFINITY;
    for case in 0..240u64 {
        let (s, realtime, faults) = campaign_case(&mut rng, case);
        let (n, limited) = (s.agents.len(), case % 3 != 0);
        let window = 1 + (case / 8) % 2;
        let Ok(sim) = Simulation::new(s.clone(), PointMass::new) else {
            continue;
        };
        let (records, safe, c) = run(sim.with_faults(faults, realtime, window, None).unwrap());
        let slack = checked(case, &records, s.agents[0].half_extent);
        worst = worst.min(slack);
        runs += 1;
        breaches += usize::from(!safe);
        breaches_limited += usize::from(!safe && limited);
        breaches_default += usize::from(!safe && limited && window == 1);
        if !safe && limited {
            println!("monitor breach, change limit set: case {case}, {n} agents, loss {}, jitter {:?}, realtime {realtime}, window {window}", faults.loss, faults.jitter);
        }
        (lost, braked, kept) = (lost + c.lost, braked + c.braked, kept + c.kept);
    }
    println!("{runs} runs: {lost} broadcasts lost, {braked} agent-steps braked, {kept} kept cells, smallest exact slack {worst:.4} m; monitor breaches {breaches} ({breaches_limited} with a change limit, {breaches_default} of them with the window 1)");
    assert!(runs >= 200 && lost > 10_000 && braked > 1000);
    assert_eq!(
        breaches_default, 0,
        "a fleet with a change limit and the window 1 left its own cells"
    );
}

/// The leash's campaign: 1,200 fleets of 2 to 9 point masses from random starts, loss 0–90 %
/// (independent, or in bursts of up to 5 or 20 steps), one agent silent for 1.5 s in a third of
/// them, both clocks, jitter up to two periods, with and without a change limit of their own,
/// every agent flying the default leash: both independent checks hold in every run, and so does
/// the monitor (every real position in the cell its agent used), and nobody brakes.
/// `GVDEPLOY_CAMPAIGN=N` flies N cases instead.
#[test]
fn a_seeded_campaign_of_leashed_fleets_keeps_every_agent_in_its_cells() {
    let mut rng = SplitMix64::new(0x01ea_54ed);
    let (mut runs, mut lost, mut breaches) = (0, 0, 0);
    let mut worst = f64::INFINITY;
    let cases = std::env::var("GVDEPLOY_CAMPAIGN")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1_200u64);
    for case in 0..cases {
        let (s, realtime, faults) = campaign_case(&mut rng, case);
        let n = s.agents.len();
        let faults = LinkFaults {
            burst: [0, 5, 20][(case / 5 % 3) as usize],
            mute: (case % 3 == 2).then_some(((case % n as u64) as u32, 5, 13)),
            ..faults
        };
        let (Ok(plan), Ok(sim)) = (s.clone().plan(), Simulation::new(s.clone(), PointMass::new))
        else {
            continue;
        };
        let leash = plan.leash(None);
        let (records, safe, c) = run(sim.with_faults(faults, realtime, 1, Some(leash)).unwrap());
        let slack = checked(case, &records, s.agents[0].half_extent);
        worst = worst.min(slack);
        runs += 1;
        breaches += usize::from(!safe);
        if !safe {
            println!("monitor breach: case {case}, {n} agents, loss {}, jitter {:?}, realtime {realtime}", faults.loss, faults.jitter);
        }
        assert_eq!(c.braked, 0, "case {case}: a leashed agent braked");
        lost += c.lost;
    }
    println!("{runs} leashed runs: {lost} broadcasts lost, smallest exact slack {worst:.4} m; monitor breaches {breaches}");
    assert!(lost > 10_000);
    assert_eq!(breaches, 0, "a leashed fleet left its own cells");
    assert!(runs * 6 >= cases * 5, "{runs} of {cases} cases ran");
}
