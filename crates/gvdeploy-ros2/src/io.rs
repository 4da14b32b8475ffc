//! What an agent and its vehicle say to each other over ROS 2 (docs/protocol.md, "ROS 2"), in
//! the namespace `/gvdeploy` by default, for agent `N` (from 1):
//!
//! | topic | type | from | what |
//! |---|---|---|---|
//! | `agent_N/pose` | `geometry_msgs/msg/PoseStamped` | vehicle | the measurement `y(k)` (x, y in metres, frame `map`) |
//! | `agent_N/true_pose` | `geometry_msgs/msg/PoseStamped` | vehicle (simulated) | the real position, for the record |
//! | `agent_N/cmd_vel` | `geometry_msgs/msg/TwistStamped` | agent | the command `v(k)` (`linear.x`, `linear.y`, m/s) |
//! | `agent_N/nominal` | `geometry_msgs/msg/PoseStamped` | agent | the nominal position `x̄(k)` |
//! | `agent_N/cell` | `geometry_msgs/msg/PolygonStamped` | agent | the guaranteed cell `V^g(k)` |
//! | `markers` | `visualization_msgs/msg/MarkerArray` | agents | cell, tightened cell, tube and Chebyshev ball, for rviz2 |
//!
//! In lockstep every message of step `k` is stamped `k Ts` (from time zero), so each side
//! knows which step a message belongs to; in real time the pose is stamped when it was
//! measured and the command with its step's wall-clock time.

use crate::msgs::{MarkerArray, PolygonStamped, PoseStamped, TwistStamped};
use crate::names::Qos;
use crate::node::{RosError, RosNode, RosPublisher, RosSubscriber};
pub use crate::topics::*;

/// Where an agent or vehicle sits in the ROS graph.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RosPlace {
    /// The ROS domain id.
    pub domain: u32,
    /// The namespace (`/gvdeploy`).
    pub namespace: String,
}

/// An agent's end: its vehicle's poses in, its command and what it planned out.
pub struct AgentEnd {
    /// The node `gvdeploy_agent_N`.
    pub node: RosNode,
    /// `agent_N/pose`.
    pub pose: RosSubscriber<PoseStamped>,
    /// `agent_N/true_pose`.
    pub true_pose: RosSubscriber<PoseStamped>,
    /// `agent_N/cmd_vel`.
    pub cmd_vel: RosPublisher<TwistStamped>,
    /// `agent_N/nominal`.
    pub nominal: RosPublisher<PoseStamped>,
    /// `agent_N/cell`.
    pub cell: RosPublisher<PolygonStamped>,
    /// `markers`.
    pub markers: RosPublisher<MarkerArray>,
}

impl AgentEnd {
    /// Agent `n`'s node (from 1) and its topics, on `session`.
    pub fn open(session: &zenoh::Session, place: &RosPlace, n: usize) -> Result<Self, RosError> {
        let node = RosNode::new(session, place.domain, &place.namespace, &agent_node(n))?;
        let q = Qos::DEFAULT;
        Ok(Self {
            pose: node.subscriber(&AgentTopic::Pose.of(n), q)?,
            true_pose: node.subscriber(&AgentTopic::TruePose.of(n), q)?,
            cmd_vel: node.publisher(&AgentTopic::CmdVel.of(n), q)?,
            nominal: node.publisher(&AgentTopic::Nominal.of(n), q)?,
            cell: node.publisher(&AgentTopic::Cell.of(n), q)?,
            markers: node.publisher(MARKERS, q)?,
            node,
        })
    }
}

/// A vehicle's end: its agent's commands in, its poses out.
pub struct VehicleEnd {
    /// The node `gvdeploy_vehicle_N`.
    pub node: RosNode,
    /// `agent_N/cmd_vel`.
    pub cmd_vel: RosSubscriber<TwistStamped>,
    /// `agent_N/pose`.
    pub pose: RosPublisher<PoseStamped>,
    /// `agent_N/true_pose`.
    pub true_pose: RosPublisher<PoseStamped>,
}

impl VehicleEnd {
    /// Vehicle `n`'s node (from 1) and its topics, on `session`.
    pub fn open(session: &zenoh::Session, place: &RosPlace, n: usize) -> Result<Self, RosError> {
        let node = RosNode::new(session, place.domain, &place.namespace, &vehicle_node(n))?;
        let q = Qos::DEFAULT;
        Ok(Self {
            cmd_vel: node.subscriber(&AgentTopic::CmdVel.of(n), q)?,
            pose: node.publisher(&AgentTopic::Pose.of(n), q)?,
            true_pose: node.publisher(&AgentTopic::TruePose.of(n), q)?,
            node,
        })
    }
}
