//! The broadcast bus over Zenoh (feature `bus`): sessions with multicast scouting off and
//! explicit endpoints, each agent's broadcast published and the others' heard.

use crate::keys::{FleetKeys, Rejection, SIGNED_LEN};
use crate::session::{zenoh_err, BusError};
pub use gvdeploy::protocol::{LinkFaults, StepView};
use gvdeploy_scenario::record::Rejections;

use gvdeploy::protocol::Message;
use std::collections::VecDeque;
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};
use zenoh::Wait;

/// Broadcasts kept per sender: a neighbour runs at most one step ahead in lockstep.
const HISTORY: usize = 8;

/// A broadcast as it arrived, visible from `visible` (the injected delay).
#[derive(Debug, Clone, Copy)]
struct Arrived {
    msg: Message,
    visible: Instant,
    /// Lost by the injected faults: in lockstep a lost broadcast is received (every agent
    /// waits for every other's) but never used, so that what each agent hears is the fault
    /// draw's alone, as in process ([`gvdeploy::protocol::LossyLinks`]).
    lost: bool,
}

/// What the subscriptions have heard.
#[derive(Debug, Default)]
struct Heard {
    /// The last [`HISTORY`] broadcasts of each sender, by step.
    history: Vec<VecDeque<Arrived>>,
    /// Senders whose liveliness token is gone.
    dead: Vec<bool>,
    /// Senders whose liveliness token has been seen.
    joined: Vec<bool>,
    /// Messages dropped as foreign or broken.
    ignored: u64,
    /// Broadcasts lost by the injected faults.
    lost: u64,
    /// Signed fleets: what was refused, by reason.
    rejected: Rejections,
    /// The step this agent waits for (signed fleets refuse, unchecked, steps far beyond it).
    current: u64,
    /// Per sender, the newest step accepted.
    newest: Vec<Option<u64>>,
}

/// How far beyond this agent's step a neighbour's broadcast may be (lockstep: one step, and the
/// broadcast past the last step; real time: the next step's, sent early).
const AHEAD: u64 = 2;

/// Why a signed fleet's agent refused a message (`summary.json`'s `transport.rejected`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Refusal {
    Unsigned,
    BadSignature,
    Replayed,
    OutOfRate,
}

impl From<Rejection> for Refusal {
    fn from(r: Rejection) -> Self {
        match r {
            Rejection::Unsigned => Refusal::Unsigned,
            Rejection::BadSignature => Refusal::BadSignature,
        }
    }
}

impl Heard {
    /// Counts a refusal of a message that claimed to come from `claimed` (its id on the wire,
    /// from 0; `None` when too short to claim any): the first is kept with its time and the
    /// sender it claimed (from 1; 0 for none, and ids beyond the fleet as they came).
    fn reject(&mut self, why: Refusal, claimed: Option<u32>) {
        let r = &mut self.rejected;
        match why {
            Refusal::Unsigned => r.unsigned += 1,
            Refusal::BadSignature => r.bad_signature += 1,
            Refusal::Replayed => r.replayed += 1,
            Refusal::OutOfRate => r.out_of_rate += 1,
        }
        if r.first.is_none() {
            let ns = std::time::SystemTime::now()
                .duration_since(std::time::SystemTime::UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos() as u64);
            r.first = Some((ns, claimed.map_or(0, |c| c as usize + 1)));
        }
    }

    /// A signed payload's broadcast bytes, if it is one this agent may use: cheap refusals
    /// first (length, a step out of reach, a replay, a copy of one already held), the signature
    /// last.
    fn admit<'a>(&mut self, bytes: &'a [u8], keys: &FleetKeys, agents: u32) -> Option<&'a [u8]> {
        let Some(claimed) =
            (bytes.get(12..16)).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        else {
            self.reject(Refusal::Unsigned, None);
            return None;
        };
        if bytes.len() != SIGNED_LEN || claimed >= agents {
            self.reject(Refusal::Unsigned, Some(claimed));
            return None;
        }
        let mut step = [0u8; 8];
        step.copy_from_slice(&bytes[16..24]);
        let step = u64::from_le_bytes(step);
        if step > self.current + AHEAD {
            self.reject(Refusal::OutOfRate, Some(claimed));
            return None;
        }
        let id = claimed as usize;
        if self.history[id].iter().any(|a| a.msg.step == step) {
            return None;
        }
        if self.newest[id].is_some_and(|n| step + 1 < n) {
            self.reject(Refusal::Replayed, Some(claimed));
            return None;
        }
        match keys.verify(bytes, claimed) {
            Ok(wire) => Some(wire),
            Err(why) => {
                self.reject(why.into(), Some(claimed));
                None
            }
        }
    }
}

/// One agent's end of the bus.
pub struct BroadcastBus {
    fleet: u64,
    session: zenoh::Session,
    publisher: zenoh::pubsub::Publisher<'static>,
    _subscriber: zenoh::pubsub::Subscriber<()>,
    _liveliness: zenoh::pubsub::Subscriber<()>,
    /// The membership token, once joined.
    token: Option<zenoh::liveliness::LivelinessToken>,
    /// This agent (0-based, as on the wire).
    id: u32,
    heard: Arc<(Mutex<Heard>, Condvar)>,
    keys: Option<Arc<FleetKeys>>,
    /// Lockstep: injected losses are received and not used (see [`Arrived::lost`]).
    lockstep: bool,
}

impl BroadcastBus {
    /// Opens agent `id`'s session of fleet `fleet` (of `agents` agents) with `config`
    /// ([`crate::session_config`]), subscribes to the others' broadcasts and tokens, and joins
    /// the fleet ([`join`](Self::join)); `faults` are applied to what it hears. With `keys`,
    /// every broadcast is signed and only broadcasts signed by their sender are heard.
    pub fn open(
        config: zenoh::Config,
        fleet: u64,
        id: u32,
        agents: u32,
        faults: (LinkFaults, bool),
        keys: Option<Arc<FleetKeys>>,
    ) -> Result<Self, BusError> {
        let mut bus = Self::open_unjoined(config, fleet, id, agents, faults, keys)?;
        bus.join()?;
        Ok(bus)
    }

    /// As [`open`](Self::open), without joining: the other agents do not count this one a
    /// member yet (an agent that first engages its vehicle, on this session, joins after).
    pub fn open_unjoined(
        config: zenoh::Config,
        fleet: u64,
        id: u32,
        agents: u32,
        (faults, lockstep): (LinkFaults, bool),
        keys: Option<Arc<FleetKeys>>,
    ) -> Result<Self, BusError> {
        let session = zenoh::open(config).wait().map_err(zenoh_err)?;
        let root = format!("gvdeploy/{fleet:016x}");
        let publisher = (session.declare_publisher(format!("{root}/broadcast/{id}")))
            .wait()
            .map_err(zenoh_err)?;
        let heard = Arc::new((
            Mutex::new(Heard {
                history: vec![VecDeque::new(); agents as usize],
                dead: vec![false; agents as usize],
                joined: vec![false; agents as usize],
                newest: vec![None; agents as usize],
                ..Heard::default()
            }),
            Condvar::new(),
        ));
        let sink = heard.clone();
        let verifier = keys.clone();
        let subscriber = (session.declare_subscriber(format!("{root}/broadcast/*")))
            .callback(move |sample| {
                let bytes = sample.payload().to_bytes();
                let (lock, ready) = &*sink;
                let Ok(mut h) = lock.lock() else { return };
                let wire = match &verifier {
                    None => Some(&bytes[..]),
                    Some(k) => h.admit(&bytes, k, agents),
                };
                let Some(wire) = wire else { return };
                let decoded = crate::wire::decode(wire, fleet, agents);
                let Ok(m) = decoded else {
                    h.ignored += 1;
                    return;
                };
                let fate = faults.draw(m.id, id, m.step);
                if fate.is_none() && !lockstep {
                    h.lost += 1;
                    return;
                }
                // in lockstep a step waits for its broadcasts whatever their delay: the injected
                // delay would change nothing but the wall time, so it is not slept
                let delay = match lockstep {
                    true => Duration::ZERO,
                    false => fate.unwrap_or(faults.delay),
                };
                let newest = &mut h.newest[m.id as usize];
                *newest = Some(newest.map_or(m.step, |n| n.max(m.step)));
                let kept = &mut h.history[m.id as usize];
                if !kept.iter().any(|old| old.msg.step == m.step) {
                    let at = kept.iter().position(|old| old.msg.step > m.step);
                    let arrived = Arrived {
                        msg: m,
                        visible: Instant::now() + delay,
                        lost: fate.is_none(),
                    };
                    kept.insert(at.unwrap_or(kept.len()), arrived);
                    if kept.len() > HISTORY {
                        kept.pop_front();
                    }
                    h.lost += u64::from(fate.is_none());
                }
                ready.notify_all();
            })
            .wait()
            .map_err(zenoh_err)?;
        let sink = heard.clone();
        let liveliness = (session.liveliness())
            .declare_subscriber(format!("{root}/alive/*"))
            .history(true)
            .callback(move |sample| {
                let who = sample.key_expr().as_str().rsplit('/').next();
                let Some(j) = who.and_then(|s| s.parse::<usize>().ok()) else {
                    return;
                };
                let (lock, ready) = &*sink;
                let Ok(mut h) = lock.lock() else { return };
                let gone = sample.kind() == zenoh::sample::SampleKind::Delete;
                if j < h.dead.len() {
                    h.dead[j] = gone;
                    h.joined[j] = true;
                }
                ready.notify_all();
            })
            .wait()
            .map_err(zenoh_err)?;
        Ok(Self {
            fleet,
            id,
            session,
            publisher,
            _subscriber: subscriber,
            _liveliness: liveliness,
            token: None,
            heard,
            keys,
            lockstep,
        })
    }

    /// Joins the fleet: declares this agent's liveliness token, which lives as long as this
    /// session (docs/protocol.md); once is enough.
    pub fn join(&mut self) -> Result<(), BusError> {
        if self.token.is_none() {
            let key = format!("gvdeploy/{:016x}/alive/{}", self.fleet, self.id);
            let token = self.session.liveliness().declare_token(key).wait();
            self.token = Some(token.map_err(zenoh_err)?);
        }
        Ok(())
    }

    /// Publishes this agent's broadcast.
    pub fn publish(&self, m: &Message) -> Result<(), BusError> {
        debug_assert_eq!(m.fleet, self.fleet);
        let wire = crate::wire::encode(m);
        let payload = match &self.keys {
            Some(k) => k.sign(&wire).to_vec(),
            None => wire.to_vec(),
        };
        self.publisher.put(payload).wait().map_err(zenoh_err)
    }

    /// Lockstep: waits until every live sender's broadcast of step `k` has been received (lost
    /// by the injected faults or not), or for `wait` at most; returns what is known then, per
    /// sender the newest broadcast up to step `k` not lost. Real time (`wait` zero): per sender
    /// its broadcast of step `k`, else the latest received.
    pub fn wait_for_step(&self, k: u64, wait: Duration) -> StepView {
        let (lock, ready) = &*self.heard;
        let until = Instant::now() + wait;
        let Ok(mut h) = lock.lock() else {
            return StepView::default();
        };
        h.current = h.current.max(k);
        loop {
            let now = Instant::now();
            let visible = |a: &&Arrived| a.visible <= now;
            // lockstep: step k itself once it is visible (a later one may pass it under jitter:
            // it was received first, over the sender's one ordered link, and is waited for), or
            // a later one when step k never came (a sender far ahead of a paused agent); then
            // the newest broadcast up to k that the faults did not lose, which every earlier
            // step waited for: what the in-process links deliver
            let arrived = |kept: &VecDeque<Arrived>| {
                let later = kept.iter().filter(visible).any(|a| a.msg.step >= k);
                if !self.lockstep {
                    return later;
                }
                match kept.iter().find(|a| a.msg.step == k) {
                    Some(a) => a.visible <= now,
                    None => later,
                }
            };
            let done = (h.history.iter().zip(&h.dead)).all(|(kept, &dead)| dead || arrived(kept));
            if done || now >= until {
                let at_k = |kept: &VecDeque<Arrived>| {
                    if self.lockstep {
                        let heard = |a: &&Arrived| visible(a) && !a.lost && a.msg.step <= k;
                        return kept.iter().rev().find(heard).map(|a| a.msg);
                    }
                    let mut seen = kept.iter().filter(visible);
                    let latest = kept.iter().rev().find(visible);
                    seen.find(|a| a.msg.step == k).or(latest).map(|a| a.msg)
                };
                return StepView {
                    latest: h.history.iter().map(at_k).collect(),
                    dead: h.dead.clone(),
                    complete: done,
                };
            }
            // wake for the next delayed message to become visible, or the deadline
            let next = (h.history.iter().flatten())
                .map(|a| a.visible)
                .filter(|&v| v > now)
                .min()
                .map_or(until, |v| v.min(until));
            match ready.wait_timeout(h, next - now) {
                Ok((guard, _)) => h = guard,
                Err(_) => return StepView::default(),
            }
        }
    }

    /// Waits until every agent's liveliness token has been seen (each agent has joined), or for
    /// `wait` at most; returns whether all have.
    pub fn wait_for_members(&self, wait: Duration) -> bool {
        let (lock, ready) = &*self.heard;
        let until = Instant::now() + wait;
        let Ok(mut h) = lock.lock() else {
            return false;
        };
        loop {
            if h.joined.iter().all(|&j| j) {
                return true;
            }
            let now = Instant::now();
            if now >= until {
                return false;
            }
            match ready.wait_timeout(h, until - now) {
                Ok((guard, _)) => h = guard,
                Err(_) => return false,
            }
        }
    }

    /// Real time: what is known now (no waiting).
    pub fn view(&self, k: u64) -> StepView {
        self.wait_for_step(k, Duration::ZERO)
    }

    /// Messages dropped as foreign or broken, and broadcasts lost by the injected faults.
    pub fn counts(&self) -> (u64, u64) {
        self.heard.0.lock().map_or((0, 0), |h| (h.ignored, h.lost))
    }

    /// What a signed fleet's agent refused so far.
    pub fn rejections(&self) -> Rejections {
        self.heard
            .0
            .lock()
            .map_or(Rejections::default(), |h| h.rejected)
    }

    /// The session.
    pub fn session(&self) -> &zenoh::Session {
        &self.session
    }

    /// Waits up to `patience` for a router or a peer to be linked to this session; false if
    /// none was. A process whose endpoints reach nobody would otherwise wait for members, then
    /// step alone on its neighbours' starts, saying nothing of why.
    pub fn reaches_anyone(&self, patience: Duration) -> bool {
        use zenoh::Wait;
        let until = Instant::now() + patience;
        loop {
            let info = self.session.info();
            if info.routers_zid().wait().next().is_some()
                || info.peers_zid().wait().next().is_some()
            {
                return true;
            }
            if Instant::now() >= until {
                return false;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

#[cfg(test)]
mod tests;
