//! The definitions of the `px4_msgs` messages an agent speaks with PX4, as PX4 ships them: the
//! vendored `.msg` files of `px4_msgs` 1.16 (`crates/gvdeploy-ros2/px4_msgs/`; 1.17's declare
//! the same fields, so the same type hashes), parsed into [`Field`]s for their REP-2011 hashes
//! and schema text.

use crate::definitions::{Field, FieldType};
use std::collections::BTreeMap;
use std::sync::OnceLock;

/// The `.msg` files of the messages an agent speaks with PX4, by type name.
const MSG_FILES: [(&str, &str); 5] = [
    (
        "VehicleLocalPosition",
        include_str!("../px4_msgs/1.16/VehicleLocalPosition.msg"),
    ),
    (
        "VehicleStatus",
        include_str!("../px4_msgs/1.16/VehicleStatus.msg"),
    ),
    (
        "OffboardControlMode",
        include_str!("../px4_msgs/1.16/OffboardControlMode.msg"),
    ),
    (
        "TrajectorySetpoint",
        include_str!("../px4_msgs/1.16/TrajectorySetpoint.msg"),
    ),
    (
        "VehicleCommand",
        include_str!("../px4_msgs/1.16/VehicleCommand.msg"),
    ),
];

/// A field type of a `.msg` file, as far as PX4's messages here use them.
fn primitive(ty: &str) -> Option<FieldType> {
    Some(match ty {
        "bool" => FieldType::Bool,
        "uint8" => FieldType::Uint8,
        "uint16" => FieldType::Uint16,
        "uint32" => FieldType::Uint32,
        "uint64" => FieldType::Uint64,
        "int32" => FieldType::Int32,
        "float32" => FieldType::Float32,
        "float64" => FieldType::Float64,
        _ => return None,
    })
}

/// The fields of a `.msg` file in order: comments, blank lines and constants (`TYPE NAME =
/// VALUE`) left out, fixed arrays `TYPE[N]`; `None` for a type not used here.
pub fn parse_msg(text: &'static str) -> Option<Vec<Field>> {
    let mut out = Vec::new();
    for line in text.lines() {
        let body = line.split('#').next().unwrap_or("");
        let mut parts = body.split_whitespace();
        let (Some(ty), Some(name)) = (parts.next(), parts.next()) else {
            continue;
        };
        if body.contains('=') {
            continue;
        }
        let ty = match ty.strip_suffix(']').and_then(|t| t.split_once('[')) {
            Some(("float32", n)) => FieldType::Float32Array(n.parse().ok()?),
            Some(_) => return None,
            None => primitive(ty)?,
        };
        out.push(Field { name, ty });
    }
    Some(out)
}

/// The fields of `px4_msgs/msg/<Name>`, from its `.msg` file.
pub fn fields(name: &str) -> Option<&'static [Field]> {
    static PARSED: OnceLock<BTreeMap<&'static str, Vec<Field>>> = OnceLock::new();
    let parsed = PARSED.get_or_init(|| {
        (MSG_FILES.iter())
            .filter_map(|&(n, text)| Some((n, parse_msg(text)?)))
            .collect()
    });
    let short = name.strip_prefix("px4_msgs/msg/")?;
    parsed.get(short).map(Vec::as_slice)
}
