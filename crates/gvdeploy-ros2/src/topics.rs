//! gvdeploy's quantities as ROS 2 messages, one builder per message: what the agents publish
//! on their topics (`gvdeploy-zenoh`'s `ros2::io`) and what an MCAP recording stores, for agent
//! `N` (from 1):
//!
//! | topic | type | what |
//! |---|---|---|
//! | `agent_N/pose` | `geometry_msgs/msg/PoseStamped` | the measurement `y(k)` (x, y in metres, frame `map`) |
//! | `agent_N/true_pose` | `geometry_msgs/msg/PoseStamped` | the real position (a simulation's) |
//! | `agent_N/cmd_vel` | `geometry_msgs/msg/TwistStamped` | the command `v(k)` (`linear.x`, `linear.y`, m/s) |
//! | `agent_N/nominal` | `geometry_msgs/msg/PoseStamped` | the nominal position `x̄(k)` |
//! | `agent_N/cell` | `geometry_msgs/msg/PolygonStamped` | the guaranteed cell `V^g(k)` |
//! | `agent_N/odom` | `nav_msgs/msg/Odometry` | a quadrotor's state (recordings: every 1 ms sample) |
//! | `markers` | `visualization_msgs/msg/MarkerArray` | cell, tightened cell, tube and Chebyshev ball |

use crate::msgs::{
    ColorRgba, Header, Marker, MarkerArray, Odometry, Point, Point32, Polygon, PolygonStamped,
    Pose, PoseStamped, Quaternion, Time, Twist, TwistStamped, Vector3,
};
use gvdeploy::geometry::Vec2;

/// One of agent `N`'s topics (the table above): the one list of names that the agents' and
/// vehicles' nodes, the router's access control and the recordings use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AgentTopic {
    /// `agent_N/pose`: the measurement.
    Pose,
    /// `agent_N/true_pose`: the real position.
    TruePose,
    /// `agent_N/nominal`: the nominal position.
    Nominal,
    /// `agent_N/cmd_vel`: the command.
    CmdVel,
    /// `agent_N/cell`: the guaranteed cell.
    Cell,
    /// `agent_N/odom`: a quadrotor's state.
    Odom,
}

impl AgentTopic {
    /// The topic's last name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Pose => "pose",
            Self::TruePose => "true_pose",
            Self::Nominal => "nominal",
            Self::CmdVel => "cmd_vel",
            Self::Cell => "cell",
            Self::Odom => "odom",
        }
    }

    /// Agent `n`'s topic (from 1), relative to the namespace: `agent_N/<name>`.
    pub fn of(self, n: usize) -> String {
        format!("agent_{n}/{}", self.name())
    }
}

/// The fleet's markers, relative to the namespace.
pub const MARKERS: &str = "markers";

/// Agent `n`'s node (from 1).
pub fn agent_node(n: usize) -> String {
    format!("gvdeploy_agent_{n}")
}

/// Agent `n`'s vehicle's node (from 1).
pub fn vehicle_node(n: usize) -> String {
    format!("gvdeploy_vehicle_{n}")
}

/// The frame of every message.
pub const FRAME: &str = "map";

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
        line(0, v.cell, 1.0, 0.05),
        line(1, v.tightened, 0.6, 0.03),
        line(2, v.tube, 0.8, 0.03),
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

/// A quadrotor's state `[x y z φ θ ψ vx vy vz ωx ωy ωz]` as odometry in frame `map`: the
/// orientation from the Euler angles (yaw ψ, pitch θ, roll φ, in that order), and the twist
/// with the state's own velocities — linear in `map`, angular the body rates — so that
/// `child_frame_id` is `map` too (no covariance: 0).
pub fn odometry(stamp: Time, state: &[f64; 12]) -> Odometry {
    let mut m = Odometry {
        header: header(stamp),
        child_frame_id: FRAME.to_string(),
        ..Odometry::default()
    };
    set_odometry(&mut m, stamp, state);
    m
}

/// [`odometry`] into a message already made (its frames kept): the stamp, the pose and the
/// twist of `state` — a recording's thousand messages a second per quadrotor without a string
/// allocated for each.
pub fn set_odometry(m: &mut Odometry, stamp: Time, state: &[f64; 12]) {
    let [x, y, z, phi, theta, psi, vx, vy, vz, wx, wy, wz] = *state;
    let (sr, cr) = (phi / 2.0).sin_cos();
    let (sp, cp) = (theta / 2.0).sin_cos();
    let (sy, cy) = (psi / 2.0).sin_cos();
    m.header.stamp = stamp;
    m.pose.pose = Pose {
        position: Point { x, y, z },
        orientation: Quaternion {
            x: sr * cp * cy - cr * sp * sy,
            y: cr * sp * cy + sr * cp * sy,
            z: cr * cp * sy - sr * sp * cy,
            w: cr * cp * cy + sr * sp * sy,
        },
    };
    m.twist.twist = Twist {
        linear: Vector3 {
            x: vx,
            y: vy,
            z: vz,
        },
        angular: Vector3 {
            x: wx,
            y: wy,
            z: wz,
        },
    };
}

/// Agent `n`'s fault marker (namespace `agent_N`, id 4): the text "fault" above its real
/// position while a declared fault is active, deleted otherwise.
pub fn fault_marker(stamp: Time, v: &MarkerView<'_>, at: Vec2, active: bool) -> Marker {
    let [r, g, b] = v.color;
    Marker {
        header: header(stamp),
        ns: format!("agent_{}", v.agent),
        id: 4,
        kind: Marker::TEXT_VIEW_FACING,
        action: if active { 0 } else { 2 },
        pose: Pose {
            position: Point {
                x: at.x,
                y: at.y,
                z: 0.3,
            },
            ..Pose::default()
        },
        scale: Vector3 {
            z: 0.25,
            ..Vector3::default()
        },
        color: ColorRgba { r, g, b, a: 1.0 },
        text: "fault".into(),
        ..Marker::default()
    }
}
