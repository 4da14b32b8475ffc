//! Obstacles (issue 26): a seeded random campaign of fleets among random convex obstacles (any
//! orientation, touching and overlapping), on both plants, every sensor erring over its whole
//! rectangle (noise, a bias, or its loop's worst-case sequence), judged by checks written here that
//! share no code with the cells: every real position at every step outside every obstacle and
//! inside the exact guaranteed Voronoi cell of the nominal rectangles (the farthest- and
//! nearest-point distances of (6), in closed form), and every cell meeting no obstacle (no
//! vertex of one strictly inside the other, no crossing edges).

use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy::plant::{PointMass, Vehicle};
use gvdeploy::rng::SplitMix64;
use gvdeploy::sim::{AgentSpec, Fault, FaultKind, PlantModel, Scenario, Simulation, StepRecord};

fn cross(o: Vec2, a: Vec2, b: Vec2) -> f64 {
    (a - o).x * (b - o).y - (a - o).y * (b - o).x
}

/// Strictly inside a counter-clockwise convex ring, by more than `tol`.
fn strictly_inside(ring: &[Vec2], p: Vec2, tol: f64) -> bool {
    let n = ring.len();
    n >= 3
        && (0..n).all(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            cross(a, b, p) / (b - a).norm() > tol
        })
}

/// Whether two segments cross at a point inside both (not at an end, not touching).
fn cross_properly(a: Vec2, b: Vec2, c: Vec2, d: Vec2, tol: f64) -> bool {
    let (d1, d2) = (cross(a, b, c), cross(a, b, d));
    let (d3, d4) = (cross(c, d, a), cross(c, d, b));
    let s = |v: f64, w: f64| (v > tol && w < -tol) || (v < -tol && w > tol);
    s(d1, d2) && s(d3, d4)
}

/// Whether the interiors of two convex rings meet (beyond `tol`).
fn interiors_meet(p: &[Vec2], q: &[Vec2], tol: f64) -> bool {
    if p.len() < 3 || q.len() < 3 {
        return false;
    }
    let vertex_in = p.iter().any(|&v| strictly_inside(q, v, tol))
        || q.iter().any(|&v| strictly_inside(p, v, tol));
    let edges_cross = (0..p.len()).any(|i| {
        (0..q.len()).any(|j| {
            let (a, b) = (p[i], p[(i + 1) % p.len()]);
            let (c, d) = (q[j], q[(j + 1) % q.len()]);
            cross_properly(a, b, c, d, tol * (b - a).norm().max(1.0))
        })
    });
    vertex_in || edges_cross
}

/// Whether `p` is within `d` of the ring's boundary.
fn near(ring: &[Vec2], p: Vec2, d: f64) -> bool {
    (0..ring.len()).any(|i| {
        let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
        let t = ((p - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
        (p - (a + (b - a) * t)).norm() < d
    })
}

/// The slack of (6) at `x` for rectangle `(c, h)` against `(cj, hj)`: the nearest point of the
/// other's distance minus the farthest point of its own's (nonnegative inside the cell).
fn gv_slack(x: Vec2, (c, h): (Vec2, Vec2), (cj, hj): (Vec2, Vec2)) -> f64 {
    let d = (x - c).abs();
    let far = Vec2::new(d.x + h.x, d.y + h.y).norm();
    let dj = (x - cj).abs();
    let near = Vec2::new((dj.x - hj.x).max(0.0), (dj.y - hj.y).max(0.0)).norm();
    near - far
}

fn random_obstacle(rng: &mut SplitMix64, half: f64) -> ConvexPolygon {
    let centre = Vec2::new(rng.range(-half, half), rng.range(-half, half));
    let (size, turn) = (rng.range(0.3, 1.4), rng.range(0.0, std::f64::consts::TAU));
    let n = 3 + (rng.range(0.0, 5.0) as usize);
    let pts: Vec<Vec2> = (0..n)
        .map(|k| {
            let t = turn + std::f64::consts::TAU * (k as f64 + rng.range(0.0, 0.6)) / n as f64;
            let r = size * rng.range(0.5, 1.0);
            centre + Vec2::new(r * t.cos(), r * t.sin())
        })
        .collect();
    ConvexPolygon::from_points(&pts).expect("a polygon with area")
}

fn scenario(seed: u64, plant: PlantModel) -> Scenario {
    let mut rng = SplitMix64::new(seed * 104_729);
    let half = rng.range(4.0, 7.0);
    let agents: Vec<AgentSpec> = (0..(4 + (rng.range(0.0, 7.0) as usize)))
        .map(|_| AgentSpec {
            initial: None,
            half_extent: Vec2::new(rng.range(0.05, 0.2), rng.range(0.05, 0.2)),
        })
        .collect();
    // every agent's sensor errs over its whole rectangle: noise, a bias, or the worst-case
    // sequence of its own loop
    let faults = (agents.iter().enumerate())
        .map(|(i, a)| Fault {
            agent: i,
            start: 0.0,
            beyond_rectangle: false,
            kind: match i % 3 {
                0 => FaultKind::UniformNoise {
                    half_extent: a.half_extent,
                },
                1 => FaultKind::WorstCase,
                _ => FaultKind::ConstantBias(Vec2::new(
                    rng.range(-a.half_extent.x, a.half_extent.x),
                    rng.range(-a.half_extent.y, a.half_extent.y),
                )),
            },
        })
        .collect();
    let count = 1 + (rng.range(0.0, 6.0) as usize);
    let obstacles = (0..count)
        .map(|_| random_obstacle(&mut rng, half - 1.5))
        .collect();
    let mut sc = Scenario {
        workspace: ConvexPolygon::centered_box(Vec2::zeros(), Vec2::repeat(half)).unwrap(),
        agents,
        seed,
        faults,
        obstacles,
        plant,
        ..Scenario::paper()
    };
    sc.duration = 12.0;
    sc
}

/// Every step of `records` against the checks; the number of agent-steps checked.
fn judge(sc: &Scenario, records: &[StepRecord], seed: u64) -> usize {
    let rings: Vec<&[Vec2]> = sc.obstacles.iter().map(|o| o.vertices()).collect();
    let mut checked = 0;
    for rec in records {
        let rects: Vec<(Vec2, Vec2)> = (rec.agents.iter().zip(&sc.agents))
            .map(|(a, s)| (a.nominal, s.half_extent))
            .collect();
        for (i, a) in rec.agents.iter().enumerate() {
            for (j, ring) in rings.iter().enumerate() {
                assert!(
                    !strictly_inside(ring, a.real, 1e-9),
                    "seed {seed} t {}: agent {} inside obstacle {}",
                    rec.t,
                    i + 1,
                    j + 1
                );
                assert!(
                    !interiors_meet(&a.cell, ring, 1e-9),
                    "seed {seed} t {}: agent {}'s cell meets obstacle {}",
                    rec.t,
                    i + 1,
                    j + 1
                );
            }
            for (j, &other) in rects.iter().enumerate().filter(|&(j, _)| j != i) {
                let slack = gv_slack(a.real, rects[i], other);
                assert!(
                    slack >= -1e-9,
                    "seed {seed} t {}: agent {} outside its exact cell against {} by {slack}",
                    rec.t,
                    i + 1,
                    j + 1
                );
            }
            checked += 1;
        }
    }
    checked
}

#[test]
fn random_fleets_among_random_obstacles_never_enter_them_and_keep_their_cells() {
    let (mut ran, mut checked, mut cut) = (0, 0, 0);
    for seed in 1..=40u64 {
        let sc = scenario(seed, PlantModel::PointMass);
        let Ok(plan) = sc.clone().plan() else {
            continue;
        };
        let mut sim = Simulation::from_plan(plan, PointMass::new).unwrap();
        let mut records = Vec::new();
        while !sim.finished() {
            records.push(sim.step().clone());
        }
        let m = sim.monitor();
        assert!(
            m.min_cell_margin >= 0.0,
            "seed {seed}: margin {}",
            m.min_cell_margin
        );
        checked += judge(&sc, &records, seed);
        // how often a cell reached an obstacle's boundary (a cut that bites)
        cut += (records.iter().flat_map(|r| &r.agents))
            .filter(|a| {
                (a.cell.iter()).any(|&v| sc.obstacles.iter().any(|o| near(o.vertices(), v, 1e-3)))
            })
            .count();
        ran += 1;
    }
    println!("{ran} scenarios, {checked} agent-steps checked, {cut} cells touching an obstacle");
    assert!(cut > 100, "the cut was hardly exercised: {cut}");
    assert!(ran >= 30, "only {ran} of 40 scenarios could start");
}

#[test]
fn quadrotor_fleets_among_obstacles_keep_out_of_them() {
    let mut ran = 0;
    for seed in 101..=104u64 {
        let mut sc = scenario(seed, PlantModel::Quadrotor(Default::default()));
        // the paper's rectangles, and an observer slow enough that errors over the whole
        // rectangle cannot saturate a motor (the cascade check's suggestion)
        for a in &mut sc.agents {
            a.half_extent = Scenario::paper().agents[0].half_extent;
        }
        sc.controller.tube.l = nalgebra::Matrix2::identity() * 0.3;
        let plan = match sc.clone().plan() {
            Ok(p) => p,
            Err(e) => {
                println!("seed {seed}: {e}");
                continue;
            }
        };
        let mut sim = Simulation::flown(plan, |_| 0).unwrap();
        let mut records = Vec::new();
        while !sim.finished() {
            records.push(sim.step().clone());
        }
        assert!(sim.monitor().min_cell_margin >= 0.0, "seed {seed}");
        judge(&sc, &records, seed);
        let _: &[Vehicle] = sim.plants();
        ran += 1;
    }
    assert!(ran >= 2, "only {ran} of 4 quadrotor scenarios could start");
}
