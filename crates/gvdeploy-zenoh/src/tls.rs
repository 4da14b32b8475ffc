//! Mutual TLS on every link (docs/protocol.md, "Authenticated links"): a fleet's own
//! certificate authority signs one certificate per agent, vehicle, router and observer; every
//! session listens and connects on `quic/` endpoints only, presents its own certificate and
//! accepts a peer only if the fleet's authority signed the peer's. The certificate's common
//! name (`agent-3`, `vehicle-3`, `router`, `observer`) is the subject the router's access
//! control ([`crate::acl`]) grants rights to. Made with rcgen (ECDSA P-256 over ring, the
//! crypto Zenoh's TLS already links): no hand-made cryptography.

use crate::keys::{file_err, write_secret, KeyError};
use rcgen::{
    BasicConstraints, CertificateParams, CertifiedIssuer, DistinguishedName, DnType,
    ExtendedKeyUsagePurpose, IsCa, KeyPair, KeyUsagePurpose,
};
use std::path::{Path, PathBuf};

/// Whom a certificate names: its common name, and the ACL subject of the same name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Identity {
    /// Agent `n` (from 1).
    Agent(usize),
    /// The vehicle of agent `n` (from 1).
    Vehicle(usize),
    /// The fleet's router.
    Router,
    /// A read-only client (a recorder, rviz2, a test): hears everything, may say nothing.
    Observer,
}

impl Identity {
    /// The certificate's common name and file stem: `agent-3`, `vehicle-3`, `router`, `observer`.
    pub fn name(&self) -> String {
        match self {
            Identity::Agent(n) => format!("agent-{n}"),
            Identity::Vehicle(n) => format!("vehicle-{n}"),
            Identity::Router => "router".into(),
            Identity::Observer => "observer".into(),
        }
    }
}

/// The three files a session's TLS needs, in a fleet's key directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TlsFiles {
    /// The fleet's authority, `ca.crt`: the only issuer a peer's certificate may have.
    pub ca: PathBuf,
    /// This session's certificate, `<name>.crt`.
    pub certificate: PathBuf,
    /// Its private key, `<name>-tls.key` (readable by its owner only).
    pub private_key: PathBuf,
}

impl TlsFiles {
    /// `who`'s files in `dir`, checked to exist (a missing one is named).
    pub fn find(dir: &Path, who: Identity) -> Result<Self, KeyError> {
        let files = Self {
            ca: dir.join("ca.crt"),
            certificate: dir.join(format!("{}.crt", who.name())),
            private_key: dir.join(format!("{}-tls.key", who.name())),
        };
        for p in [&files.ca, &files.certificate, &files.private_key] {
            if !p.is_file() {
                return Err(file_err(
                    p,
                    "missing (make the fleet's keys with gvdeploy fleet-keys DIR --agents N)",
                ));
            }
        }
        Ok(files)
    }
}

/// The host names every certificate holds when none are given: loopback only.
pub const LOOPBACK_HOSTS: [&str; 3] = ["localhost", "127.0.0.1", "::1"];

fn cert_err(e: rcgen::Error) -> KeyError {
    KeyError::Certificate(e.to_string())
}

/// The certificate's validity: from a day ago (clocks that lag) for `days` days.
fn validity(params: &mut CertificateParams, days: i64) {
    let now = time::OffsetDateTime::now_utc();
    params.not_before = now - time::Duration::days(1);
    params.not_after = now + time::Duration::days(days);
}

/// Writes a fleet's authority (`ca.crt`, `ca.key`) and one certificate and key per agent,
/// vehicle, the router and an observer into `dir`, each valid for `days` days, with `hosts`
/// (IP addresses or DNS names: where a session that listens can be reached) as alternative
/// names, which a connecting session checks against the endpoint it dialled.
pub fn generate(dir: &Path, agents: usize, hosts: &[String], days: i64) -> Result<(), KeyError> {
    for h in hosts {
        let ip = h.parse::<std::net::IpAddr>().is_ok();
        let dns = !h.is_empty()
            && h.split('.').all(|l| {
                !l.is_empty()
                    && !l.starts_with('-')
                    && l.chars().all(|c| c.is_ascii_alphanumeric() || c == '-')
            });
        if !ip && !dns {
            return Err(KeyError::Host(h.clone()));
        }
    }
    std::fs::create_dir_all(dir).map_err(|e| file_err(dir, e))?;
    let ca_key = KeyPair::generate().map_err(cert_err)?;
    let mut ca = CertificateParams::new(Vec::<String>::new()).map_err(cert_err)?;
    ca.distinguished_name = DistinguishedName::new();
    ca.distinguished_name
        .push(DnType::CommonName, "gvdeploy fleet authority");
    ca.is_ca = IsCa::Ca(BasicConstraints::Constrained(0));
    ca.key_usages = vec![KeyUsagePurpose::KeyCertSign, KeyUsagePurpose::CrlSign];
    validity(&mut ca, days);
    write_secret(&dir.join("ca.key"), &ca_key.serialize_pem())?;
    let issuer = CertifiedIssuer::self_signed(ca, ca_key).map_err(cert_err)?;
    let path = dir.join("ca.crt");
    std::fs::write(&path, issuer.pem()).map_err(|e| file_err(&path, e))?;
    let everyone = (1..=agents)
        .flat_map(|n| [Identity::Agent(n), Identity::Vehicle(n)])
        .chain([Identity::Router, Identity::Observer]);
    for who in everyone {
        let key = KeyPair::generate().map_err(cert_err)?;
        let mut p = CertificateParams::new(hosts.to_vec()).map_err(cert_err)?;
        p.distinguished_name = DistinguishedName::new();
        p.distinguished_name.push(DnType::CommonName, who.name());
        p.is_ca = IsCa::ExplicitNoCa;
        p.key_usages = vec![KeyUsagePurpose::DigitalSignature];
        // every session both listens (peers, the router) and connects
        p.extended_key_usages = vec![
            ExtendedKeyUsagePurpose::ServerAuth,
            ExtendedKeyUsagePurpose::ClientAuth,
        ];
        validity(&mut p, days);
        let cert = p.signed_by(&key, &issuer).map_err(cert_err)?;
        let name = who.name();
        write_secret(&dir.join(format!("{name}-tls.key")), &key.serialize_pem())?;
        let path = dir.join(format!("{name}.crt"));
        std::fs::write(&path, cert.pem()).map_err(|e| file_err(&path, e))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_member_gets_a_certificate_and_a_bad_host_is_refused() {
        let dir = std::env::temp_dir().join(format!("gvdeploy-tls-{}", std::process::id()));
        let hosts: Vec<String> = LOOPBACK_HOSTS.iter().map(|h| h.to_string()).collect();
        generate(&dir, 2, &hosts, 30).unwrap();
        for who in [
            Identity::Agent(1),
            Identity::Agent(2),
            Identity::Vehicle(2),
            Identity::Router,
            Identity::Observer,
        ] {
            let f = TlsFiles::find(&dir, who).unwrap();
            let pem = std::fs::read_to_string(&f.certificate).unwrap();
            assert!(pem.starts_with("-----BEGIN CERTIFICATE-----"), "{who:?}");
        }
        assert!(TlsFiles::find(&dir, Identity::Agent(3)).is_err());
        let bad = generate(&dir, 1, &["bad host".into()], 30);
        assert!(matches!(bad, Err(KeyError::Host(_))));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
