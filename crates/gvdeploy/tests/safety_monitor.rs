//! The safety monitor on plants that break the model: a drifting plant leaves its cell and the
//! run says so at the first step it does; a diverging plant is unsafe at its first non-finite
//! position; the point mass follows model (1) to rounding, the quadrotors within centimetres.

use gvdeploy::geometry::Vec2;
use gvdeploy::plant::{Plant, PointMass};
use gvdeploy::sim::{PlantModel, Scenario, Simulation, ViolationKind};

/// A plant pushed by a constant wind on top of its commands.
struct Drifting {
    x: Vec2,
    wind: Vec2,
}

impl Plant for Drifting {
    fn position(&self) -> Vec2 {
        self.x
    }
    fn advance(&mut self, command: Vec2, dt: f64) {
        self.x += (command + self.wind) * dt;
    }
}

/// A plant whose state turns to NaN after `t_fail` seconds.
struct Diverging {
    x: Vec2,
    t: f64,
    t_fail: f64,
}

impl Plant for Diverging {
    fn position(&self) -> Vec2 {
        self.x
    }
    fn advance(&mut self, command: Vec2, dt: f64) {
        self.t += dt;
        self.x = if self.t > self.t_fail {
            Vec2::new(f64::NAN, 0.0)
        } else {
            self.x + command * dt
        };
    }
}

fn point_mass_scenario() -> Scenario {
    let mut s = Scenario::paper();
    s.plant = PlantModel::PointMass;
    s
}

#[test]
fn a_drifting_plant_is_unsafe_from_the_step_it_leaves_its_cell() {
    let wind = Vec2::new(3.0, 0.0);
    let mut sim = Simulation::new(point_mass_scenario(), |x| Drifting { x, wind }).unwrap();
    let mut first_outside = None;
    while !sim.finished() {
        let step = sim.step();
        // an independent look at the record: the first step where a real position is outside
        if first_outside.is_none() {
            if let Some(a) = step.agents.iter().find(|a| a.cell_margin < 0.0) {
                first_outside = Some((step.t, a.id));
            }
        }
    }
    let m = sim.monitor();
    assert!(!m.safe());
    let v = m.first_violation.unwrap();
    assert_eq!(Some((v.t, v.agent)), first_outside);
    assert!(matches!(v.kind, ViolationKind::OutsideCell { margin } if margin < 0.0));
    assert!(m.min_cell_margin < 0.0);
    // the wind moves each plant 3 m/s × 0.2 s = 0.6 m off model (1) every period
    for d in &m.max_model_deviation {
        assert!((d - 0.6).abs() < 1e-9, "{d}");
    }
}

#[test]
fn a_diverging_plant_is_unsafe_at_its_first_non_finite_position() {
    let mut sim = Simulation::new(point_mass_scenario(), |x| Diverging {
        x,
        t: 0.0,
        t_fail: 3.1,
    })
    .unwrap();
    while !sim.finished() {
        sim.step();
    }
    let m = sim.monitor();
    let v = m.first_violation.unwrap();
    assert_eq!(v.kind, ViolationKind::NonFinite);
    assert!((v.t - 3.2).abs() < 1e-9, "first non-finite step at {}", v.t);
    assert_eq!(m.min_cell_margin, f64::NEG_INFINITY);
    assert!(m.max_model_deviation.iter().all(|d| d.is_infinite()));
}

#[test]
fn the_point_mass_follows_model_1_and_its_run_is_safe() {
    let mut sim = Simulation::new(point_mass_scenario(), PointMass::new).unwrap();
    while !sim.finished() {
        sim.step();
    }
    let m = sim.monitor();
    assert!(m.safe());
    assert_eq!(m.max_model_deviation.len(), 4);
    assert!(m.max_model_deviation.iter().all(|&d| d < 1e-12));
    assert_eq!(m.max_altitude_error, None);
}

/// An empty cell is not a breach by itself (issue 23): the agent holds its last plan, inside its
/// last non-empty cell, which is where the monitor looks; a margin is always a number.
#[test]
fn an_empty_cell_is_counted_and_judged_by_the_last_cell_never_as_a_nan_breach() {
    use gvdeploy::sim::SafetyMonitor;
    let mut sim = Simulation::new(point_mass_scenario(), PointMass::new).unwrap();
    let first = sim.step().clone();
    let mut monitor = SafetyMonitor::default();
    monitor.observe_step(&first, |_| true, 1.0, std::iter::empty());
    // agent 0's cell empties: its margin is what an empty cell gives (-inf), or NaN when read
    // back from a record; its real position is where the last cell holds it
    for (step, margin, moved) in [(1, f64::NEG_INFINITY, 0.0), (2, f64::NAN, 0.01)] {
        let mut next = first.clone();
        next.t = step as f64 * 0.2;
        let a = &mut next.agents[0];
        a.cell.clear();
        a.cell_margin = margin;
        a.real += Vec2::new(moved, 0.0);
        monitor.observe_step(&next, |_| true, 1.0, std::iter::empty());
    }
    assert!(monitor.safe(), "{:?}", monitor.first_violation);
    assert_eq!(monitor.empty_cell_steps, 2);
    assert!(monitor.min_cell_margin.is_finite() && monitor.min_cell_margin > 0.0);
    // outside its last cell, it is a breach by a finite margin
    let mut out = first.clone();
    let a = &mut out.agents[0];
    a.cell.clear();
    a.cell_margin = f64::NAN;
    a.real = Vec2::new(100.0, 100.0);
    monitor.observe_step(&out, |_| true, 1.0, std::iter::empty());
    match monitor.first_violation.map(|v| v.kind) {
        Some(ViolationKind::OutsideCell { margin }) => assert!(margin.is_finite() && margin < 0.0),
        other => panic!("{other:?}"),
    }
}
