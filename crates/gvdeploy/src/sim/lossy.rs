//! A simulation over lossy links: every agent hears the fleet through its own [`Hearing`] (the
//! protocol every agent process runs, `docs/protocol.md`) from what [`LossyLinks`] delivered.

use crate::agent::Agent;
use crate::protocol::Message;
use crate::protocol::{FleetConstants, HeardCounts, Hearing, LinkFaults, LossyLinks};

/// The most agents a lossy run takes (every agent keeps a view of every other).
pub const MAX_LOSSY_AGENTS: usize = 1000;

/// What the protocol did over a run (the figures of `summary.json`'s `transport` section).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LossCounts {
    /// Broadcasts lost between distinct agents.
    pub lost: u64,
    /// Broadcasts delivered between distinct agents.
    pub delivered: u64,
    /// Neighbours' broadcasts missing at their step (grown), summed over agents and steps.
    pub stale: u64,
    /// Neighbours held, summed over agents and steps.
    pub held: u64,
    /// Agent-steps that kept a cell (`docs/protocol.md`, "Kept cells").
    pub kept: u64,
    /// Agent-steps braked by the acknowledged-motion rule.
    pub braked: u64,
}

/// The protocol's state of a lossy run.
#[derive(Debug, Clone)]
pub(super) struct Lossy {
    pub(super) links: LossyLinks,
    sent: Vec<Message>,
    pub(super) counts: LossCounts,
}

impl Lossy {
    /// The protocol of `agents` (each at its start) over links with `faults`, and every agent's
    /// hearing.
    pub(super) fn new(
        agents: &[Agent],
        faults: LinkFaults,
        realtime: bool,
        fleet: FleetConstants,
    ) -> (Self, Vec<Hearing>) {
        let starts: Vec<_> = agents.iter().map(|a| a.heard(0)).collect();
        let tubes: Vec<_> = agents.iter().map(Agent::tube_half_extent).collect();
        let hearings = (0..agents.len())
            .map(|i| Hearing::new(i, starts.clone(), tubes.clone(), fleet))
            .collect();
        let lossy = Self {
            links: LossyLinks::new(agents.len(), faults, realtime, fleet.ts),
            sent: Vec::with_capacity(agents.len()),
            counts: LossCounts::default(),
        };
        (lossy, hearings)
    }

    /// Sends every agent's broadcast of step `k` over the links.
    pub(super) fn send(
        &mut self,
        agents: &[Agent],
        hearings: &[Option<Hearing>],
        k: u64,
        h_bound: f64,
    ) {
        self.sent.clear();
        let wire = |(a, h): (&Agent, &Option<Hearing>)| {
            h.as_ref().map(|h| h.message(0, &a.heard(k), 0, h_bound))
        };
        self.sent
            .extend(agents.iter().zip(hearings).filter_map(wire));
        self.links.deliver(k, &self.sent);
    }

    /// Adds one agent-step's counts.
    pub(super) fn count(&mut self, c: HeardCounts, kept: bool) {
        self.counts.stale += u64::from(c.stale);
        self.counts.held += u64::from(c.held);
        self.counts.braked += u64::from(c.braked);
        self.counts.kept += u64::from(kept);
    }

    /// The counts so far.
    pub(super) fn counts(&self) -> LossCounts {
        let (lost, delivered) = self.links.counts();
        LossCounts {
            lost,
            delivered,
            ..self.counts
        }
    }
}
