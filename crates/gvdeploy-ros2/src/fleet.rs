//! The fleet's topic map: the channels of a run's ROS 2 messages (per agent `agent_N/pose`
//! (measured), `agent_N/true_pose`, `agent_N/nominal`, `agent_N/cmd_vel`, `agent_N/cell` at
//! every control step, `agent_N/odom` at every 1 ms sample of a quadrotor, and `markers`: cells,
//! tightened cells, tubes, Chebyshev balls and faults, one colour per agent), each message
//! encoded once and written to every [`Sink`] of the run — an MCAP file (`gvdeploy-mcap`), the
//! Foxglove live view (`gvdeploy-foxglove`), both at once ([`Tee`]) — from `steps.jsonl`'s
//! lines ([`StepsLine`]) and the quadrotors' samples, so that a run and its replay write the
//! same messages.

use crate::msgs::{MarkerArray, Time};
use crate::topics::{self, AgentTopic, MarkerView, MARKERS};
use crate::{encode, RosMessage};
use gvdeploy::geometry::{ConvexPolygon, Vec2};
use gvdeploy_scenario::steps::{StepsAgent, StepsLine};

/// Why the fleet's messages could not be written to a sink.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RecordError {
    /// The sink's writer failed (an MCAP file's, mostly).
    #[error("{0}")]
    Writer(Box<dyn std::error::Error + Send + Sync>),
    /// A message could not be written.
    #[error(transparent)]
    Cdr(#[from] crate::CdrError),
    /// A message type without a definition.
    #[error(transparent)]
    Type(#[from] crate::type_hash::UnknownType),
    /// A sink has no room for another channel (its ids are 16-bit).
    #[error("more than 65,536 channels")]
    TooManyChannels,
    /// A live sink refused a channel.
    #[error("channel {topic}: {error}")]
    Channel {
        /// The channel's topic.
        topic: String,
        /// Why.
        error: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A message for a channel the sink never made.
    #[error("no channel {0}")]
    NoChannel(u16),
    /// A line names an agent the recording was not set up for.
    #[error("agent {0} is not in the recording's fleet of {1}")]
    UnknownAgent(usize, usize),
}

/// What the recording needs to know of the fleet beside the lines.
#[derive(Debug, Clone)]
pub struct Fleet {
    /// The namespace of the topics (`/gvdeploy`).
    pub namespace: String,
    /// Each agent's tube `S̃ ⊕ S` about its nominal (fleet order).
    pub tubes: Vec<ConvexPolygon>,
    /// Each agent's colour (the figures' palette), RGB in 0..=1.
    pub colors: Vec<[f32; 3]>,
    /// The declared faults: agent (0-based) and start (s).
    pub faults: Vec<(usize, f64)>,
    /// Whether `agent_N/odom` channels are made (a fleet of quadrotors whose samples are kept).
    pub odometry: bool,
}

impl Fleet {
    /// A scenario's fleet with its agents' tubes (fleet order; a plan's `designs()`), the
    /// figures' colours, in `/gvdeploy`, without odometry.
    pub fn of(sc: &gvdeploy::sim::Scenario, tubes: Vec<ConvexPolygon>) -> Self {
        let n = sc.agents.len();
        Self {
            namespace: "/gvdeploy".into(),
            tubes,
            colors: (0..n).map(gvdeploy_scenario::palette::unit_rgb).collect(),
            faults: sc.faults.iter().map(|f| (f.agent, f.start)).collect(),
            odometry: false,
        }
    }
}

/// Where a fleet's messages go: an MCAP file (`gvdeploy_mcap::McapSink`), a live server. Channels are
/// declared first, each with its topic and schema (`ros2msg`, its text), then messages on them.
pub trait Sink {
    /// Declares the channel `topic` of messages of type `schema` (`package/msg/Name`), whose
    /// `ros2msg` definition is `text`; returns its id.
    fn channel(&mut self, topic: &str, schema: &str, text: &str) -> Result<u16, RecordError>;
    /// One message on `channel` at log time `t` (ns): its CDR.
    fn write(&mut self, channel: u16, t: u64, data: &[u8]) -> Result<(), RecordError>;
}

/// One agent's channel ids.
#[derive(Debug, Clone, Copy)]
struct Channels {
    pose: u16,
    true_pose: u16,
    nominal: u16,
    cmd_vel: u16,
    cell: u16,
    odom: Option<u16>,
}

/// A fleet's messages, step by step, into a [`Sink`].
pub struct FleetMessages<S: Sink> {
    sink: S,
    fleet: Fleet,
    agents: Vec<Channels>,
    markers: u16,
    /// The buffer odometry is written in (one message a millisecond per quadrotor).
    buffer: Vec<u8>,
    /// The odometry message each sample is written into (its frames made once).
    odom: crate::msgs::Odometry,
}

/// Simulated time `t` (s) as nanoseconds, the log time of a message.
fn nanos(t: f64) -> u64 {
    (t.max(0.0) * 1e9).round() as u64
}

/// Two sinks fed as one, either of them optional (a run's MCAP file and its live view): each
/// channel declared on both, each message — encoded once — written to both (the Foxglove SDK's
/// one context, many sinks).
pub struct Tee<A, B> {
    /// The first sink.
    pub first: Option<A>,
    /// The second sink.
    pub second: Option<B>,
    /// Each channel's id on each sink.
    ids: Vec<(u16, u16)>,
}

impl<A: Sink, B: Sink> Tee<A, B> {
    /// Both sinks, before any channel is declared.
    pub fn new(first: Option<A>, second: Option<B>) -> Self {
        Self {
            first,
            second,
            ids: Vec::new(),
        }
    }
}

impl<A: Sink, B: Sink> Sink for Tee<A, B> {
    fn channel(&mut self, topic: &str, schema: &str, text: &str) -> Result<u16, RecordError> {
        let id = u16::try_from(self.ids.len()).map_err(|_| RecordError::TooManyChannels)?;
        let on = |s: Option<&mut dyn Sink>| s.map_or(Ok(0), |s| s.channel(topic, schema, text));
        let a = on(self.first.as_mut().map(|s| s as &mut dyn Sink))?;
        let b = on(self.second.as_mut().map(|s| s as &mut dyn Sink))?;
        self.ids.push((a, b));
        Ok(id)
    }

    fn write(&mut self, channel: u16, t: u64, data: &[u8]) -> Result<(), RecordError> {
        let &(a, b) =
            (self.ids.get(usize::from(channel))).ok_or(RecordError::NoChannel(channel))?;
        if let Some(s) = self.first.as_mut() {
            s.write(a, t, data)?;
        }
        if let Some(s) = self.second.as_mut() {
            s.write(b, t, data)?;
        }
        Ok(())
    }
}

impl<S: Sink> FleetMessages<S> {
    /// Declares every channel of `fleet` on `sink`.
    pub fn with_sink(mut sink: S, fleet: Fleet) -> Result<Self, RecordError> {
        use crate::msgs::{Odometry, PolygonStamped, PoseStamped, TwistStamped};
        let ns = fleet.namespace.trim_end_matches('/').to_string();
        let mut ch = |topic: String, schema: &str| -> Result<u16, RecordError> {
            let text = crate::msgdef::ros2msg(schema)?;
            sink.channel(&topic, schema, &text)
        };
        let mut agents = Vec::with_capacity(fleet.tubes.len());
        for n in 1..=fleet.tubes.len() {
            let t = |topic: AgentTopic| format!("{ns}/{}", topic.of(n));
            agents.push(Channels {
                pose: ch(t(AgentTopic::Pose), PoseStamped::NAME)?,
                true_pose: ch(t(AgentTopic::TruePose), PoseStamped::NAME)?,
                nominal: ch(t(AgentTopic::Nominal), PoseStamped::NAME)?,
                cmd_vel: ch(t(AgentTopic::CmdVel), TwistStamped::NAME)?,
                cell: ch(t(AgentTopic::Cell), PolygonStamped::NAME)?,
                odom: if fleet.odometry {
                    Some(ch(t(AgentTopic::Odom), Odometry::NAME)?)
                } else {
                    None
                },
            });
        }
        let markers = ch(format!("{ns}/{MARKERS}"), MarkerArray::NAME)?;
        Ok(Self {
            sink,
            fleet,
            agents,
            markers,
            buffer: Vec::with_capacity(1024),
            odom: topics::odometry(Time::default(), &[0.0; 12]),
        })
    }

    /// The sink, once the fleet's messages are written (to finish it).
    pub fn into_sink(self) -> S {
        self.sink
    }

    fn put<M: RosMessage>(&mut self, channel: u16, t: u64, m: &M) -> Result<(), RecordError> {
        let data = encode(m)?;
        self.sink.write(channel, t, &data)
    }

    /// One control step: every recorded agent's topics, then the fleet's markers.
    pub fn step(&mut self, line: &StepsLine) -> Result<(), RecordError> {
        let t = nanos(line.t);
        let stamp = Time::from_ns(t);
        let mut markers = MarkerArray::default();
        for a in &line.agents {
            let n = self.agents.len();
            let i = a.id.checked_sub(1).filter(|&i| i < n);
            let i = i.ok_or(RecordError::UnknownAgent(a.id, n))?;
            let ch = self.agents[i];
            self.put(ch.pose, t, &topics::pose(stamp, a.measured.0, 0.0))?;
            self.put(ch.true_pose, t, &topics::pose(stamp, a.real.0, 0.0))?;
            self.put(ch.nominal, t, &topics::pose(stamp, a.nominal.0, 0.0))?;
            self.put(ch.cmd_vel, t, &topics::twist(stamp, a.command.0))?;
            let cell: Vec<Vec2> = a.cell.iter().map(|p| p.0).collect();
            self.put(ch.cell, t, &topics::polygon(stamp, &cell))?;
            markers
                .markers
                .extend(self.agent_markers(stamp, i, a, &cell, line.t));
        }
        self.put(self.markers, t, &markers)
    }

    fn agent_markers(
        &self,
        stamp: Time,
        i: usize,
        a: &StepsAgent,
        cell: &[Vec2],
        t: f64,
    ) -> Vec<crate::msgs::Marker> {
        let polygon = ConvexPolygon::from_points(cell).unwrap_or_else(|_| ConvexPolygon::empty());
        let tube = &self.fleet.tubes[i];
        let tightened = if polygon.is_empty() {
            ConvexPolygon::empty()
        } else {
            polygon.pontryagin_difference(tube)
        };
        let around: Vec<Vec2> = tube.vertices().iter().map(|v| v + a.nominal.0).collect();
        let color = self.fleet.colors.get(i).copied().unwrap_or([0.5; 3]);
        let view = MarkerView {
            agent: i + 1,
            cell,
            tightened: tightened.vertices(),
            tube: &around,
            chebyshev: a.chebyshev.map(|c| (c.0, a.chebyshev_radius)),
            color,
        };
        let mut list = topics::markers(stamp, &view).markers;
        let faulty = (self.fleet.faults.iter()).any(|&(j, start)| j == i && t >= start - 1e-9);
        list.push(topics::fault_marker(stamp, &view, a.real.0, faulty));
        list
    }

    /// A quadrotor's samples as odometry: agent `i` (0-based), each at its own time.
    pub fn samples(
        &mut self,
        i: usize,
        samples: &[gvdeploy::plant::QuadrotorSample],
    ) -> Result<(), RecordError> {
        for s in samples {
            self.odometry(i, s.t, &s.state.into())?;
        }
        Ok(())
    }

    /// A quadrotor's sample: agent `i` (0-based) at simulated time `t`, its 12 states.
    pub fn odometry(&mut self, i: usize, t: f64, state: &[f64; 12]) -> Result<(), RecordError> {
        let n = self.agents.len();
        let Some(ch) = self.agents.get(i).and_then(|c| c.odom) else {
            return if i < n {
                Ok(())
            } else {
                Err(RecordError::UnknownAgent(i + 1, n))
            };
        };
        let ns = nanos(t);
        topics::set_odometry(&mut self.odom, Time::from_ns(ns), state);
        crate::encode_odometry(&self.odom, &mut self.buffer);
        self.sink.write(ch, ns, &self.buffer)
    }
}
