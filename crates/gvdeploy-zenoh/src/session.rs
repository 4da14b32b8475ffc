//! A Zenoh session as every gvdeploy process opens it: its mode, multicast scouting off,
//! endpoints set explicitly, and its links' security (mutual TLS over QUIC, or plain TCP with
//! `--insecure`); the processes' log.

use crate::tls::TlsFiles;

/// Why the bus could not be set up.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BusError {
    /// Zenoh refused the configuration or the session.
    #[error("zenoh: {0}")]
    Zenoh(zenoh::Error),
    /// An endpoint of another protocol than the session's links.
    #[error("{endpoint} is not a {allowed} endpoint; allowed: {example}")]
    Endpoint {
        /// The endpoint given.
        endpoint: String,
        /// The protocol allowed (TLS, or TCP with `--insecure`).
        allowed: &'static str,
        /// What an allowed one looks like.
        example: &'static str,
    },
    /// No free loopback port could be found.
    #[error("no free loopback port: {0}")]
    Port(std::io::Error),
}

/// Zenoh's error text without the source locations it appends (` at /…/orchestrator.rs:447.`).
pub(crate) fn without_source_paths(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(at) = rest.find(" at /") {
        let tail = &rest[at + 4..];
        // the location ends after `.rs:` and its digits (and a full stop)
        let Some(rs) = tail.find(".rs:") else { break };
        let digits = tail[rs + 4..]
            .chars()
            .take_while(char::is_ascii_digit)
            .count();
        let mut end = rs + 4 + digits;
        if tail[end..].starts_with('.') {
            end += 1;
        }
        out.push_str(&rest[..at]);
        rest = &tail[end..];
    }
    out.push_str(rest);
    out.trim_end().to_string()
}

pub(crate) fn zenoh_err(e: impl Into<zenoh::Error>) -> BusError {
    BusError::Zenoh(e.into())
}

/// Zenoh's log on standard error, at `RUST_LOG`'s level or `error` (each process's standard
/// error is its log file; standard output carries only what the process says it is). Zenoh's
/// warnings (a refused connection, retried) carry its source paths and say nothing the
/// process's own error does not; `RUST_LOG=warn` shows them.
pub fn init_log() {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("error"));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(false)
        // the level and the message: Zenoh's module paths say nothing to an operator
        .with_target(false)
        .try_init();
}

/// A free TCP port on the loopback interface (bound, read and released: the session binds it
/// right after, so another process taking it in between is the only, unlikely, failure).
pub fn free_loopback_port() -> Result<u16, BusError> {
    let l = std::net::TcpListener::bind("127.0.0.1:0").map_err(BusError::Port)?;
    Ok(l.local_addr().map_err(BusError::Port)?.port())
}

/// A session's role.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Listens and connects to other peers (agents on several machines without a router).
    Peer,
    /// Connects to a router only, listens on nothing (the launcher's agents).
    Client,
    /// Routes between clients and peers (`gvdeploy-router`).
    Router,
}

/// How a session's links are secured (docs/protocol.md, "Threat model").
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LinkSecurity {
    /// Plain TCP (`--insecure`): whoever reaches an endpoint joins, unauthenticated.
    Insecure,
    /// Mutual TLS 1.3 with the fleet's certificates ([`crate::tls`]), over QUIC: `quic/`
    /// endpoints only, and only peers whose certificate the fleet's authority signed. (Zenoh's
    /// `tls/` link is not used: zenoh-link-tls 1.10.2 lets its reader and writer share one
    /// rustls connection, and under load the writer fails with "handshake not complete" while
    /// the reader holds the connection's state, which closes the link; QUIC's streams do not
    /// share it.)
    Tls(TlsFiles),
}

impl LinkSecurity {
    fn check(&self, endpoint: &str) -> Result<(), BusError> {
        let (prefix, allowed, example) = match self {
            LinkSecurity::Insecure => (
                "tcp/",
                "TCP",
                "tcp/<address>:<port> with --insecure, e.g. tcp/127.0.0.1:7447",
            ),
            LinkSecurity::Tls(_) => (
                "quic/",
                "QUIC (TLS 1.3)",
                "quic/<address>:<port>, e.g. quic/127.0.0.1:7447 (plain tcp/ only with --insecure)",
            ),
        };
        if endpoint.starts_with(prefix) && endpoint.contains(':') {
            return Ok(());
        }
        Err(BusError::Endpoint {
            endpoint: endpoint.to_string(),
            allowed,
            example,
        })
    }
}

/// How long a QUIC session may stay silent before its peers drop it (ms).
pub const QUIC_LEASE_MS: u64 = 2_000;

/// The configuration of every session: its mode, multicast scouting off, listening exactly on
/// `listen` (nothing for a client) and connecting to `connect`, over `security`'s links; with
/// `acl`, Zenoh's access control ([`crate::acl::access_control`]) on what it hears.
pub fn session_config(
    mode: Mode,
    listen: &[String],
    connect: &[String],
    security: &LinkSecurity,
    acl: Option<&serde_json::Value>,
) -> Result<zenoh::Config, BusError> {
    for e in listen.iter().chain(connect) {
        security.check(e)?;
    }
    let list = |v: &[String]| serde_json::json!(v).to_string();
    let (mode, listen) = match mode {
        Mode::Peer => ("\"peer\"", list(listen)),
        Mode::Client => ("\"client\"", "[]".to_string()),
        Mode::Router => ("\"router\"", list(listen)),
    };
    let mut settings = vec![
        ("mode", mode.to_string()),
        ("scouting/multicast/enabled", "false".to_string()),
        ("listen/endpoints", listen),
        ("connect/endpoints", list(connect)),
    ];
    let path = |p: &std::path::Path| serde_json::json!(p.display().to_string()).to_string();
    match security {
        LinkSecurity::Insecure => settings.push(("transport/link/protocols", "[\"tcp\"]".into())),
        LinkSecurity::Tls(f) => settings.extend([
            ("transport/link/protocols", "[\"quic\"]".into()),
            ("transport/link/tls/root_ca_certificate", path(&f.ca)),
            (
                "transport/link/tls/listen_certificate",
                path(&f.certificate),
            ),
            (
                "transport/link/tls/listen_private_key",
                path(&f.private_key),
            ),
            (
                "transport/link/tls/connect_certificate",
                path(&f.certificate),
            ),
            (
                "transport/link/tls/connect_private_key",
                path(&f.private_key),
            ),
            ("transport/link/tls/enable_mtls", "true".into()),
            ("transport/link/tls/verify_name_on_connect", "true".into()),
            // a killed process closes no UDP connection: its peers learn of its death when its
            // lease expires (2 s, keep-alives every 0.5 s), not Zenoh's default 10 s
            ("transport/link/tx/lease", QUIC_LEASE_MS.to_string()),
        ]),
    }
    if let Some(acl) = acl {
        settings.push(("access_control", acl.to_string()));
    }
    let mut c = zenoh::Config::default();
    for (key, value) in settings {
        c.insert_json5(key, &value).map_err(zenoh_err)?;
    }
    Ok(c)
}

/// The links' security a process's session options ask for: TLS with `who`'s certificate from
/// `--keys`, or plain TCP with `--insecure`; neither is an error that says what to give.
pub fn link_security(
    session: &gvdeploy_fleet::options::SessionArgs,
    who: crate::tls::Identity,
) -> Result<LinkSecurity, crate::keys::KeyError> {
    match (&session.keys, session.insecure) {
        (_, true) => Ok(LinkSecurity::Insecure),
        (Some(dir), false) => crate::tls::TlsFiles::find(dir, who).map(LinkSecurity::Tls),
        (None, false) => Err(crate::keys::KeyError::NoKeys),
    }
}

impl From<gvdeploy_fleet::options::ModeArg> for Mode {
    fn from(m: gvdeploy_fleet::options::ModeArg) -> Self {
        match m {
            gvdeploy_fleet::options::ModeArg::Peer => Self::Peer,
            gvdeploy_fleet::options::ModeArg::Client => Self::Client,
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn zenoh_errors_lose_their_source_locations_only() {
        let e = "Unable to connect to any of [Single(tcp/127.0.0.1:37029)]!  at /root/.cargo/registry/src/index.crates.io-1949cf8c6b5b557f/zenoh-1.10.2/src/net/runtime/orchestrator.rs:447.";
        assert_eq!(
            super::without_source_paths(e),
            "Unable to connect to any of [Single(tcp/127.0.0.1:37029)]!"
        );
        let two = "a at /x/a.rs:1. b at /y/b.rs:22 c";
        assert_eq!(super::without_source_paths(two), "a b c");
        assert_eq!(
            super::without_source_paths("look at /etc/hosts"),
            "look at /etc/hosts"
        );
    }
}
