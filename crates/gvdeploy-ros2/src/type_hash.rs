//! REP-2011 type hashes (`RIHS01_<sha256>`): what rmw_zenoh puts in every key expression and
//! liveliness token, so that a subscriber of another version of a message never decodes it.
//!
//! The hash is the SHA-256 of the type's description written as JSON: the type's own
//! description, then those of every type it refers to, directly or not, sorted by name; each
//! description its name and its fields in order, each field its name and its type
//! (`type_id`, `capacity`, `string_capacity`, `nested_type_name`). The JSON is written as
//! Python's `json.dumps` writes it by default (`", "` and `": "` between items), which is what
//! `rosidl_generator_type_description` hashes. Constants and default values are not part of it.

use crate::catalog::fields;
use crate::definitions::{Field, FieldType};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::fmt::Write;

/// `type_description_interfaces/msg/FieldType`'s ids.
const NESTED: u8 = 1;
const UNBOUNDED_SEQUENCE: u8 = 144;
const FIXED_ARRAY: u8 = 48;

impl FieldType {
    /// Its `type_id`, capacity and nested type name.
    fn id(self) -> (u8, usize, &'static str) {
        match self {
            Self::Bool => (15, 0, ""),
            Self::Int32 => (6, 0, ""),
            Self::Uint8 => (3, 0, ""),
            Self::Uint16 => (5, 0, ""),
            Self::Uint32 => (7, 0, ""),
            Self::Uint64 => (9, 0, ""),
            Self::Float32 => (10, 0, ""),
            Self::Float64 => (11, 0, ""),
            Self::Float64Array(n) => (FIXED_ARRAY + 11, n, ""),
            Self::Float32Array(n) => (FIXED_ARRAY + 10, n, ""),
            Self::String => (17, 0, ""),
            Self::Uint8Seq => (UNBOUNDED_SEQUENCE + 3, 0, ""),
            Self::Nested(t) => (NESTED, 0, t),
            Self::Sequence(t) => (UNBOUNDED_SEQUENCE + NESTED, 0, t),
        }
    }
}

/// Why a type has no hash here.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("no definition of message type {0} here")]
pub struct UnknownType(pub String);

/// The RIHS01 hash of the message type `name` (`package/msg/Name`).
pub fn rihs01(name: &str) -> Result<String, UnknownType> {
    let json = description_json(name)?;
    let digest = Sha256::digest(json.as_bytes());
    let mut out = String::with_capacity(71);
    out.push_str("RIHS01_");
    for b in digest {
        let _ = write!(out, "{b:02x}");
    }
    Ok(out)
}

/// The JSON that [`rihs01`] hashes.
pub fn description_json(name: &str) -> Result<String, UnknownType> {
    let mut referenced = BTreeMap::new();
    collect(name, &mut referenced)?;
    let mut out = String::from("{\"type_description\": ");
    write_type(&mut out, name, referenced[name]);
    out.push_str(", \"referenced_type_descriptions\": [");
    let others: Vec<_> = referenced.iter().filter(|(n, _)| *n != name).collect();
    for (i, (n, f)) in others.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        write_type(&mut out, n, f);
    }
    out.push_str("]}");
    Ok(out)
}

fn collect(name: &str, seen: &mut BTreeMap<String, &'static [Field]>) -> Result<(), UnknownType> {
    let f = fields(name).ok_or_else(|| UnknownType(name.to_string()))?;
    if seen.insert(name.to_string(), f).is_some() {
        return Ok(());
    }
    for field in f {
        if let FieldType::Nested(t) | FieldType::Sequence(t) = field.ty {
            collect(t, seen)?;
        }
    }
    Ok(())
}

fn write_type(out: &mut String, name: &str, fields: &[Field]) {
    let _ = write!(out, "{{\"type_name\": \"{name}\", \"fields\": [");
    for (i, f) in fields.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        let (id, capacity, nested) = f.ty.id();
        let _ = write!(
            out,
            "{{\"name\": \"{}\", \"type\": {{\"type_id\": {id}, \"capacity\": {capacity}, \
             \"string_capacity\": 0, \"nested_type_name\": \"{nested}\"}}}}",
            f.name
        );
    }
    out.push_str("]}");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pose_stamped_hash_is_the_one_rmw_zenoh_users_quote() {
        // the value in the issue and in rmw_zenoh's users' key expressions
        assert_eq!(
            rihs01("geometry_msgs/msg/PoseStamped").unwrap(),
            "RIHS01_10f3786d7d40fd2b54367835614bff85d4ad3b5dab62bf8bca0cc232d73b4cd8"
        );
    }

    #[test]
    fn every_px4_message_has_the_hash_rosbags_computes_from_px4s_files() {
        let recorded: std::collections::BTreeMap<String, String> =
            serde_json::from_str(include_str!("../px4_msgs/hashes.json")).unwrap();
        assert_eq!(recorded.len(), 5);
        for (name, hash) in recorded {
            assert_eq!(rihs01(&name).unwrap(), hash, "{name}");
        }
    }

    #[test]
    fn every_message_sent_has_the_hash_rosbags_computes() {
        // rosbags 0.11.9, get_typestore(Stores.ROS2_JAZZY).hash_rihs01(...)
        for (name, hash) in [
            (
                "geometry_msgs/msg/TwistStamped",
                "RIHS01_5f0fcd4f81d5d06ad9b4c4c63e3ea51b82d6ae4d0558f1d475229b1121db6f64",
            ),
            (
                "geometry_msgs/msg/PolygonStamped",
                "RIHS01_b7cf07932f1523d4b4088075945c1a0141f7cd21da87cc940fc61652e9138b46",
            ),
            (
                "nav_msgs/msg/Odometry",
                "RIHS01_3cc97dc7fb7502f8714462c526d369e35b603cfc34d946e3f2eda2766dfec6e0",
            ),
            (
                "visualization_msgs/msg/MarkerArray",
                "RIHS01_86cb8800b6fb05b5eff1abd7a56f62a5641d3ae9a1c29e78e67e704f1d067dcf",
            ),
        ] {
            assert_eq!(rihs01(name).unwrap(), hash, "{name}");
        }
    }

    #[test]
    fn unknown_types_have_no_hash() {
        assert!(rihs01("std_msgs/msg/String").is_err());
    }
}
