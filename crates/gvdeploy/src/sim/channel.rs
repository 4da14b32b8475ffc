//! A lossy broadcast channel for in-process runs: the network of `docs/protocol.md` without the
//! network. Each agent hears each other agent's step-`k` broadcast with probability `1 − loss`
//! (seeded, drawn in fleet order so that a run does not depend on the threads), and uses the
//! last one it heard, grown by the motion its sender's nominal can have made since
//! ([`Heard::at_step`]). A stand-in for the transport's faults, to test what loss does to a
//! fleet: the cells only shrink, so the guarantees hold, and the record shows the cost.

use crate::agent::Broadcast;
use crate::rng::SplitMix64;
use crate::voronoi::Heard;

/// The channel's state: every agent's last heard broadcast of every other.
#[derive(Debug, Clone)]
pub struct LossyChannel {
    loss: f64,
    rng: SplitMix64,
    n: usize,
    /// `last[i * n + j]`: what agent `i` last heard from `j`.
    last: Vec<Heard>,
    /// Broadcasts lost so far.
    lost: u64,
    /// Broadcasts delivered so far.
    delivered: u64,
}

impl LossyChannel {
    /// A channel that loses each broadcast with probability `loss` (in `[0, 1)`; `None`
    /// otherwise), with its own seed.
    pub fn new(loss: f64, seed: u64) -> Option<Self> {
        (0.0..1.0).contains(&loss).then(|| Self {
            loss,
            rng: SplitMix64::new(seed),
            n: 0,
            last: Vec::new(),
            lost: 0,
            delivered: 0,
        })
    }

    /// Delivers the step-`k` broadcasts ([`Agent::heard`](crate::agent::Agent::heard)): each
    /// reaches each other agent unless lost; at the first step every one arrives (the start
    /// every agent is given).
    pub(super) fn deliver(&mut self, broadcasts: &[Heard]) {
        let n = broadcasts.len();
        let first = self.n != n;
        if first {
            self.n = n;
            self.last.clear();
        }
        for i in 0..n {
            for (j, &heard) in broadcasts.iter().enumerate() {
                if first {
                    self.last.push(heard);
                } else if i != j && self.rng.uniform() < self.loss {
                    self.lost += 1;
                } else {
                    self.delivered += u64::from(i != j);
                    self.last[i * n + j] = heard;
                }
            }
        }
    }

    /// Agent `i`'s view at step `k`: the others' last broadcasts, grown.
    pub(super) fn view_into(&self, i: usize, k: u64, ts: f64, out: &mut Vec<Broadcast>) {
        out.clear();
        let row = &self.last[i * self.n..(i + 1) * self.n];
        let others = row.iter().enumerate().filter(|&(j, _)| j != i);
        out.extend(others.map(|(_, h)| h.at_step(k, ts)));
    }

    /// Broadcasts lost and delivered so far (between distinct agents).
    pub fn counts(&self) -> (u64, u64) {
        (self.lost, self.delivered)
    }
}
