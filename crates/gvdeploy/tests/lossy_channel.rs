//! Runs over a lossy channel: every agent uses the last broadcasts it heard, grown by the motion
//! their senders can have made. The cells stay pairwise disjoint at every step (checked from the
//! record, not from the cell code) and the real positions inside the exact cells of the true
//! broadcasts; the run is the same for any number of threads, and without loss it is the
//! in-process run. Without a limit on the input change, a dense fleet (16 agents at 4 m) grows a
//! lost broadcast by `Ts · (U ⊖ K S)` = 0.6 m per step, which shrinks a cell faster than its
//! agent can follow: the monitor sees real positions outside their own (shrunken) cells, though
//! inside the exact ones. With a limit δ (here 0.5 m/s) the growth is `Ts δ` per step and the
//! same fleet stays inside its own cells.

use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::plant::{PointMass, Quadrotor};
use gvdeploy::sim::{LossyChannel, PlantModel, Scenario, Simulation, StepRecord};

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

/// Checks a run's record: disjoint cells at every step; returns the final largest distance of
/// a nominal to its Chebyshev centre.
fn check(records: &[StepRecord]) -> f64 {
    for r in records {
        for i in 0..r.agents.len() {
            for j in i + 1..r.agents.len() {
                let o = overlap(&r.agents[i].cell, &r.agents[j].cell);
                assert!(o <= 1e-9, "t = {}: cells {i} and {j} overlap by {o}", r.t);
            }
        }
    }
    let last = records.last().unwrap();
    let far = last
        .agents
        .iter()
        .filter_map(|a| a.chebyshev.map(|c| (a.nominal - c).norm()));
    far.fold(0.0, f64::max)
}

/// The smallest margin of a real position in its own cell, and the smallest slack (6) of a real
/// position against the true rectangles of the others (independent of the cells).
fn margins(records: &[StepRecord], h: Vec2) -> (f64, f64) {
    use gvdeploy::voronoi::UncertainRect;
    let (mut own, mut exact) = (f64::INFINITY, f64::INFINITY);
    for r in records {
        let rects: Vec<UncertainRect> = (r.agents.iter())
            .map(|a| UncertainRect::new(a.nominal, h).unwrap())
            .collect();
        for (i, a) in r.agents.iter().enumerate() {
            own = own.min(a.cell_margin);
            for (j, rj) in rects.iter().enumerate() {
                if j != i {
                    exact = exact.min(rects[i].gv_slack(rj, a.real));
                }
            }
        }
    }
    (own, exact)
}

fn run<P: gvdeploy::plant::Plant>(sim: Simulation<P>) -> (Vec<StepRecord>, bool, (u64, u64)) {
    let mut sim = sim;
    let mut records = Vec::new();
    while !sim.finished() {
        records.push(sim.step().clone());
    }
    let counts = sim.channel().unwrap().counts();
    (records, sim.monitor().safe(), counts)
}

#[test]
fn the_papers_quadrotors_stay_safe_with_ten_percent_loss() {
    let scenario = Scenario::paper();
    let PlantModel::Quadrotor(q) = scenario.plant.clone() else {
        panic!()
    };
    let sim = Simulation::new(scenario, |x| Quadrotor::new(q.clone(), x).unwrap()).unwrap();
    let sim = sim
        .with_channel(LossyChannel::new(0.1, 7).unwrap())
        .unwrap();
    let (records, safe, (lost, delivered)) = run(sim);
    assert!(safe);
    let far = check(&records);
    let (own, exact) = margins(&records, Vec2::new(0.2, 0.2));
    println!("paper, 10 % loss: {lost} lost, {delivered} delivered, final |x̄ − centre| {far:.4}, own-cell margin {own:.4}, exact slack {exact:.4}");
    assert!(lost > 100 && own > 0.0 && exact > 0.0);
}

#[test]
fn sixteen_point_masses_stay_in_their_exact_cells_with_ten_percent_loss_on_any_threads() {
    let mut s = Scenario::grid_fleet(16, 4.0, None, 5);
    s.duration = 30.0;
    let go = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let sim = Simulation::new(s.clone(), PointMass::new).unwrap();
            run(sim
                .with_channel(LossyChannel::new(0.1, 11).unwrap())
                .unwrap())
        })
    };
    let (records, safe, (lost, _)) = go(2);
    let (own, exact) = margins(&records, s.agents[0].half_extent);
    println!("16 agents, 10 % loss: safe per the monitor: {safe}; own-cell margin {own:.4}, exact slack {exact:.4}");
    {
        // with a limit on the input change the growth per lost step is Ts δ, not Ts σ
        let mut limited = s.clone();
        limited.controller.agent.mpc.input_change = Some(0.5);
        let sim = Simulation::new(limited, PointMass::new).unwrap();
        let (records, safe, (lost, _)) = run(sim
            .with_channel(LossyChannel::new(0.1, 11).unwrap())
            .unwrap());
        let (own, exact) = margins(&records, s.agents[0].half_extent);
        let far = check(&records);
        println!("16 agents, δ = 0.5 m/s, 10 % loss: {lost} lost; safe per the monitor: {safe}; own-cell margin {own:.4}, exact slack {exact:.4}, final |x̄ − centre| {far:.4}");
        assert!(
            safe && own > 0.0 && exact > 0.0 && far < 0.2,
            "{own} {exact} {far}"
        );
    }
    // the real positions stay inside the exact cells of the true broadcasts, far from each other
    assert!(exact > 0.0, "{exact}");

    let far = check(&records);
    println!("16 agents, 10 % loss: {lost} lost, final |x̄ − centre| {far:.4}");
    assert!(go(1).0 == records, "one thread and two differ");
    // no loss at all: exactly the in-process run's figures
    let plain = {
        let mut sim = Simulation::new(s.clone(), PointMass::new).unwrap();
        let mut last = None;
        while !sim.finished() {
            last = Some(sim.step().clone());
        }
        last.unwrap()
    };
    let sim = Simulation::new(s.clone(), PointMass::new).unwrap();
    let (lossless, _, (lost, _)) = run(sim
        .with_channel(LossyChannel::new(0.0, 1).unwrap())
        .unwrap());
    assert_eq!(lost, 0);
    let last = lossless.last().unwrap();
    for (a, b) in last.agents.iter().zip(&plain.agents) {
        assert!((a.real - b.real).amax() < 1e-9, "{:?} {:?}", a.real, b.real);
    }
    assert!(LossyChannel::new(1.0, 1).is_none());
}
