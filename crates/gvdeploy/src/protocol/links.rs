//! The fleet's links in process: every agent's broadcast of every step delivered to every other
//! agent or lost, as [`LinkFaults`] draws it for that link and step — the same draw a lockstep
//! run of one process per agent makes, so both lose the same broadcasts.
//!
//! Two clocks, as over a network:
//! - **lockstep**: a broadcast that is not lost is heard at its own step (a lockstep agent waits
//!   for it: delay and jitter change when it arrives, not what is heard);
//! - **real time**: a broadcast of step `s` is sent one period before its step's tick (step 0's
//!   at the start) and heard from the first tick after its delay, step `s + ⌊d / Ts⌋` for a
//!   delay `d` (a broadcast later than a period is used late, grown; the compute time of a step
//!   is not modelled).

use super::{LinkFaults, StepView};
use crate::protocol::Message;

/// Every receiver's view of the fleet, kept up to date step by step (no allocation per step;
/// `complete` is left unset: nobody in process waits on it).
#[derive(Debug, Clone)]
pub struct LossyLinks {
    faults: LinkFaults,
    /// Real time (broadcasts later than a period are heard late) or lockstep.
    realtime: bool,
    ts: f64,
    /// Per receiver, what it has heard: the newest broadcast of each sender.
    views: Vec<StepView>,
    /// Broadcasts on their way: (step from which visible, receiver, broadcast).
    in_flight: Vec<(u64, usize, Message)>,
    lost: u64,
    delivered: u64,
}

impl LossyLinks {
    /// The links of a fleet of `n` agents with control period `ts`.
    pub fn new(n: usize, faults: LinkFaults, realtime: bool, ts: f64) -> Self {
        let view = StepView {
            latest: vec![None; n],
            dead: vec![false; n],
            complete: false,
        };
        Self {
            faults,
            realtime,
            ts,
            views: vec![view; n],
            in_flight: Vec::new(),
            lost: 0,
            delivered: 0,
        }
    }

    /// Sends every agent's broadcast of step `k` (`sent[j]` is agent `j`'s), and makes visible
    /// what is due at step `k`.
    pub fn deliver(&mut self, k: u64, sent: &[Message]) {
        let n = self.views.len();
        for (j, m) in sent.iter().enumerate() {
            for i in 0..n {
                let Some(delay) = self.faults.draw(j as u32, i as u32, m.step) else {
                    self.lost += 1;
                    continue;
                };
                self.delivered += u64::from(i != j);
                let late = if self.realtime {
                    (delay.as_secs_f64() / self.ts).floor() as u64
                } else {
                    0
                };
                if late == 0 {
                    Self::hear(&mut self.views[i], j, m);
                } else {
                    self.in_flight.push((m.step + late, i, *m));
                }
            }
        }
        let views = &mut self.views;
        self.in_flight.retain(|(due, i, m)| {
            let arrived = *due <= k;
            if arrived {
                Self::hear(&mut views[*i], m.id as usize, m);
            }
            !arrived
        });
    }

    /// Keeps the newer of what `view` holds of `j` and `m`.
    fn hear(view: &mut StepView, j: usize, m: &Message) {
        let slot = &mut view.latest[j];
        if slot.is_none_or(|old| old.step < m.step) {
            *slot = Some(*m);
        }
    }

    /// Every agent's view, in fleet order.
    pub fn views(&self) -> &[StepView] {
        &self.views
    }

    /// Broadcasts lost and delivered so far (between distinct agents).
    pub fn counts(&self) -> (u64, u64) {
        (self.lost, self.delivered)
    }
}
