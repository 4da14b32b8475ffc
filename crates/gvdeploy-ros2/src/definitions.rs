//! The definitions of the messages in [`msgs`](super::msgs) and of every type they use, field
//! by field as their `.msg` files declare them (ROS 2 Jazzy): what the REP-2011 type hashes
//! ([`type_hash`](super::type_hash)) are computed from.

/// A field's type, as far as the messages here need.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FieldType {
    /// `bool`.
    Bool,
    /// `int32`.
    Int32,
    /// `uint8`.
    Uint8,
    /// `uint16`.
    Uint16,
    /// `uint32`.
    Uint32,
    /// `uint64`.
    Uint64,
    /// `float32`.
    Float32,
    /// `float64`.
    Float64,
    /// `string` (unbounded).
    String,
    /// `uint8[]` (unbounded).
    Uint8Seq,
    /// `float64[N]` (a fixed-size array).
    Float64Array(usize),
    /// `float32[N]` (a fixed-size array).
    Float32Array(usize),
    /// Another message.
    Nested(&'static str),
    /// An unbounded sequence of another message.
    Sequence(&'static str),
}

/// One field of a message's definition.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Field {
    /// Its name.
    pub name: &'static str,
    /// Its type.
    pub ty: FieldType,
}

/// The fields of the message type `name` (`package/msg/Name`), as its `.msg` file declares
/// them (ROS 2 Jazzy), for every type the messages above use; `None` for any other.
pub fn fields(name: &str) -> Option<&'static [Field]> {
    use FieldType::{
        Bool, Float32, Float64, Float64Array, Int32, Nested, Sequence, String, Uint8Seq,
    };
    static TIME: [Field; 2] = [
        Field {
            name: "sec",
            ty: FieldType::Int32,
        },
        Field {
            name: "nanosec",
            ty: FieldType::Uint32,
        },
    ];
    Some(match name {
        "builtin_interfaces/msg/Time" | "builtin_interfaces/msg/Duration" => &TIME,
        "std_msgs/msg/Header" => &[
            Field {
                name: "stamp",
                ty: Nested("builtin_interfaces/msg/Time"),
            },
            Field {
                name: "frame_id",
                ty: String,
            },
        ],
        "geometry_msgs/msg/Point" | "geometry_msgs/msg/Vector3" => &[
            Field {
                name: "x",
                ty: Float64,
            },
            Field {
                name: "y",
                ty: Float64,
            },
            Field {
                name: "z",
                ty: Float64,
            },
        ],
        "geometry_msgs/msg/Point32" => &[
            Field {
                name: "x",
                ty: Float32,
            },
            Field {
                name: "y",
                ty: Float32,
            },
            Field {
                name: "z",
                ty: Float32,
            },
        ],
        "geometry_msgs/msg/Quaternion" => &[
            Field {
                name: "x",
                ty: Float64,
            },
            Field {
                name: "y",
                ty: Float64,
            },
            Field {
                name: "z",
                ty: Float64,
            },
            Field {
                name: "w",
                ty: Float64,
            },
        ],
        "geometry_msgs/msg/Pose" => &[
            Field {
                name: "position",
                ty: Nested("geometry_msgs/msg/Point"),
            },
            Field {
                name: "orientation",
                ty: Nested("geometry_msgs/msg/Quaternion"),
            },
        ],
        "geometry_msgs/msg/PoseStamped" => &[
            Field {
                name: "header",
                ty: Nested("std_msgs/msg/Header"),
            },
            Field {
                name: "pose",
                ty: Nested("geometry_msgs/msg/Pose"),
            },
        ],
        "geometry_msgs/msg/Twist" => &[
            Field {
                name: "linear",
                ty: Nested("geometry_msgs/msg/Vector3"),
            },
            Field {
                name: "angular",
                ty: Nested("geometry_msgs/msg/Vector3"),
            },
        ],
        "geometry_msgs/msg/TwistStamped" => &[
            Field {
                name: "header",
                ty: Nested("std_msgs/msg/Header"),
            },
            Field {
                name: "twist",
                ty: Nested("geometry_msgs/msg/Twist"),
            },
        ],
        "geometry_msgs/msg/PoseWithCovariance" => &[
            Field {
                name: "pose",
                ty: Nested("geometry_msgs/msg/Pose"),
            },
            Field {
                name: "covariance",
                ty: Float64Array(36),
            },
        ],
        "geometry_msgs/msg/TwistWithCovariance" => &[
            Field {
                name: "twist",
                ty: Nested("geometry_msgs/msg/Twist"),
            },
            Field {
                name: "covariance",
                ty: Float64Array(36),
            },
        ],
        "nav_msgs/msg/Odometry" => &[
            Field {
                name: "header",
                ty: Nested("std_msgs/msg/Header"),
            },
            Field {
                name: "child_frame_id",
                ty: String,
            },
            Field {
                name: "pose",
                ty: Nested("geometry_msgs/msg/PoseWithCovariance"),
            },
            Field {
                name: "twist",
                ty: Nested("geometry_msgs/msg/TwistWithCovariance"),
            },
        ],
        "geometry_msgs/msg/Polygon" => &[Field {
            name: "points",
            ty: Sequence("geometry_msgs/msg/Point32"),
        }],
        "geometry_msgs/msg/PolygonStamped" => &[
            Field {
                name: "header",
                ty: Nested("std_msgs/msg/Header"),
            },
            Field {
                name: "polygon",
                ty: Nested("geometry_msgs/msg/Polygon"),
            },
        ],
        "std_msgs/msg/ColorRGBA" => &[
            Field {
                name: "r",
                ty: Float32,
            },
            Field {
                name: "g",
                ty: Float32,
            },
            Field {
                name: "b",
                ty: Float32,
            },
            Field {
                name: "a",
                ty: Float32,
            },
        ],
        "sensor_msgs/msg/CompressedImage" => &[
            Field {
                name: "header",
                ty: Nested("std_msgs/msg/Header"),
            },
            Field {
                name: "format",
                ty: String,
            },
            Field {
                name: "data",
                ty: Uint8Seq,
            },
        ],
        "visualization_msgs/msg/UVCoordinate" => &[
            Field {
                name: "u",
                ty: Float32,
            },
            Field {
                name: "v",
                ty: Float32,
            },
        ],
        "visualization_msgs/msg/MeshFile" => &[
            Field {
                name: "filename",
                ty: String,
            },
            Field {
                name: "data",
                ty: Uint8Seq,
            },
        ],
        "visualization_msgs/msg/Marker" => &[
            Field {
                name: "header",
                ty: Nested("std_msgs/msg/Header"),
            },
            Field {
                name: "ns",
                ty: String,
            },
            Field {
                name: "id",
                ty: Int32,
            },
            Field {
                name: "type",
                ty: Int32,
            },
            Field {
                name: "action",
                ty: Int32,
            },
            Field {
                name: "pose",
                ty: Nested("geometry_msgs/msg/Pose"),
            },
            Field {
                name: "scale",
                ty: Nested("geometry_msgs/msg/Vector3"),
            },
            Field {
                name: "color",
                ty: Nested("std_msgs/msg/ColorRGBA"),
            },
            Field {
                name: "lifetime",
                ty: Nested("builtin_interfaces/msg/Duration"),
            },
            Field {
                name: "frame_locked",
                ty: Bool,
            },
            Field {
                name: "points",
                ty: Sequence("geometry_msgs/msg/Point"),
            },
            Field {
                name: "colors",
                ty: Sequence("std_msgs/msg/ColorRGBA"),
            },
            Field {
                name: "texture_resource",
                ty: String,
            },
            Field {
                name: "texture",
                ty: Nested("sensor_msgs/msg/CompressedImage"),
            },
            Field {
                name: "uv_coordinates",
                ty: Sequence("visualization_msgs/msg/UVCoordinate"),
            },
            Field {
                name: "text",
                ty: String,
            },
            Field {
                name: "mesh_resource",
                ty: String,
            },
            Field {
                name: "mesh_file",
                ty: Nested("visualization_msgs/msg/MeshFile"),
            },
            Field {
                name: "mesh_use_embedded_materials",
                ty: Bool,
            },
        ],
        "visualization_msgs/msg/MarkerArray" => &[Field {
            name: "markers",
            ty: Sequence("visualization_msgs/msg/Marker"),
        }],
        _ => return None,
    })
}
