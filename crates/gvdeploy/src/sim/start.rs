//! The feasible start (Section IV-B): the given initial positions, and a seeded random draw for
//! the others, redrawn until every agent can start its MPC.

use super::error::ScenarioError;
use super::rng::SplitMix64;
use super::scenario::Scenario;
use super::sensor::Sensor;
use crate::design::TubeDesign;
use crate::geometry::{ConvexPolygon, Vec2};
use crate::voronoi::{guaranteed_cells, UncertainRect};
use std::sync::Arc;

/// Rounds of redrawing the infeasible random agents before giving up: 2000 for fleets of up to
/// 32 agents; beyond, a round computes every cell against every agent, so the rounds shrink with
/// the square of the fleet (787 for 51 agents, 50 at least) to keep `validate` within seconds.
fn max_rounds(agents: usize) -> usize {
    const FULL: usize = 2000;
    const BUDGET: usize = FULL * 32 * 32;
    (BUDGET / (agents * agents).max(1)).clamp(50, FULL)
}

/// Initial real positions: the given ones, and a seeded random feasible start for the others.
/// Feasible: with the nominal positions the agents start from — their first measurements
/// `y(0) = x(0) + r(0)` — every nominal lies in its own GV cell tightened by `S̃ ⊕ S`, which is
/// the `l = 0` constraint of (19); then `x(0) ∈ V^g(0)` follows. Random agents that are not
/// feasible are redrawn, round after round.
pub(super) fn initial_positions(
    scenario: &Scenario,
    designs: &[Arc<TubeDesign>],
    sensors: &[Sensor],
) -> Result<Vec<Vec2>, ScenarioError> {
    let n = scenario.agents.len();
    let mut rng = SplitMix64::new(scenario.seed);
    let region = &designs[0].w_tightened;
    let Some((lo, hi)) = region.bounding_box() else {
        return Err(ScenarioError::InfeasibleStart { agent: None });
    };
    let draw = |rng: &mut SplitMix64, d: &TubeDesign| -> Vec2 {
        for _ in 0..10_000 {
            let p = Vec2::new(rng.range(lo.x, hi.x), rng.range(lo.y, hi.y));
            if d.w_tightened.margin(p) >= 0.0 {
                return p;
            }
        }
        d.w_tightened.centroid().unwrap_or(lo)
    };
    let mut pos: Vec<Vec2> = scenario
        .agents
        .iter()
        .zip(designs)
        .map(|(a, d)| a.initial.unwrap_or_else(|| draw(&mut rng, d)))
        .collect();
    let mut nominal = Vec::with_capacity(n);
    let mut rects = Vec::with_capacity(n);
    for _round in 0..max_rounds(n) {
        nominal.clear();
        nominal.extend(pos.iter().zip(sensors).map(|(&x, s)| s.measure(x, 0.0)));
        rects.clear();
        rects.extend(
            nominal
                .iter()
                .zip(&scenario.agents)
                .map(|(&c, a)| UncertainRect::new_unchecked(c, a.half_extent)),
        );
        let approximation = scenario.controller.agent.approximation;
        let cells = guaranteed_cells(&scenario.workspace, &rects, approximation);
        let bad: Vec<usize> = (0..n)
            .filter(|&i| !feasible_start(&cells[i], &designs[i], nominal[i]))
            .collect();
        if bad.is_empty() {
            return Ok(pos);
        }
        if let Some(&i) = bad.iter().find(|&&i| scenario.agents[i].initial.is_some()) {
            return Err(ScenarioError::InfeasibleStart { agent: Some(i) });
        }
        for i in bad {
            pos[i] = draw(&mut rng, &designs[i]);
        }
    }
    Err(ScenarioError::InfeasibleStart { agent: None })
}

fn feasible_start(cell: &ConvexPolygon, design: &TubeDesign, x: Vec2) -> bool {
    let x_set = cell.pontryagin_difference(&design.s_sum);
    x_set.is_full_dimensional() && x_set.margin(x) >= 0.0
}
