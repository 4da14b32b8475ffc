//! A ROS 2 node on a Zenoh session, as rmw_zenoh makes one: its liveliness token, and
//! publishers and subscriptions with theirs, whose samples are CDR with an attachment.

use crate::msgs::RosMessage;
use crate::names::{
    attachment, data_key, dds_type_name, fully_qualified, gid, parse_attachment, EntityKind,
    NodeName, Qos, TopicEntity,
};
use crate::type_hash::rihs01;
use crate::{decode, encode};
use std::marker::PhantomData;
use std::sync::atomic::{AtomicI64, AtomicU32, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant, SystemTime};
use zenoh::Wait;

/// Why a ROS 2 entity could not be made, or a message not be sent.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RosError {
    /// Zenoh refused a declaration or a put.
    #[error("zenoh: {0}")]
    Zenoh(zenoh::Error),
    /// A message could not be written as CDR.
    #[error(transparent)]
    Cdr(#[from] crate::CdrError),
    /// A message type without a definition here.
    #[error(transparent)]
    Type(#[from] crate::type_hash::UnknownType),
}

fn zenoh_err(e: impl Into<zenoh::Error>) -> RosError {
    RosError::Zenoh(e.into())
}

fn unix_ns() -> i64 {
    SystemTime::now()
        .duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as i64)
}

/// A node: its name in the graph and its liveliness token, for as long as it lives.
pub struct RosNode {
    session: zenoh::Session,
    name: NodeName,
    next_id: AtomicU32,
    _token: zenoh::liveliness::LivelinessToken,
}

impl RosNode {
    /// Declares node `name` in `namespace` (`/gvdeploy`) of ROS domain `domain` on `session`.
    pub fn new(
        session: &zenoh::Session,
        domain: u32,
        namespace: &str,
        name: &str,
    ) -> Result<Self, RosError> {
        let name = NodeName {
            domain,
            zid: session.zid().to_string(),
            node_id: 0,
            namespace: namespace.to_string(),
            name: name.to_string(),
        };
        let token = (session.liveliness())
            .declare_token(name.node_token())
            .wait()
            .map_err(zenoh_err)?;
        Ok(Self {
            session: session.clone(),
            name,
            next_id: AtomicU32::new(1),
            _token: token,
        })
    }

    /// The node's name in the graph.
    pub fn name(&self) -> &NodeName {
        &self.name
    }

    fn entity<M: RosMessage>(
        &self,
        kind: EntityKind,
        topic: &str,
        qos: Qos,
    ) -> Result<(String, String, zenoh::liveliness::LivelinessToken), RosError> {
        let fq = fully_qualified(&self.name.namespace, topic);
        let (dds, hash) = (dds_type_name(M::NAME), rihs01(M::NAME)?);
        let id = self.next_id.fetch_add(1, Ordering::Relaxed);
        let e = TopicEntity {
            kind,
            id,
            topic: &fq,
            dds_type: &dds,
            hash: &hash,
            qos,
        };
        let token_key = self.name.entity_token(&e);
        let token = (self.session.liveliness())
            .declare_token(token_key.clone())
            .wait()
            .map_err(zenoh_err)?;
        Ok((
            data_key(self.name.domain, &fq, &dds, &hash),
            token_key,
            token,
        ))
    }

    /// A publisher of `M` on `topic` (relative to the node's namespace unless absolute).
    pub fn publisher<M: RosMessage>(
        &self,
        topic: &str,
        qos: Qos,
    ) -> Result<RosPublisher<M>, RosError> {
        let (key, token_key, token) = self.entity::<M>(EntityKind::Publisher, topic, qos)?;
        let publisher = (self.session.declare_publisher(key))
            .wait()
            .map_err(zenoh_err)?;
        Ok(RosPublisher {
            publisher,
            gid: gid(&token_key),
            sequence: AtomicI64::new(1),
            _token: token,
            _type: PhantomData,
        })
    }

    /// A subscription of `M` on `topic`: keeps the last `qos.depth` messages that decode.
    pub fn subscriber<M: RosMessage + Send + 'static>(
        &self,
        topic: &str,
        qos: Qos,
    ) -> Result<RosSubscriber<M>, RosError> {
        let (key, _, token) = self.entity::<M>(EntityKind::Subscription, topic, qos)?;
        let inbox = Arc::new((Mutex::new(Inbox::default()), Condvar::new()));
        let sink = inbox.clone();
        let depth = qos.depth.max(1) as usize;
        let subscriber = (self.session.declare_subscriber(key))
            .callback(move |sample| {
                let attached = sample.attachment().map(|a| a.to_bytes());
                let decoded = decode::<M>(&sample.payload().to_bytes());
                let (lock, ready) = &*sink;
                let Ok(mut inbox) = lock.lock() else { return };
                // rmw_zenoh drops a sample without its attachment; so does this node
                match (decoded, attached.as_deref().and_then(parse_attachment)) {
                    (Some(m), Some(_)) => {
                        inbox.messages.push((m, Instant::now()));
                        if inbox.messages.len() > depth {
                            inbox.messages.remove(0);
                        }
                        inbox.received += 1;
                    }
                    _ => inbox.malformed += 1,
                }
                ready.notify_all();
            })
            .wait()
            .map_err(zenoh_err)?;
        Ok(RosSubscriber {
            inbox,
            _subscriber: subscriber,
            _token: token,
        })
    }
}

/// A publisher of `M`.
pub struct RosPublisher<M> {
    publisher: zenoh::pubsub::Publisher<'static>,
    gid: [u8; 16],
    sequence: AtomicI64,
    _token: zenoh::liveliness::LivelinessToken,
    _type: PhantomData<fn(M)>,
}

impl<M: RosMessage> RosPublisher<M> {
    /// Sends `m`, CDR, with its attachment.
    pub fn publish(&self, m: &M) -> Result<(), RosError> {
        let seq = self.sequence.fetch_add(1, Ordering::Relaxed);
        let a = attachment(seq, unix_ns(), &self.gid);
        (self.publisher.put(encode(m)?))
            .attachment(a.to_vec())
            .wait()
            .map_err(zenoh_err)
    }

    /// Whether some subscription matches the topic now (`false` also when the router cannot
    /// say).
    pub fn matched(&self) -> bool {
        (self.publisher.matching_status().wait()).is_ok_and(|s| s.matching())
    }

    /// The publisher's GID.
    pub fn gid(&self) -> [u8; 16] {
        self.gid
    }
}

struct Inbox<M> {
    messages: Vec<(M, Instant)>,
    received: u64,
    malformed: u64,
}

impl<M> Default for Inbox<M> {
    fn default() -> Self {
        Self {
            messages: Vec::new(),
            received: 0,
            malformed: 0,
        }
    }
}

/// A subscription of `M`: the last messages received, each with when it arrived.
pub struct RosSubscriber<M> {
    inbox: Arc<(Mutex<Inbox<M>>, Condvar)>,
    _subscriber: zenoh::pubsub::Subscriber<()>,
    _token: zenoh::liveliness::LivelinessToken,
}

impl<M: Clone> RosSubscriber<M> {
    /// The newest message kept that `wanted` accepts, waiting up to `wait` for one; with the
    /// time it arrived.
    pub fn wait_for(&self, wanted: impl Fn(&M) -> bool, wait: Duration) -> Option<(M, Instant)> {
        let (lock, ready) = &*self.inbox;
        let until = Instant::now() + wait;
        let mut inbox = lock.lock().ok()?;
        loop {
            if let Some(found) = inbox.messages.iter().rev().find(|(m, _)| wanted(m)) {
                return Some(found.clone());
            }
            let now = Instant::now();
            if now >= until {
                return None;
            }
            inbox = ready.wait_timeout(inbox, until - now).ok()?.0;
        }
    }

    /// The newest message received, with the time it arrived.
    pub fn latest(&self) -> Option<(M, Instant)> {
        self.wait_for(|_| true, Duration::ZERO)
    }

    /// Messages received, and samples dropped as not `M` or without an attachment.
    pub fn counts(&self) -> (u64, u64) {
        self.inbox
            .0
            .lock()
            .map_or((0, 0), |i| (i.received, i.malformed))
    }
}
