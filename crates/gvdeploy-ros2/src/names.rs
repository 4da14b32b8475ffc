//! rmw_zenoh's names (ros2/rmw_zenoh `docs/design.md`, release 0.6 for ROS 2 Kilted and 0.2.x of
//! Jazzy from 0.2.4, whose attachment is binary): where a topic's data goes, the liveliness
//! tokens by which `ros2 topic list` and rviz2 find nodes, publishers and subscriptions, the QoS
//! field of those tokens, the entity's GID, and the attachment every sample carries.

use xxhash_rust::xxh3::xxh3_128;

/// A ROS name with every `/` written `%` (how a token writes a namespace or a topic; `%`
/// alone for an empty one).
pub fn mangle(name: &str) -> String {
    if name.is_empty() {
        "%".to_string()
    } else {
        name.replace('/', "%")
    }
}

/// The DDS spelling of a type that rmw_zenoh uses in keys: `geometry_msgs/msg/PoseStamped` →
/// `geometry_msgs::msg::dds_::PoseStamped_`.
pub fn dds_type_name(name: &str) -> String {
    match name.rsplit_once('/') {
        Some((scope, base)) => format!("{}::dds_::{base}_", scope.replace('/', "::")),
        None => format!("dds_::{name}_"),
    }
}

/// A topic's fully qualified name: `topic` itself if absolute, else in `namespace`.
pub fn fully_qualified(namespace: &str, topic: &str) -> String {
    if topic.starts_with('/') {
        topic.to_string()
    } else if namespace == "/" || namespace.is_empty() {
        format!("/{topic}")
    } else {
        format!("{}/{topic}", namespace.trim_end_matches('/'))
    }
}

/// Where a topic's samples go: `<domain>/<name without its leading slash>/<type>/<hash>`.
pub fn data_key(domain: u32, fq_topic: &str, dds_type: &str, hash: &str) -> String {
    let name = fq_topic.trim_start_matches('/').trim_end_matches('/');
    format!("{domain}/{name}/{dds_type}/{hash}")
}

/// A publisher's or subscription's QoS, as far as these nodes use it (durability volatile,
/// history keep-last, deadline, lifespan and liveliness at their defaults).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Qos {
    /// Reliable (else best effort).
    pub reliable: bool,
    /// History depth.
    pub depth: u32,
}

impl Qos {
    /// Reliable, depth 10: rclcpp's default for publishers and subscriptions.
    pub const DEFAULT: Self = Self {
        reliable: true,
        depth: 10,
    };

    /// The token's QoS field as rmw_zenoh's `qos_to_keyexpr` writes it:
    /// `<reliability>:<durability>:<history>,<depth>:<deadline s>,<ns>:<lifespan s>,<ns>:
    /// <liveliness>,<lease s>,<ns>`, each item empty where it equals rmw_zenoh's default
    /// (reliable, volatile, keep last, depth 42, infinite durations, automatic liveliness);
    /// `rmw_qos_reliability_policy_e`: reliable 1, best effort 2.
    pub fn keyexpr(self) -> String {
        let reliability = if self.reliable { "" } else { "2" };
        let depth = if self.depth == 42 {
            String::new()
        } else {
            self.depth.to_string()
        };
        format!("{reliability}::,{depth}:,:,:,,")
    }
}

/// What a liveliness token declares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EntityKind {
    /// A node (`NN`).
    Node,
    /// A publisher (`MP`).
    Publisher,
    /// A subscription (`MS`).
    Subscription,
}

/// One node's identity in the graph.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NodeName {
    /// The ROS domain.
    pub domain: u32,
    /// The Zenoh session's id, as Zenoh writes it.
    pub zid: String,
    /// The node's id in its session.
    pub node_id: u32,
    /// Its namespace (`/gvdeploy`; `/` for none).
    pub namespace: String,
    /// Its name.
    pub name: String,
}

/// A topic entity of a node.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicEntity<'a> {
    /// Publisher or subscription.
    pub kind: EntityKind,
    /// Its id in the session.
    pub id: u32,
    /// The fully qualified topic.
    pub topic: &'a str,
    /// The DDS type name.
    pub dds_type: &'a str,
    /// The RIHS01 hash.
    pub hash: &'a str,
    /// The QoS.
    pub qos: Qos,
}

impl NodeName {
    /// `@ros2_lv/<domain>/<zid>/<nid>/<id>/<kind>/<enclave>/<namespace>/<node>` (enclave unset:
    /// `%`; a namespace `/` is `%` too).
    fn prefix(&self, id: u32, kind: &str) -> String {
        let ns = if self.namespace == "/" {
            "%".to_string()
        } else {
            mangle(&self.namespace)
        };
        format!(
            "@ros2_lv/{}/{}/{}/{id}/{kind}/%/{ns}/{}",
            self.domain,
            self.zid,
            self.node_id,
            mangle(&self.name)
        )
    }

    /// The node's own token (`NN`, its id twice).
    pub fn node_token(&self) -> String {
        self.prefix(self.node_id, "NN")
    }

    /// A publisher's or subscription's token, with topic, type, hash and QoS.
    pub fn entity_token(&self, e: &TopicEntity<'_>) -> String {
        let kind = match e.kind {
            EntityKind::Node => "NN",
            EntityKind::Publisher => "MP",
            EntityKind::Subscription => "MS",
        };
        format!(
            "{}/{}/{}/{}/{}",
            self.prefix(e.id, kind),
            mangle(e.topic),
            e.dds_type,
            e.hash,
            e.qos.keyexpr()
        )
    }
}

/// An entity's GID: the XXH3-128 of its liveliness token, low 64 bits then high, little-endian
/// (rmw_zenoh's `liveliness_utils.cpp`).
pub fn gid(token: &str) -> [u8; 16] {
    let h = xxh3_128(token.as_bytes());
    let mut g = [0u8; 16];
    g[..8].copy_from_slice(&(h as u64).to_le_bytes());
    g[8..].copy_from_slice(&((h >> 64) as u64).to_le_bytes());
    g
}

/// The attachment of every sample: sequence number (from 1), source time (ns since the Unix
/// epoch), both int64 little-endian, then the GID as a sequence (one length byte, 16, and the
/// 16 bytes).
pub fn attachment(sequence: i64, source_ns: i64, gid: &[u8; 16]) -> [u8; 33] {
    let mut a = [0u8; 33];
    a[..8].copy_from_slice(&sequence.to_le_bytes());
    a[8..16].copy_from_slice(&source_ns.to_le_bytes());
    a[16] = 16;
    a[17..].copy_from_slice(gid);
    a
}

/// The attachment read back: sequence number, source time and GID (`None`: not one).
pub fn parse_attachment(a: &[u8]) -> Option<(i64, i64, [u8; 16])> {
    if a.len() != 33 || a[16] != 16 {
        return None;
    }
    let seq = i64::from_le_bytes(a[..8].try_into().ok()?);
    let ts = i64::from_le_bytes(a[8..16].try_into().ok()?);
    Some((seq, ts, a[17..].try_into().ok()?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_and_keys_follow_the_design_documents_examples() {
        // design.md's talker: `@ros2_lv/0/8b20917502ee955ac4476e0266340d5c/0/10/MP/%/%/talker/
        // %chatter/std_msgs::msg::dds_::String_/RIHS01_df66…1a18/::,7:,:,:,,`
        let node = NodeName {
            domain: 0,
            zid: "8b20917502ee955ac4476e0266340d5c".into(),
            node_id: 0,
            namespace: "/".into(),
            name: "talker".into(),
        };
        let hash = "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18";
        let dds = dds_type_name("std_msgs/msg/String");
        let e = TopicEntity {
            kind: EntityKind::Publisher,
            id: 10,
            topic: "/chatter",
            dds_type: &dds,
            hash,
            qos: Qos {
                reliable: true,
                depth: 7,
            },
        };
        assert_eq!(
            node.entity_token(&e),
            format!(
                "@ros2_lv/0/8b20917502ee955ac4476e0266340d5c/0/10/MP/%/%/talker/%chatter/\
                 std_msgs::msg::dds_::String_/{hash}/::,7:,:,:,,"
            )
        );
        assert_eq!(
            node.node_token(),
            "@ros2_lv/0/8b20917502ee955ac4476e0266340d5c/0/0/NN/%/%/talker"
        );
        assert_eq!(
            data_key(0, "/chatter", &dds, hash),
            format!("0/chatter/std_msgs::msg::dds_::String_/{hash}")
        );
        assert_eq!(
            fully_qualified("/gvdeploy", "agent_1/pose"),
            "/gvdeploy/agent_1/pose"
        );
        assert_eq!(fully_qualified("/", "markers"), "/markers");
    }

    #[test]
    fn attachments_read_back() {
        let g = gid("@ros2_lv/0/1/0/1/MP/%/%/n/%t/T/H/::,10:,:,:,,");
        let a = attachment(3, 1_700_000_000_123_456_789, &g);
        assert_eq!(
            parse_attachment(&a),
            Some((3, 1_700_000_000_123_456_789, g))
        );
        assert_eq!(parse_attachment(&a[..32]), None);
    }
}
