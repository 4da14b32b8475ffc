//! # gvdeploy-zenoh
//!
//! The broadcast transport of `docs/protocol.md` over Zenoh: each agent publishes its
//! [`WireBroadcast`] under `gvdeploy/<fleet>/broadcast/<id>` every control step and hears the
//! others' through one subscription, keeping the latest broadcast of each sender. Messages of
//! another fleet or protocol version, of unknown senders or with broken numbers are counted and
//! dropped, never used.
//!
//! **Status**: the bus (sessions, hygiene, publish, lockstep wait) is built and tested on
//! loopback; the agent processes and the launcher of issue 12 build on it next.
//!
//! **Network hygiene**: every session is a peer with multicast scouting off and its listen
//! endpoints set explicitly ([`session_config`]); by default it listens on loopback only, on a
//! port the operating system chose.

use gvdeploy::voronoi::WireBroadcast;
use std::collections::VecDeque;
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};
use zenoh::Wait;

/// Why the bus could not be set up.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BusError {
    /// Zenoh refused the configuration or the session.
    #[error("zenoh: {0}")]
    Zenoh(String),
    /// An endpoint that is not `tcp/<address>:<port>`.
    #[error("{0} is not a TCP endpoint; allowed: tcp/<address>:<port>, e.g. tcp/127.0.0.1:7447")]
    Endpoint(String),
}

fn zenoh_err(e: impl std::fmt::Display) -> BusError {
    BusError::Zenoh(e.to_string())
}

/// A free TCP port on the loopback interface (bound, read and released: the session binds it
/// right after, so another process taking it in between is the only, unlikely, failure).
pub fn free_loopback_port() -> Result<u16, BusError> {
    let l = std::net::TcpListener::bind("127.0.0.1:0").map_err(zenoh_err)?;
    Ok(l.local_addr().map_err(zenoh_err)?.port())
}

/// The configuration of every session: a peer, multicast scouting off, listening exactly on
/// `listen` and connecting to `connect` (each `tcp/<address>:<port>`).
pub fn session_config(listen: &[String], connect: &[String]) -> Result<zenoh::Config, BusError> {
    for e in listen.iter().chain(connect) {
        if !e.starts_with("tcp/") || !e.contains(':') {
            return Err(BusError::Endpoint(e.clone()));
        }
    }
    let list = |v: &[String]| {
        let quoted: Vec<String> = v.iter().map(|e| format!("\"{e}\"")).collect();
        format!("[{}]", quoted.join(","))
    };
    let mut c = zenoh::Config::default();
    for (key, value) in [
        ("mode", "\"peer\"".to_string()),
        ("scouting/multicast/enabled", "false".to_string()),
        ("listen/endpoints", list(listen)),
        ("connect/endpoints", list(connect)),
    ] {
        c.insert_json5(key, &value).map_err(zenoh_err)?;
    }
    Ok(c)
}

/// Broadcasts kept per sender: a neighbour runs at most one step ahead in lockstep.
const HISTORY: usize = 8;

/// What the subscription has heard.
#[derive(Debug, Default)]
struct Heard {
    /// The last [`HISTORY`] broadcasts of each sender, by step.
    history: Vec<VecDeque<WireBroadcast>>,
    /// Messages dropped, by reason.
    ignored: u64,
}

/// One agent's end of the bus.
pub struct BroadcastBus {
    fleet: u64,
    session: zenoh::Session,
    publisher: zenoh::pubsub::Publisher<'static>,
    _subscriber: zenoh::pubsub::Subscriber<()>,
    heard: Arc<(Mutex<Heard>, Condvar)>,
}

impl BroadcastBus {
    /// Opens agent `id`'s session of fleet `fleet` (of `agents` agents) with `config`
    /// ([`session_config`]).
    pub fn open(config: zenoh::Config, fleet: u64, id: u32, agents: u32) -> Result<Self, BusError> {
        let session = zenoh::open(config).wait().map_err(zenoh_err)?;
        let key = format!("gvdeploy/{fleet:016x}/broadcast/{id}");
        let publisher = session.declare_publisher(key).wait().map_err(zenoh_err)?;
        let heard = Arc::new((
            Mutex::new(Heard {
                history: vec![VecDeque::new(); agents as usize],
                ignored: 0,
            }),
            Condvar::new(),
        ));
        let sink = heard.clone();
        let all = format!("gvdeploy/{fleet:016x}/broadcast/*");
        let subscriber = session
            .declare_subscriber(all)
            .callback(move |sample| {
                let bytes = sample.payload().to_bytes();
                let decoded = WireBroadcast::decode(&bytes, fleet, agents);
                let (lock, ready) = &*sink;
                let Ok(mut h) = lock.lock() else { return };
                match decoded {
                    Ok(m) => {
                        let kept = &mut h.history[m.id as usize];
                        if !kept.iter().any(|old| old.step == m.step) {
                            let at = kept.iter().position(|old| old.step > m.step);
                            kept.insert(at.unwrap_or(kept.len()), m);
                            if kept.len() > HISTORY {
                                kept.pop_front();
                            }
                        }
                        ready.notify_all();
                    }
                    Err(_) => h.ignored += 1,
                }
            })
            .wait()
            .map_err(zenoh_err)?;
        Ok(Self {
            fleet,
            session,
            publisher,
            _subscriber: subscriber,
            heard,
        })
    }

    /// Publishes this agent's broadcast.
    pub fn publish(&self, m: &WireBroadcast) -> Result<(), BusError> {
        debug_assert_eq!(m.fleet, self.fleet);
        self.publisher
            .put(m.encode().to_vec())
            .wait()
            .map_err(zenoh_err)
    }

    /// Lockstep: waits until every sender in `senders` has been heard at step `k` or later, or
    /// until `deadline`; returns for every agent its step-`k` broadcast if it was heard, else
    /// the latest one (`None`: never heard).
    pub fn wait_for_step(
        &self,
        k: u64,
        senders: &[u32],
        deadline: Duration,
    ) -> Vec<Option<WireBroadcast>> {
        let (lock, ready) = &*self.heard;
        let until = Instant::now() + deadline;
        let Ok(mut h) = lock.lock() else {
            return Vec::new();
        };
        loop {
            let done = senders.iter().all(|&s| {
                (h.history.get(s as usize))
                    .and_then(|kept| kept.back())
                    .is_some_and(|m| m.step >= k)
            });
            let now = Instant::now();
            if done || now >= until {
                let at_k = |kept: &VecDeque<WireBroadcast>| {
                    kept.iter().find(|m| m.step == k).or(kept.back()).copied()
                };
                return h.history.iter().map(at_k).collect();
            }
            match ready.wait_timeout(h, until - now) {
                Ok((guard, _)) => h = guard,
                Err(_) => return Vec::new(),
            }
        }
    }

    /// Messages dropped so far (another fleet or version, an unknown sender, broken numbers).
    pub fn ignored(&self) -> u64 {
        self.heard.0.lock().map_or(0, |h| h.ignored)
    }

    /// The session (for liveliness tokens and the like).
    pub fn session(&self) -> &zenoh::Session {
        &self.session
    }
}
