//! Signed broadcasts (docs/protocol.md, "Signed broadcasts"): every agent signs each broadcast
//! with its own ed25519 key, over the 128 bytes that hold the fleet, its id and the step, and
//! every agent checks the signature against the sender's public key before it uses anything.
//! A fleet's keys are a directory: `agent-N.key` (agent N's 32-byte secret seed, hex, readable
//! by its owner only) and `fleet.pub` (every agent's public key, hex, one line each, in fleet
//! order). `gvdeploy fleet-keys DIR --agents N` makes one; the launcher makes one per run.

use crate::wire::WIRE_LEN;
use ed25519_dalek::{Signature, Signer, SigningKey, Verifier, VerifyingKey};
use std::path::{Path, PathBuf};

/// The length of a signed broadcast: the broadcast, then its signature.
pub const SIGNED_LEN: usize = WIRE_LEN + 64;

/// Why a fleet's keys could not be made or read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum KeyError {
    /// A file could not be read or written.
    #[error("{path}: {what}")]
    File {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        what: String,
    },
    /// A key is not 64 hexadecimal digits, or not a valid ed25519 key.
    #[error("{path} line {line}: not an ed25519 key (64 hexadecimal digits)")]
    Malformed {
        /// The file.
        path: PathBuf,
        /// The line, from 1.
        line: usize,
    },
    /// `fleet.pub` has another number of keys than the fleet has agents.
    #[error("{path} holds {found} keys; the fleet has {agents} agents")]
    Count {
        /// The file.
        path: PathBuf,
        /// Keys found.
        found: usize,
        /// Agents in the scenario.
        agents: usize,
    },
    /// The operating system gave no random bytes.
    #[error("no random seed: {0}")]
    Random(String),
    /// A certificate could not be made.
    #[error("cannot make a certificate: {0}")]
    Certificate(String),
    /// A host name for the certificates that is neither an IP address nor a DNS name.
    #[error("--host {0:?}: allowed an IP address (127.0.0.1, ::1) or a DNS name (localhost, drone1.lab)")]
    Host(String),
    /// Links are mutual TLS, and no directory of keys was given (nor `--insecure`).
    #[error("links are mutual TLS: give --keys DIR (made by gvdeploy fleet-keys), or --insecure for plain TCP on a network you trust")]
    NoKeys,
}

pub(crate) fn file_err(path: &Path, e: impl std::fmt::Display) -> KeyError {
    KeyError::File {
        path: path.to_path_buf(),
        what: e.to_string(),
    }
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn unhex(s: &str) -> Option<[u8; 32]> {
    let s = s.trim();
    if s.len() != 64 || !s.is_ascii() {
        return None;
    }
    let mut out = [0u8; 32];
    for (i, b) in out.iter_mut().enumerate() {
        *b = u8::from_str_radix(&s[2 * i..2 * i + 2], 16).ok()?;
    }
    Some(out)
}

/// Agent `n`'s secret key file (from 1).
pub fn secret_path(dir: &Path, n: usize) -> PathBuf {
    dir.join(format!("agent-{n}.key"))
}

/// Writes a new fleet's keys for `agents` agents into `dir`.
pub fn generate(dir: &Path, agents: usize) -> Result<(), KeyError> {
    std::fs::create_dir_all(dir).map_err(|e| file_err(dir, e))?;
    let mut public = String::new();
    for n in 1..=agents {
        let mut seed = [0u8; 32];
        getrandom::getrandom(&mut seed).map_err(|e| KeyError::Random(e.to_string()))?;
        let key = SigningKey::from_bytes(&seed);
        let path = secret_path(dir, n);
        write_secret(&path, &format!("{}\n", hex(&seed)))?;
        public.push_str(&hex(key.verifying_key().as_bytes()));
        public.push('\n');
    }
    let path = dir.join("fleet.pub");
    std::fs::write(&path, public).map_err(|e| file_err(&path, e))
}

/// Writes a secret readable by its owner only.
pub(crate) fn write_secret(path: &Path, text: &str) -> Result<(), KeyError> {
    use std::io::Write;
    let mut opts = std::fs::OpenOptions::new();
    opts.write(true).create(true).truncate(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        opts.mode(0o600);
    }
    let mut f = opts.open(path).map_err(|e| file_err(path, e))?;
    f.write_all(text.as_bytes()).map_err(|e| file_err(path, e))
}

/// What one agent holds: its own secret key and every agent's public key.
pub struct FleetKeys {
    own: SigningKey,
    fleet: Vec<VerifyingKey>,
}

impl std::fmt::Debug for FleetKeys {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "FleetKeys({} agents)", self.fleet.len())
    }
}

/// Why a signed broadcast is refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rejection {
    /// Not the length of a signed broadcast (an unsigned one, or junk).
    Unsigned,
    /// Its signature is not the claimed sender's.
    BadSignature,
}

impl FleetKeys {
    /// Agent `n`'s keys (from 1) from `dir`, for a fleet of `agents`.
    pub fn load(dir: &Path, n: usize, agents: usize) -> Result<Self, KeyError> {
        let path = secret_path(dir, n);
        let text = std::fs::read_to_string(&path).map_err(|e| file_err(&path, e))?;
        let seed = unhex(&text).ok_or(KeyError::Malformed {
            path: path.clone(),
            line: 1,
        })?;
        let path = dir.join("fleet.pub");
        let text = std::fs::read_to_string(&path).map_err(|e| file_err(&path, e))?;
        let mut fleet = Vec::new();
        for (i, line) in text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty())
        {
            let bytes = unhex(line).ok_or(KeyError::Malformed {
                path: path.clone(),
                line: i + 1,
            })?;
            let key = VerifyingKey::from_bytes(&bytes).map_err(|_| KeyError::Malformed {
                path: path.clone(),
                line: i + 1,
            })?;
            fleet.push(key);
        }
        if fleet.len() != agents {
            return Err(KeyError::Count {
                path,
                found: fleet.len(),
                agents,
            });
        }
        Ok(Self {
            own: SigningKey::from_bytes(&seed),
            fleet,
        })
    }

    /// The broadcast `wire` with this agent's signature appended.
    pub fn sign(&self, wire: &[u8; WIRE_LEN]) -> [u8; SIGNED_LEN] {
        let mut out = [0u8; SIGNED_LEN];
        out[..WIRE_LEN].copy_from_slice(wire);
        out[WIRE_LEN..].copy_from_slice(&self.own.sign(wire).to_bytes());
        out
    }

    /// The broadcast of a signed payload whose signature is that of `sender` (the id the
    /// broadcast claims), else why not.
    pub fn verify<'a>(&self, payload: &'a [u8], sender: u32) -> Result<&'a [u8], Rejection> {
        if payload.len() != SIGNED_LEN {
            return Err(Rejection::Unsigned);
        }
        let (wire, sig) = payload.split_at(WIRE_LEN);
        let key = self
            .fleet
            .get(sender as usize)
            .ok_or(Rejection::BadSignature)?;
        let sig = Signature::from_slice(sig).map_err(|_| Rejection::BadSignature)?;
        key.verify(wire, &sig)
            .map_err(|_| Rejection::BadSignature)
            .map(|()| wire)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_signature_verifies_for_its_sender_only_and_not_once_a_byte_changes() {
        let dir = std::env::temp_dir().join(format!("gvdeploy-keys-{}", std::process::id()));
        generate(&dir, 3).unwrap();
        let (k1, k2) = (
            FleetKeys::load(&dir, 1, 3).unwrap(),
            FleetKeys::load(&dir, 2, 3).unwrap(),
        );
        let mut wire = [7u8; WIRE_LEN];
        wire[12] = 0;
        let signed = k1.sign(&wire);
        assert_eq!(k2.verify(&signed, 0), Ok(&wire[..]));
        assert_eq!(k2.verify(&signed, 1), Err(Rejection::BadSignature));
        assert_eq!(k2.verify(&wire, 0), Err(Rejection::Unsigned));
        for i in [0, 40, WIRE_LEN - 1, WIRE_LEN, SIGNED_LEN - 1] {
            let mut forged = signed;
            forged[i] ^= 1;
            assert_eq!(
                k2.verify(&forged, 0),
                Err(Rejection::BadSignature),
                "byte {i}"
            );
        }
        assert!(matches!(
            FleetKeys::load(&dir, 1, 4),
            Err(KeyError::Count { .. })
        ));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
