//! The feasible start (Section IV-B): the given initial positions, and a seeded random draw for
//! the others, redrawn until every agent can start its MPC.

use super::error::ScenarioError;
use super::mean_spacing;
use super::obstacle_check::start_reach;
use super::scenario::Scenario;
use super::sensor::Sensor;
use crate::design::TubeDesign;
use crate::geometry::{ConvexPolygon, Vec2};
use crate::rng::SplitMix64;
use crate::voronoi::{CellBuilder, Neighbourhood, Obstacles, PointGrid, UncertainRect};
use std::sync::Arc;

/// Cell computations the search may spend before giving up: 2000 rounds of 32 agents, plus 100
/// per agent (each round recomputes only the cells a redraw can have changed).
fn budget(agents: usize) -> usize {
    2000 * 32 + 100 * agents
}

/// Initial real positions: the given ones, and a seeded random feasible start for the others.
/// Feasible: with the nominal positions the agents start from — their first measurements
/// `y(0) = x(0) + r(0)` — every nominal lies in its own GV cell (the local cell the agents
/// compute, with the scenario's range) tightened by `S̃ ⊕ S`, which is the `l = 0` constraint of
/// (19); then `x(0) ∈ V^g(0)` follows. Random agents that are not feasible are redrawn, round
/// after round; a round recomputes the cells of the redrawn agents and of those whose cells a
/// redrawn one could cut before or after its move (by the pruning test of
/// [`Neighbourhood`]), found through a grid: O(N) per round.
pub(super) fn initial_positions(
    scenario: &Scenario,
    designs: &[Arc<TubeDesign>],
    sensors: &[Sensor],
    h_max: f64,
    obstacles: Option<&Obstacles>,
) -> Result<Vec<Vec2>, ScenarioError> {
    // an agent starting at `p` whose tube could meet an obstacle before its first step
    let blocked = |p: Vec2, d: &TubeDesign| {
        obstacles.is_some_and(|o| {
            start_reach(p, d).is_none_or(|r| o.polygons().iter().any(|b| !r.is_disjoint_from(b)))
        })
    };
    let n = scenario.agents.len();
    let mut rng = SplitMix64::new(scenario.seed);
    let region = &designs[0].w_tightened();
    let Some((lo, hi)) = region.bounding_box() else {
        return Err(ScenarioError::InfeasibleStart { agent: None });
    };
    let draw = |rng: &mut SplitMix64, d: &TubeDesign| -> Vec2 {
        for _ in 0..10_000 {
            let p = Vec2::new(rng.range(lo.x, hi.x), rng.range(lo.y, hi.y));
            if d.w_tightened().margin(p) >= 0.0 && !blocked(p, d) {
                return p;
            }
        }
        d.w_tightened().centroid().unwrap_or(lo)
    };
    // draws at least `spacing` apart where they can be: two agents that far apart have cells
    // that hold their tubes (2 t + ‖h_i‖ + ‖h_j‖, t the tubes' half-diagonal), so the rounds
    // below have little to redraw; the exact check decides in any case
    let tube = designs
        .iter()
        .filter_map(|d| d.tube().bounding_box())
        .map(|(_, t)| t.norm());
    let spacing = (2.0 * tube.fold(0.0, f64::max) + 2.0 * h_max) * 1.01;
    let mut spaced = SpacedGrid::new(lo, hi, spacing, n);
    let tries = if n > UNIFORM_UP_TO { SPACED_TRIES } else { 0 };
    let spaced_draw = |rng: &mut SplitMix64, d: &TubeDesign, spaced: &mut SpacedGrid, i: usize| {
        let mut p = draw(rng, d);
        for _ in 0..tries {
            if spaced.clear_of(p) {
                break;
            }
            p = draw(rng, d);
        }
        spaced.insert(i, p);
        p
    };
    let mut pos = Vec::with_capacity(n);
    for (i, (a, d)) in scenario.agents.iter().zip(designs).enumerate() {
        let p = match a.initial {
            Some(p) => {
                spaced.insert(i, p);
                p
            }
            // the first draw as the paper's (uniform): the spacing serves the redraws
            None => {
                let p = draw(&mut rng, d);
                spaced.insert(i, p);
                p
            }
        };
        pos.push(p);
    }
    let mut search = Search::new(scenario, h_max);
    let mut nominal: Vec<Vec2> = (pos.iter().zip(sensors))
        .map(|(&x, s)| s.measure(x, 0.0))
        .collect();
    let mut dirty: Vec<usize> = (0..n).collect();
    let mut spent = 0;
    while spent < budget(n) {
        spent += dirty.len();
        let mut bad = search.check(&nominal, designs, &dirty);
        if obstacles.is_some() {
            bad.extend(dirty.iter().filter(|&&i| blocked(pos[i], &designs[i])));
            bad.sort_unstable();
            bad.dedup();
        }
        if bad.is_empty() {
            return Ok(pos);
        }
        if let Some(&i) = bad.iter().find(|&&i| scenario.agents[i].initial.is_some()) {
            return Err(ScenarioError::InfeasibleStart { agent: Some(i) });
        }
        search.moved.clear();
        for &i in &bad {
            search.moved.push(nominal[i]);
            spaced.remove(i, pos[i]);
            pos[i] = spaced_draw(&mut rng, &designs[i], &mut spaced, i);
            nominal[i] = sensors[i].measure(pos[i], 0.0);
            search.moved.push(nominal[i]);
        }
        dirty = search.concerned(&nominal, &bad);
    }
    Err(ScenarioError::InfeasibleStart { agent: None })
}

/// Draws tried per agent for one at the spacing before taking the last.
const SPACED_TRIES: usize = 30;

/// Fleets up to this size draw and redraw uniformly, as they always did (the same seed gives
/// the same start as before: the paper's figures); larger ones redraw at the spacing, without
/// which a dense fleet of thousands keeps a fixed share of infeasible agents round after round.
const UNIFORM_UP_TO: usize = 32;

/// The positions drawn so far, in square cells at least the spacing wide: a draw is checked
/// against the 3 × 3 cells around its own.
struct SpacedGrid {
    lo: Vec2,
    spacing: f64,
    size: f64,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<(usize, Vec2)>>,
}

impl SpacedGrid {
    fn new(lo: Vec2, hi: Vec2, spacing: f64, n: usize) -> Self {
        let extent = hi - lo;
        let spacing = if spacing.is_finite() && spacing > 0.0 {
            spacing
        } else {
            0.0
        };
        // at most about four cells per agent: a spacing small for its workspace gets wider cells
        let cap = (4 * n).max(1) as f64;
        let mut size = spacing.max(extent.amax() * 1e-6).max(1e-9);
        while (extent.x / size + 1.0) * (extent.y / size + 1.0) > cap {
            size *= 2.0;
        }
        let nx = (extent.x / size) as usize + 1;
        let ny = (extent.y / size) as usize + 1;
        Self {
            lo,
            spacing,
            size,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
        }
    }

    fn coords(&self, p: Vec2) -> (usize, usize) {
        let g = (p - self.lo) / self.size;
        let c = |v: f64, n: usize| if v > 0.0 { (v as usize).min(n - 1) } else { 0 };
        (c(g.x, self.nx), c(g.y, self.ny))
    }

    /// Whether no position drawn so far is within the spacing of `p`.
    fn clear_of(&self, p: Vec2) -> bool {
        let (x, y) = self.coords(p);
        let near = |c: usize, r: usize| c.saturating_sub(1)..=(c + 1).min(r - 1);
        near(y, self.ny).all(|j| {
            near(x, self.nx).all(|i| {
                let cell = &self.cells[j * self.nx + i];
                cell.iter().all(|(_, q)| (q - p).norm() >= self.spacing)
            })
        })
    }

    fn insert(&mut self, agent: usize, p: Vec2) {
        let (x, y) = self.coords(p);
        self.cells[y * self.nx + x].push((agent, p));
    }

    fn remove(&mut self, agent: usize, p: Vec2) {
        let (x, y) = self.coords(p);
        let cell = &mut self.cells[y * self.nx + x];
        if let Some(k) = cell.iter().position(|&(a, _)| a == agent) {
            cell.swap_remove(k);
        }
    }
}

/// The state of the search: each agent's verdict and cell radius, and the grids.
struct Search<'a> {
    scenario: &'a Scenario,
    h_max: f64,
    spacing: f64,
    ok: Vec<bool>,
    rho: Vec<f64>,
    grid: PointGrid,
    moved: Vec<Vec2>,
    moved_grid: PointGrid,
    builder: CellBuilder,
    cell: ConvexPolygon,
    ring: Vec<u32>,
}

impl<'a> Search<'a> {
    fn new(scenario: &'a Scenario, h_max: f64) -> Self {
        let n = scenario.agents.len();
        Self {
            scenario,
            h_max,
            spacing: mean_spacing(&scenario.workspace, n),
            ok: vec![false; n],
            rho: vec![0.0; n],
            grid: PointGrid::new(),
            moved: Vec::new(),
            moved_grid: PointGrid::new(),
            builder: CellBuilder::new(),
            cell: ConvexPolygon::empty(),
            ring: Vec::new(),
        }
    }

    /// Recomputes the verdicts of the `dirty` agents; returns every agent that is not feasible.
    fn check(
        &mut self,
        nominal: &[Vec2],
        designs: &[Arc<TubeDesign>],
        dirty: &[usize],
    ) -> Vec<usize> {
        let sc = self.scenario;
        let rects: Vec<UncertainRect> = (nominal.iter().zip(&sc.agents))
            .map(|(&c, a)| UncertainRect::new_unchecked(c, a.half_extent))
            .collect();
        self.grid.rebuild(nominal, self.spacing);
        let hood = Neighbourhood {
            rects: &rects,
            grid: &self.grid,
            h_max: self.h_max,
            range: sc.controller.comm_range,
        };
        let approximation = sc.controller.agent.approximation;
        for &i in dirty {
            let cell = &mut self.cell;
            self.builder
                .local_cell_into(&sc.workspace, i, &hood, approximation, cell);
            let far = cell.vertices().iter().map(|v| (v - nominal[i]).norm());
            self.rho[i] = far.fold(0.0, f64::max);
            self.ok[i] = feasible_start(cell, &designs[i], nominal[i]);
        }
        (0..nominal.len()).filter(|&i| !self.ok[i]).collect()
    }

    /// The redrawn agents and every agent a redrawn one could cut, before or after its move:
    /// some moved centre (old or new, in `self.moved`) within `2ρ_k + ‖h_k‖ + h_max` of `c_k`.
    fn concerned(&mut self, nominal: &[Vec2], redrawn: &[usize]) -> Vec<usize> {
        self.moved_grid.rebuild(&self.moved, self.spacing);
        let mut out = redrawn.to_vec();
        for (k, &c) in nominal.iter().enumerate() {
            if !self.ok[k] {
                continue; // redrawn
            }
            let reach = 2.0 * self.rho[k] + self.scenario.agents[k].half_extent.norm() + self.h_max;
            let reach = reach * (1.0 + 1e-9) + 1e-9;
            let mut near = false;
            for r in 0..=self.moved_grid.max_ring(c) {
                if near || self.moved_grid.unvisited_distance(r) > reach {
                    break;
                }
                self.ring.clear();
                self.moved_grid.ring_into(c, r, &mut self.ring);
                near = self
                    .ring
                    .iter()
                    .any(|&j| (self.moved[j as usize] - c).norm() <= reach);
            }
            if near {
                out.push(k);
            }
        }
        out
    }
}

fn feasible_start(cell: &ConvexPolygon, design: &TubeDesign, x: Vec2) -> bool {
    let x_set = cell.pontryagin_difference(design.tube());
    x_set.is_full_dimensional() && x_set.margin(x) >= 0.0
}
