//! The `ros2msg` schema text of a message type, as rosbag2 stores it in an MCAP file's schema
//! record (and as Foxglove and `mcap-ros2-support` parse it): the type's own definition, then
//! each type it uses, directly or not, in the order first met, each after a line of 80 `=` and
//! `MSG: package/Name`. Written from [`definitions`](crate::definitions) (the `.msg` files'
//! fields, without their comments) and the constants below, so the schemas and the type hashes
//! come from one list.

use crate::catalog::fields;
use crate::definitions::FieldType;
use crate::type_hash::UnknownType;

/// The constants of a type's `.msg` file (type, name, value), which its fields do not list.
fn constants(name: &str) -> &'static [(&'static str, &'static str, &'static str)] {
    match name {
        "visualization_msgs/msg/Marker" => &[
            ("int32", "ARROW", "0"),
            ("int32", "CUBE", "1"),
            ("int32", "SPHERE", "2"),
            ("int32", "CYLINDER", "3"),
            ("int32", "LINE_STRIP", "4"),
            ("int32", "LINE_LIST", "5"),
            ("int32", "CUBE_LIST", "6"),
            ("int32", "SPHERE_LIST", "7"),
            ("int32", "POINTS", "8"),
            ("int32", "TEXT_VIEW_FACING", "9"),
            ("int32", "MESH_RESOURCE", "10"),
            ("int32", "TRIANGLE_LIST", "11"),
            ("int32", "ARROW_STRIP", "12"),
            ("int32", "ADD", "0"),
            ("int32", "MODIFY", "0"),
            ("int32", "DELETE", "2"),
            ("int32", "DELETEALL", "3"),
        ],
        _ => &[],
    }
}

/// `package/msg/Name` as a `.msg` file names it: `package/Name`.
fn short(name: &str) -> String {
    name.replacen("/msg/", "/", 1)
}

fn type_text(ty: FieldType) -> String {
    match ty {
        FieldType::Bool => "bool".into(),
        FieldType::Int32 => "int32".into(),
        FieldType::Uint8 => "uint8".into(),
        FieldType::Uint16 => "uint16".into(),
        FieldType::Uint32 => "uint32".into(),
        FieldType::Uint64 => "uint64".into(),
        FieldType::Float32 => "float32".into(),
        FieldType::Float64 => "float64".into(),
        FieldType::Float64Array(n) => format!("float64[{n}]"),
        FieldType::Float32Array(n) => format!("float32[{n}]"),
        FieldType::String => "string".into(),
        FieldType::Uint8Seq => "uint8[]".into(),
        FieldType::Nested(t) => short(t),
        FieldType::Sequence(t) => format!("{}[]", short(t)),
    }
}

/// The schema text of `name` (`package/msg/Name`).
pub fn ros2msg(name: &str) -> Result<String, UnknownType> {
    let mut order = Vec::new();
    visit(name, &mut order)?;
    let mut out = String::new();
    for (i, t) in order.iter().enumerate() {
        if i > 0 {
            out.push_str(&"=".repeat(80));
            out.push_str("\nMSG: ");
            out.push_str(&short(t));
            out.push('\n');
        }
        for (ty, n, v) in constants(t) {
            out.push_str(&format!("{ty} {n}={v}\n"));
        }
        for f in fields(t).ok_or_else(|| UnknownType(t.to_string()))? {
            out.push_str(&format!("{} {}\n", type_text(f.ty), f.name));
        }
    }
    Ok(out)
}

/// `name` and the types it uses, depth first, each once.
fn visit(name: &str, order: &mut Vec<String>) -> Result<(), UnknownType> {
    let f = fields(name).ok_or_else(|| UnknownType(name.to_string()))?;
    if order.iter().any(|t| t == name) {
        return Ok(());
    }
    order.push(name.to_string());
    for field in f {
        if let FieldType::Nested(t) | FieldType::Sequence(t) = field.ty {
            visit(t, order)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pose_stamped_lists_its_header_time_pose_point_and_quaternion_once_each() {
        let text = ros2msg("geometry_msgs/msg/PoseStamped").unwrap();
        assert!(text.starts_with("std_msgs/Header header\ngeometry_msgs/Pose pose\n"));
        let blocks: Vec<&str> = text.lines().filter(|l| l.starts_with("MSG: ")).collect();
        assert_eq!(
            blocks,
            [
                "MSG: std_msgs/Header",
                "MSG: builtin_interfaces/Time",
                "MSG: geometry_msgs/Pose",
                "MSG: geometry_msgs/Point",
                "MSG: geometry_msgs/Quaternion",
            ]
        );
        assert!(text.contains("\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"));
    }

    #[test]
    fn a_marker_array_has_the_marker_constants_and_an_odometry_its_covariances() {
        let m = ros2msg("visualization_msgs/msg/MarkerArray").unwrap();
        assert!(m.starts_with("visualization_msgs/Marker[] markers\n"));
        assert!(m.contains("int32 LINE_STRIP=4\n") && !m.contains("\nduration "));
        let o = ros2msg("nav_msgs/msg/Odometry").unwrap();
        assert!(o.contains("\nfloat64[36] covariance\n"));
        assert!(ros2msg("std_msgs/msg/String").is_err());
    }
}
