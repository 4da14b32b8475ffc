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

use super::msgs::{
    ColorRgba, Header, Marker, MarkerArray, Point, Point32, Polygon, PolygonStamped, Pose,
    PoseStamped, Time, Twist, TwistStamped, Vector3,
};
use super::names::Qos;
use super::{RosError, RosNode, RosPublisher, RosSubscriber};
use gvdeploy::geometry::Vec2;

/// The frame of every message.
pub const FRAME: &str = "map";

/// Where an agent or vehicle sits in the ROS graph.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RosPlace {
    /// The ROS domain id.
    pub domain: u32,
    /// The namespace (`/gvdeploy`).
    pub namespace: String,
}

/// Agent `n`'s node (from 1).
pub fn agent_node(n: usize) -> String {
    format!("gvdeploy_agent_{n}")
}

/// Agent `n`'s vehicle's node (from 1).
pub fn vehicle_node(n: usize) -> String {
    format!("gvdeploy_vehicle_{n}")
}

/// The stamp of step `k` in lockstep: `k Ts` from time zero, in whole nanoseconds.
pub fn step_stamp(k: u64, ts: f64) -> Time {
    Time::from_ns((k as f64 * ts * 1e9).round() as u64)
}

fn header(stamp: Time) -> Header {
    Header {
        stamp,
        frame_id: FRAME.to_string(),
    }
}

/// A planar position as a pose (`z` the altitude; orientation none).
pub fn pose(stamp: Time, p: Vec2, z: f64) -> PoseStamped {
    PoseStamped {
        header: header(stamp),
        pose: Pose {
            position: Point { x: p.x, y: p.y, z },
            ..Pose::default()
        },
    }
}

/// A pose's planar position.
pub fn planar(m: &PoseStamped) -> Vec2 {
    Vec2::new(m.pose.position.x, m.pose.position.y)
}

/// A planar velocity command.
pub fn twist(stamp: Time, v: Vec2) -> TwistStamped {
    TwistStamped {
        header: header(stamp),
        twist: Twist {
            linear: Vector3 {
                x: v.x,
                y: v.y,
                z: 0.0,
            },
            ..Twist::default()
        },
    }
}

/// A command's planar velocity.
pub fn planar_velocity(m: &TwistStamped) -> Vec2 {
    Vec2::new(m.twist.linear.x, m.twist.linear.y)
}

fn point32(p: Vec2) -> Point32 {
    Point32 {
        x: p.x as f32,
        y: p.y as f32,
        z: 0.0,
    }
}

/// A polygon's vertices as a `PolygonStamped`.
pub fn polygon(stamp: Time, vertices: &[Vec2]) -> PolygonStamped {
    PolygonStamped {
        header: header(stamp),
        polygon: Polygon {
            points: vertices.iter().copied().map(point32).collect(),
        },
    }
}

/// What agent `n`'s markers show at one step.
#[derive(Debug, Clone, Copy)]
pub struct MarkerView<'a> {
    /// The agent, from 1.
    pub agent: usize,
    /// The guaranteed cell.
    pub cell: &'a [Vec2],
    /// The tightened cell the nominal must stay in.
    pub tightened: &'a [Vec2],
    /// The tube around the nominal.
    pub tube: &'a [Vec2],
    /// The Chebyshev centre and radius.
    pub chebyshev: Option<(Vec2, f64)>,
    /// The agent's colour.
    pub color: [f32; 3],
}

/// The markers of one agent: a closed line per polygon and a flat disc for the Chebyshev ball,
/// in namespace `agent_N`, ids 0 to 3 (replaced at each step).
pub fn markers(stamp: Time, v: &MarkerView<'_>) -> MarkerArray {
    let [r, g, b] = v.color;
    let line = |id: i32, vertices: &[Vec2], alpha: f32, width: f64| {
        let mut points: Vec<Point> = (vertices.iter())
            .map(|p| Point {
                x: p.x,
                y: p.y,
                z: 0.0,
            })
            .collect();
        if let Some(&first) = points.first() {
            points.push(first);
        }
        Marker {
            header: header(stamp),
            ns: format!("agent_{}", v.agent),
            id,
            kind: Marker::LINE_STRIP,
            scale: Vector3 {
                x: width,
                ..Vector3::default()
            },
            color: ColorRgba { r, g, b, a: alpha },
            points,
            ..Marker::default()
        }
    };
    let mut list = vec![
        line(0, v.cell, 1.0, 0.03),
        line(1, v.tightened, 0.6, 0.015),
        line(2, v.tube, 0.8, 0.01),
    ];
    let (centre, radius, action) = match v.chebyshev {
        Some((c, r)) => (c, r, 0),
        None => (Vec2::zeros(), 0.0, 2),
    };
    list.push(Marker {
        header: header(stamp),
        ns: format!("agent_{}", v.agent),
        id: 3,
        kind: Marker::CYLINDER,
        action,
        pose: Pose {
            position: Point {
                x: centre.x,
                y: centre.y,
                z: 0.0,
            },
            ..Pose::default()
        },
        scale: Vector3 {
            x: 2.0 * radius,
            y: 2.0 * radius,
            z: 0.01,
        },
        color: ColorRgba { r, g, b, a: 0.25 },
        ..Marker::default()
    });
    MarkerArray { markers: list }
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
            pose: node.subscriber(&format!("agent_{n}/pose"), q)?,
            true_pose: node.subscriber(&format!("agent_{n}/true_pose"), q)?,
            cmd_vel: node.publisher(&format!("agent_{n}/cmd_vel"), q)?,
            nominal: node.publisher(&format!("agent_{n}/nominal"), q)?,
            cell: node.publisher(&format!("agent_{n}/cell"), q)?,
            markers: node.publisher("markers", q)?,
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
            cmd_vel: node.subscriber(&format!("agent_{n}/cmd_vel"), q)?,
            pose: node.publisher(&format!("agent_{n}/pose"), q)?,
            true_pose: node.publisher(&format!("agent_{n}/true_pose"), q)?,
            node,
        })
    }
}
