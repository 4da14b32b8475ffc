//! The agents' protocol under message loss (`docs/protocol.md`): what an agent makes of the
//! broadcasts it heard, one type, [`Hearing`], used alike by the in-process simulation
//! ([`Simulation::with_faults`](crate::sim::Simulation::with_faults)) and by every agent process
//! over a network (`gvdeploy-zenoh`), so that what is tested in process is what flies.
//!
//! Per control step `k` an agent is handed a [`StepView`] (per neighbour the broadcast heard of
//! step `k`, else the latest heard; whether its process is gone) and:
//! - takes in every acknowledgement it carries ([`Acks`]);
//! - builds every neighbour's rectangle of step `k`: its broadcast of `k` if heard, else the one
//!   heard closest to `k` grown by all its sender's nominal can have done since
//!   ([`Heard::at_step_braking`]), or held when its process is gone ([`Heard::held`]);
//! - builds every neighbour's reach (a rectangle holding all its rectangles of step `k + 1`),
//!   which the agent plans into under loss (`docs/protocol.md`, "Kept cells");
//! - brakes when some live agent is not known to have heard it recently (the acknowledged-motion
//!   rule).
//!
//! The injected faults ([`LinkFaults`]) are drawn from one seeded stream per link and step, so
//! an in-process run ([`LossyLinks`]) and a lockstep run of one process per agent lose the same
//! broadcasts.

mod acks;
mod faults;
#[cfg(test)]
mod leash_campaign;
mod links;
mod message;

pub use crate::agent::LeashBounds;
pub use acks::Acks;
pub use faults::LinkFaults;
pub use links::LossyLinks;
pub use message::Message;

use crate::agent::{Agent, AgentStep, Lossy, Others, Sides, StepInput};
use crate::geometry::Vec2;
use crate::voronoi::{Heard, Leash, Neighbourhood, PointGrid, UncertainRect};

/// What an agent knows of the others at one step.
#[derive(Debug, Clone, Default)]
pub struct StepView {
    /// Per agent, its broadcast of the step if it was heard, else its latest (`None`: never).
    pub latest: Vec<Option<Message>>,
    /// Per agent, whether its process is gone (its liveliness token, over a network).
    pub dead: Vec<bool>,
    /// Whether every live agent's broadcast of the step (or a later one) was heard.
    pub complete: bool,
}

/// What one step made of what it heard.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct HeardCounts {
    /// Neighbours whose broadcast of the step was missing (their last one grown).
    pub stale: u32,
    /// Neighbours held (their process gone).
    pub held: u32,
    /// Whether the agent braked under the acknowledged-motion rule.
    pub braked: bool,
}

/// The fleet-wide numbers every agent's hearing uses (each agent resolves them from the same
/// scenario and plan).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FleetConstants {
    /// The control period `Ts` (s).
    pub ts: f64,
    /// The neighbourhood grid's cell size ([`mean_spacing`](crate::sim::mean_spacing)).
    pub spacing: f64,
    /// The fleet-wide bound on half-diagonals.
    pub h_max: f64,
    /// The communication range, if the scenario has one.
    pub range: Option<f64>,
    /// The acknowledged-motion rule's window.
    pub window: u64,
    /// Periods after a dead neighbour's last broadcast until its vehicle holds position.
    pub hold_steps: u64,
}

/// One agent's hearing of the fleet: the latest broadcast heard of every agent, the
/// acknowledgements, and the buffers of its neighbourhood (reused every step).
#[derive(Debug, Clone)]
pub struct Hearing {
    me: usize,
    fleet: FleetConstants,
    /// Per agent, the broadcast heard closest to the current step (its start before any).
    known: Vec<Heard>,
    /// Per agent, the half-extents of the box bounding its `S̃ ⊕ S` (for the hold rule).
    tubes: Vec<Vec2>,
    acks: Acks,
    /// The agent's leash as of its last step, and the first step whose broadcast carried it.
    leash: (Option<Leash>, u64),
    rects: Vec<UncertainRect>,
    reach: Vec<UncertainRect>,
    centres: Vec<Vec2>,
    grid: PointGrid,
    /// The last broadcasts heard, ungrown, and their grid (where a leashed agent aims).
    heard: (Vec<UncertainRect>, PointGrid),
}

impl Hearing {
    /// Agent `me`'s hearing of a fleet whose agents start as `starts` (each agent's broadcast of
    /// step 0 as [`Agent::heard`] gives it: every process plans the same fleet, so each knows
    /// every start) with tubes bounded by the half-extents `tubes`.
    pub fn new(me: usize, starts: Vec<Heard>, tubes: Vec<Vec2>, fleet: FleetConstants) -> Self {
        let n = starts.len();
        let leash = (starts.get(me).and_then(|h| h.leash), 0);
        Self {
            leash,
            me,
            fleet,
            known: starts,
            tubes,
            acks: Acks::new(n, me, fleet.window),
            rects: Vec::with_capacity(n),
            reach: Vec::with_capacity(n),
            centres: Vec::with_capacity(n),
            grid: PointGrid::new(),
            heard: (Vec::with_capacity(n), PointGrid::new()),
        }
    }

    /// The acknowledgements (what the next broadcast says).
    pub fn acks(&self) -> &Acks {
        &self.acks
    }

    /// The agent's broadcast of step `k`: its rectangle and bounds (`heard`, from
    /// [`Agent::heard`]) and its acknowledgements. `sent_ns` is the sender's clock (latency
    /// figures only); `tube` and `h_bound` its own.
    pub fn message(&self, fleet: u64, heard: &Heard, sent_ns: u64, h_bound: f64) -> Message {
        Message {
            fleet,
            id: self.me as u32,
            step: heard.step,
            sent_ns,
            nominal: heard.rect.center(),
            half_extent: heard.rect.half_extent(),
            speed: heard.speed,
            tube: self.tubes[self.me],
            h_bound,
            input: heard.input,
            input_change: heard.input_change,
            heard_floor: self.acks.floor(),
            heard_mask: self.acks.mask_for(heard.step),
            leash: heard.leash,
            leash_mask: self.acks.leash_mask(),
        }
    }

    /// Step `k` of `agent` (this hearing's agent) with measurement `y` (`None`: the pose did not
    /// arrive) from what `view` holds: the cell from every neighbour's rectangle of step `k`,
    /// under loss the plan into the cell of their reach, and the brake of the
    /// acknowledged-motion rule ([`Lossy`]) — or, for an agent that flies a leash,
    /// no brake, and its anchor allowed to move once every live agent is known to have heard a
    /// broadcast carrying its current leash.
    pub fn step<'a>(
        &mut self,
        agent: &'a mut Agent,
        view: &StepView,
        k: u64,
        y: Option<Vec2>,
    ) -> (AgentStep<'a>, HeardCounts) {
        let leash = agent.leash();
        if leash != self.leash.0 {
            // moved at the end of the last step: first carried by the broadcast of this one
            self.leash = (leash, k);
        }
        (self.acks).fly_leash(leash.map(|l| (l.epoch, self.leash.1)));
        self.acks.hear(view);
        let counts = self.neighbours(view, k, agent.broadcast());
        self.reach_into(view, k);
        let brake = leash.is_none() && self.acks.unacknowledged(view, k);
        let may = self.acks.all_know_leash(view);
        agent.allow_anchor_move(may.then(|| self.side_gaps()));
        let under_loss = counts.stale + counts.held > 0;
        if under_loss && leash.is_some() {
            self.last_heard(agent.broadcast());
        }
        self.centres.clear();
        self.centres
            .extend(self.rects.iter().map(UncertainRect::center));
        self.grid.rebuild(&self.centres, self.fleet.spacing);
        // a grown rectangle's half-diagonal exceeds the fleet's bound, which the pruning of far
        // agents and the range rely on: the largest one bounds them (the fleet's without loss)
        let hood = Neighbourhood {
            rects: &self.rects,
            grid: &self.grid,
            h_max: Neighbourhood::largest_half_diagonal(&self.rects).max(self.fleet.h_max),
            range: self.fleet.range,
        };
        let reach = Neighbourhood {
            rects: &self.reach,
            h_max: Neighbourhood::largest_half_diagonal(&self.reach).max(hood.h_max),
            ..hood
        };
        let aim = Neighbourhood {
            rects: &self.heard.0,
            grid: &self.heard.1,
            h_max: Neighbourhood::largest_half_diagonal(&self.heard.0).max(self.fleet.h_max),
            range: self.fleet.range,
        };
        let lossy = Lossy {
            reach: under_loss.then_some(&reach),
            aim: (under_loss && leash.is_some()).then_some(&aim),
            brake,
        };
        let (me, hood) = (self.me, &hood);
        let others = Others::Near { me, hood, lossy };
        let step = agent.step(StepInput {
            measured: y,
            others,
        });
        let braked = brake;
        (step, HeardCounts { braked, ..counts })
    }

    /// On each side of this agent (below and above its nominal, per axis), the distance from its
    /// rectangle to the nearest other rectangle of this step (their boxes', as grown) that
    /// faces that side: that reaches past the agent's nominal on it. A neighbour beside the
    /// agent faces its side and, where it spans the agent's nominal, the sides across it too;
    /// so a side faces nobody only where every neighbour lies wholly beyond the other side
    /// (2026-12-25: facing by the rectangles' edges alone let a neighbour that came round
    /// an agent meet a box grown on its free side, docs/protocol.md, "The lengths").
    fn side_gaps(&self) -> Sides {
        let mut gaps = Sides::all(f64::INFINITY);
        let Some(own) = self.rects.get(self.me) else {
            return gaps;
        };
        let c = own.center();
        for (_, r) in (self.rects.iter().enumerate()).filter(|&(j, _)| j != self.me) {
            let (lo, hi) = (r.center() - r.half_extent(), r.center() + r.half_extent());
            let d = (r.center() - c).abs() - r.half_extent() - own.half_extent();
            let gap = Vec2::new(d.x.max(0.0), d.y.max(0.0)).norm();
            let note = |side: &mut f64, faces: bool| {
                if faces {
                    *side = side.min(gap);
                }
            };
            note(&mut gaps.below.x, lo.x < c.x);
            note(&mut gaps.above.x, hi.x > c.x);
            note(&mut gaps.below.y, lo.y < c.y);
            note(&mut gaps.above.y, hi.y > c.y);
        }
        gaps
    }

    /// Every agent's last broadcast heard, ungrown (the agent's own, `own`, at its index), and
    /// their grid.
    fn last_heard(&mut self, own: UncertainRect) {
        let (rects, grid) = &mut self.heard;
        rects.clear();
        rects.extend(self.known.iter().map(|h| h.rect));
        if let Some(slot) = rects.get_mut(self.me) {
            *slot = own;
        }
        self.centres.clear();
        self.centres.extend(rects.iter().map(UncertainRect::center));
        grid.rebuild(&self.centres, self.fleet.spacing);
    }

    /// The last step at which `j` may have moved freely: for ever when it flies a leash (its
    /// leash bounds it instead), else as the acknowledgements say ([`Acks::free_until`]).
    fn free_until(acks: &Acks, j: usize, last: &Heard) -> u64 {
        if last.leash.is_some() {
            u64::MAX
        } else {
            acks.free_until(j)
        }
    }

    /// The rectangles of step `k` (the agent's own, `own`, at its index): each neighbour's
    /// step-`k` broadcast if heard, else its last one grown, or held when it is dead.
    fn neighbours(&mut self, view: &StepView, k: u64, own: UncertainRect) -> HeardCounts {
        self.rects.clear();
        let mut counts = HeardCounts::default();
        for (j, last) in self.known.iter_mut().enumerate() {
            if j == self.me {
                self.rects.push(own);
                continue;
            }
            if let Some(m) = view.latest.get(j).copied().flatten() {
                // the broadcast heard closest to step k (the newer of two as close)
                let (new, old) = (m.step.abs_diff(k), last.step.abs_diff(k));
                if new < old || (new == old && m.step > last.step) {
                    *last = m.heard();
                }
            }
            // a dead agent's broadcast of step k itself is still exact for step k
            let dead = view.dead.get(j).copied().unwrap_or(false) && last.step != k;
            let r = if dead {
                counts.held += 1;
                last.held(self.tubes[j], self.fleet.hold_steps, self.fleet.ts)
            } else {
                last.at_step_braking(k, self.fleet.ts, Self::free_until(&self.acks, j, last))
            };
            counts.stale += u32::from(!dead && last.step != k);
            self.rects.push(r);
        }
        counts
    }

    /// For every neighbour, a rectangle centred on its rectangle of step `k` that holds all its
    /// rectangles of step `k + 1`: its last broadcast moved to `k + 1`, or held when it is dead
    /// (both when it died after its broadcast of `k`). The agent's own entry is a copy of its
    /// rectangle (the agent replaces it with its own reach).
    fn reach_into(&mut self, view: &StepView, k: u64) {
        self.reach.clear();
        let (ts, hold) = (self.fleet.ts, self.fleet.hold_steps);
        for (j, (last, now)) in self.known.iter().zip(&self.rects).enumerate() {
            if j == self.me {
                self.reach.push(*now);
                continue;
            }
            let dead = view.dead.get(j).copied().unwrap_or(false);
            let moved = || last.at_step_braking(k + 1, ts, Self::free_until(&self.acks, j, last));
            let held = || last.held(self.tubes[j], hold, ts);
            let next = if dead && last.step != k {
                UncertainRect::around(now.center(), &[held()])
            } else if dead {
                UncertainRect::around(now.center(), &[held(), moved()])
            } else {
                UncertainRect::around(now.center(), &[moved()])
            };
            self.reach.push(next);
        }
    }
}
