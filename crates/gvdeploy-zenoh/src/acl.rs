//! Who may say what (docs/protocol.md, "Threat model"): Zenoh's access control, generated from
//! the fleet, for the router (and for every session that listens, in a fleet of peers).
//! Everything is denied unless a rule below allows it; subjects are the common names of the
//! fleet's certificates ([`crate::tls`]), so the rights follow the credential, not the address.
//!
//! | subject | may put | may subscribe to (and hear) |
//! |---|---|---|
//! | `agent-N` | `gvdeploy/<fleet>/broadcast/N`; ROS 2 `agent_N/{cmd_vel,nominal,cell}`, `markers`; PX4 `/px4_N/fmu/in/**` | every broadcast; `agent_N/{pose,true_pose}`; PX4 `/px4_N/fmu/out/**` |
//! | `vehicle-N` | `agent_N/{pose,true_pose}`; PX4 `/px4_N/fmu/out/**` | `agent_N/cmd_vel`; PX4 `/px4_N/fmu/in/**` |
//! | `observer` | nothing | everything of the fleet |
//!
//! Liveliness: agent N may declare `gvdeploy/<fleet>/alive/N` only, and ROS 2 tokens
//! (`@ros2_lv/<domain>/…`) of its own node only (`gvdeploy_agent_N`, `gvdeploy_vehicle_N`); an
//! observer any ROS 2 token (rviz2's own node). Everyone may discover the graph (liveliness
//! subscribers and queries, rmw_zenoh's `@ros2_lv/<domain>/**` as its `zenoh_security_tools`
//! generate) and learn of subscribers on the fleet's keys. The ROS 2 keys are
//! `<domain>/<namespace>/<topic>/**`, rmw_zenoh's data keys with any type and hash.

use gvdeploy_ros2::topics::{agent_node, vehicle_node, AgentTopic, MARKERS};
use serde_json::{json, Value};

/// Where the fleet's ROS 2 topics live.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RosKeys {
    /// The ROS domain id.
    pub domain: u32,
    /// The namespace (`/gvdeploy`, or `/`).
    pub namespace: String,
}

impl Default for RosKeys {
    /// Domain 0, namespace `/gvdeploy`: the agents' defaults.
    fn default() -> Self {
        Self {
            domain: 0,
            namespace: "/gvdeploy".into(),
        }
    }
}

impl RosKeys {
    /// `<domain>/<namespace>`, where the namespace's data keys start.
    fn prefix(&self) -> String {
        let ns = self.namespace.trim_matches('/');
        if ns.is_empty() {
            self.domain.to_string()
        } else {
            format!("{}/{ns}", self.domain)
        }
    }

    /// `<domain>/<namespace>/<topic>/**`: rmw_zenoh's data keys of `topic`, any type and hash.
    fn topic(&self, topic: &str) -> String {
        format!("{}/{topic}/**", self.prefix())
    }

    /// Every data key of the namespace.
    fn all(&self) -> String {
        format!("{}/**", self.prefix())
    }

    /// The liveliness tokens of node `node` of the namespace (any session, node or entity id;
    /// rmw_zenoh's `@ros2_lv/<domain>/<zid>/<nid>/<id>/<kind>/<enclave>/<ns>/<node>/…`).
    fn node_tokens(&self, node: &str) -> String {
        let ns = self.namespace.trim_matches('/');
        let ns = if ns.is_empty() {
            "%".to_string()
        } else {
            format!("%{}", ns.replace('/', "%"))
        };
        format!("@ros2_lv/{}/*/*/*/*/%/{ns}/{node}/**", self.domain)
    }

    /// Every liveliness token of the domain.
    fn graph(&self) -> String {
        format!("@ros2_lv/{}/**", self.domain)
    }
}

fn rule(id: &str, messages: &[&str], flow: &str, keys: Vec<String>) -> Value {
    json!({
        "id": id,
        "messages": messages,
        "flows": [flow],
        "permission": "allow",
        "key_exprs": keys,
    })
}

/// What one subject may do: put on `says`, subscribe to and hear `hears`, declare the tokens
/// `tokens`.
struct Grant<'a> {
    who: &'a str,
    says: Vec<String>,
    hears: Vec<String>,
    tokens: Vec<String>,
}

impl Grant<'_> {
    /// Its rules, named after `who`, and its policy (with the rules everyone has).
    fn add(self, rules: &mut Vec<Value>, policies: &mut Vec<Value>) {
        let id = |what: &str| format!("{}-{what}", self.who);
        let mut ids = Vec::new();
        let mut push = |r: Value, name: String| {
            rules.push(r);
            ids.push(name);
        };
        if !self.says.is_empty() {
            push(
                rule(&id("says"), &["put"], "ingress", self.says),
                id("says"),
            );
        }
        if !self.tokens.is_empty() {
            let r = rule(&id("tokens"), &["liveliness_token"], "ingress", self.tokens);
            push(r, id("tokens"));
        }
        let hears = self.hears;
        push(
            rule(
                &id("subscribes"),
                &["declare_subscriber"],
                "ingress",
                hears.clone(),
            ),
            id("subscribes"),
        );
        push(rule(&id("hears"), &["put"], "egress", hears), id("hears"));
        let mut all = vec!["fleet-discovers".to_string(), "fleet-learns".to_string()];
        all.append(&mut ids);
        policies.push(json!({"id": self.who, "rules": all, "subjects": [self.who]}));
    }
}

/// PX4's topics to the vehicle, below its namespace.
const PX4_IN: &str = "fmu/in";
/// PX4's topics from the vehicle, below its namespace.
const PX4_OUT: &str = "fmu/out";

/// The `access_control` section for fleet `fleet` (its id as the agents' `--fleet`) of `agents`
/// agents, with their ROS 2 topics under `ros`: default deny, one subject per certificate.
pub fn access_control(fleet: u64, agents: usize, ros: &RosKeys) -> Value {
    let root = format!("gvdeploy/{fleet:016x}");
    // agent N's PX4 (`--io px4`, or its stand-in) in its default namespace `/px4_N`
    let px4 = |n: usize| RosKeys {
        domain: ros.domain,
        namespace: format!("/px4_{n}"),
    };
    let mut everything = vec![format!("{root}/**"), ros.all()];
    everything.extend((1..=agents).map(|n| px4(n).all()));
    let graph = vec![format!("{root}/alive/*"), ros.graph()];
    let mut rules = vec![
        // discovery: liveliness subscribers and queries in, tokens and replies out
        rule(
            "fleet-discovers",
            &["declare_liveliness_subscriber", "liveliness_query"],
            "ingress",
            graph.clone(),
        ),
        rule(
            "fleet-learns",
            &["liveliness_token", "reply", "declare_subscriber"],
            "egress",
            everything.iter().chain(&graph).cloned().collect(),
        ),
    ];
    let mut policies = Vec::new();
    let mut subjects = Vec::new();
    for n in 1..=agents {
        let (agent, vehicle) = (format!("agent-{n}"), format!("vehicle-{n}"));
        let t = |topic: AgentTopic| ros.topic(&topic.of(n));
        Grant {
            who: &agent,
            says: vec![
                format!("{root}/broadcast/{n_wire}", n_wire = n - 1),
                t(AgentTopic::CmdVel),
                t(AgentTopic::Nominal),
                t(AgentTopic::Cell),
                ros.topic(MARKERS),
                px4(n).topic(PX4_IN),
            ],
            hears: vec![
                format!("{root}/broadcast/*"),
                t(AgentTopic::Pose),
                t(AgentTopic::TruePose),
                px4(n).topic(PX4_OUT),
            ],
            tokens: vec![
                format!("{root}/alive/{}", n - 1),
                ros.node_tokens(&agent_node(n)),
                px4(n).node_tokens(&agent_node(n)),
            ],
        }
        .add(&mut rules, &mut policies);
        Grant {
            who: &vehicle,
            says: vec![
                t(AgentTopic::Pose),
                t(AgentTopic::TruePose),
                px4(n).topic(PX4_OUT),
            ],
            hears: vec![t(AgentTopic::CmdVel), px4(n).topic(PX4_IN)],
            tokens: vec![
                ros.node_tokens(&vehicle_node(n)),
                px4(n).node_tokens(&vehicle_node(n)),
            ],
        }
        .add(&mut rules, &mut policies);
        subjects.push(json!({"id": agent, "cert_common_names": [agent]}));
        subjects.push(json!({"id": vehicle, "cert_common_names": [vehicle]}));
    }
    Grant {
        who: "observer",
        says: Vec::new(),
        hears: everything.clone(),
        tokens: vec![ros.graph()],
    }
    .add(&mut rules, &mut policies);
    subjects.push(json!({"id": "observer", "cert_common_names": ["observer"]}));
    json!({
        "enabled": true,
        "default_permission": "deny",
        "rules": rules,
        "subjects": subjects,
        "policies": policies,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether key-expression pattern `pat` includes the concrete key `key` (`*`: one chunk,
    /// `**`: any number of chunks), written here from Zenoh's key-expression rules.
    fn includes(pat: &str, key: &str) -> bool {
        fn go(p: &[&str], k: &[&str]) -> bool {
            match (p.first(), k.first()) {
                (None, None) => true,
                (Some(&"**"), _) => go(&p[1..], k) || (!k.is_empty() && go(p, &k[1..])),
                (Some(&"*"), Some(c)) => !c.starts_with('@') && go(&p[1..], &k[1..]),
                (Some(a), Some(b)) => a == b && go(&p[1..], &k[1..]),
                _ => false,
            }
        }
        let (p, k): (Vec<&str>, Vec<&str>) = (pat.split('/').collect(), key.split('/').collect());
        go(&p, &k)
    }

    /// Whether the generated rules let `subject` send `message` on `flow` for `key`.
    fn allowed(acl: &Value, subject: &str, message: &str, flow: &str, key: &str) -> bool {
        let Some(policy) = acl["policies"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["subjects"][0] == subject)
        else {
            return false;
        };
        let names: Vec<&str> = (policy["rules"].as_array().unwrap().iter())
            .map(|r| r.as_str().unwrap())
            .collect();
        acl["rules"].as_array().unwrap().iter().any(|r| {
            names.contains(&r["id"].as_str().unwrap())
                && r["permission"] == "allow"
                && r["flows"].as_array().unwrap().iter().any(|f| f == flow)
                && r["messages"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .any(|m| m == message)
                && (r["key_exprs"].as_array().unwrap().iter())
                    .any(|p| includes(p.as_str().unwrap(), key))
        })
    }

    #[test]
    fn each_member_may_put_its_own_keys_only_over_random_fleets() {
        let mut rng = gvdeploy::rng::SplitMix64::new(0x9e37_79b9_7f4a_7c15);
        let mut next = move |m: u64| rng.next_u64() % m;
        let (mut checked, mut granted) = (0, 0);
        for _ in 0..60 {
            let n = 1 + next(12) as usize;
            let fleet = next(u64::MAX);
            let ns = ["/gvdeploy", "/", "/fleet/a"][next(3) as usize];
            let ros = RosKeys {
                domain: next(233) as u32,
                namespace: ns.into(),
            };
            let acl = access_control(fleet, n, &ros);
            let pre = match ns.trim_matches('/') {
                "" => ros.domain.to_string(),
                s => format!("{}/{s}", ros.domain),
            };
            let ty = "geometry_msgs::msg::dds_::PoseStamped_/RIHS01_10f3";
            for _ in 0..200 {
                // a subject, and a key of some member (or of another fleet)
                let who = 1 + next(n as u64) as usize;
                let of = 1 + next(n as u64 + 1) as usize; // n + 1: no such agent
                let other_fleet = next(8) == 0;
                let f = if other_fleet { fleet ^ 1 } else { fleet };
                let topic = ["cmd_vel", "nominal", "cell", "pose", "true_pose"][next(5) as usize];
                let (subject, key, may) = match next(4) {
                    0 => (
                        format!("agent-{who}"),
                        format!("gvdeploy/{f:016x}/broadcast/{}", of - 1),
                        who == of && !other_fleet,
                    ),
                    1 => (
                        format!("agent-{who}"),
                        format!("{pre}/agent_{of}/{topic}/{ty}"),
                        who == of && ["cmd_vel", "nominal", "cell"].contains(&topic),
                    ),
                    2 => (
                        format!("vehicle-{who}"),
                        format!("{pre}/agent_{of}/{topic}/{ty}"),
                        who == of && ["pose", "true_pose"].contains(&topic),
                    ),
                    _ => (
                        "observer".to_string(),
                        format!("gvdeploy/{f:016x}/broadcast/{}", of - 1),
                        false,
                    ),
                };
                let got = allowed(&acl, &subject, "put", "ingress", &key);
                assert_eq!(got, may, "{subject} put {key} (fleet of {n})");
                checked += 1;
                granted += usize::from(got);
            }
            // every agent hears every broadcast of its fleet, a vehicle none
            let b = format!("gvdeploy/{fleet:016x}/broadcast/{}", next(n as u64));
            assert!(allowed(&acl, "agent-1", "put", "egress", &b));
            assert!(!allowed(&acl, "vehicle-1", "put", "egress", &b));
            assert!(allowed(&acl, "observer", "put", "egress", &b));
            // an unknown subject may do nothing
            assert!(!allowed(
                &acl,
                &format!("agent-{}", n + 1),
                "put",
                "ingress",
                &b
            ));
        }
        assert!(
            granted > 300 && checked - granted > 5000,
            "{granted} of {checked}"
        );
    }
}
