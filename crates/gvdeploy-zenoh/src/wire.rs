//! The broadcast payload of `docs/protocol.md`, version 7: a [`Message`] as 224 little-endian
//! bytes, decoded without allocation and never trusted — another version, another fleet, an
//! unknown sender, a non-finite or negative field is a [`WireError`], not a broadcast.

use gvdeploy::geometry::{Vec2, MAX_COORDINATE};
use gvdeploy::protocol::Message;
use gvdeploy::voronoi::Leash;

/// The protocol's magic and version.
pub const MAGIC: [u8; 4] = *b"GVD7";

/// Bytes of an encoded broadcast.
pub const WIRE_LEN: usize = 224;

/// Why bytes are not a broadcast of this fleet.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum WireError {
    /// Not 224 bytes.
    #[error("a broadcast has {WIRE_LEN} bytes, this message {len}")]
    Length {
        /// The message's length.
        len: usize,
    },
    /// Another protocol or version.
    #[error("not a gvdeploy broadcast of version 7")]
    Version,
    /// Another fleet's.
    #[error("a broadcast of another fleet")]
    OtherFleet,
    /// A sender outside the fleet.
    #[error("sender {id} is not in a fleet of {agents}")]
    UnknownSender {
        /// The sender.
        id: u32,
        /// The fleet's size.
        agents: u32,
    },
    /// A non-finite, out-of-range or negative number.
    #[error("a field is not finite, beyond 1e9 or negative where it may not be")]
    BadNumber,
}

/// The 224 bytes of a broadcast.
pub fn encode(m: &Message) -> [u8; WIRE_LEN] {
    let mut out = [0u8; WIRE_LEN];
    let mut at = 0;
    let mut put = |bytes: &[u8]| {
        out[at..at + bytes.len()].copy_from_slice(bytes);
        at += bytes.len();
    };
    put(&MAGIC);
    put(&m.fleet.to_le_bytes());
    put(&m.id.to_le_bytes());
    put(&m.step.to_le_bytes());
    put(&m.sent_ns.to_le_bytes());
    for v in [m.nominal, m.half_extent, m.speed, m.tube] {
        put(&v.x.to_le_bytes());
        put(&v.y.to_le_bytes());
    }
    put(&m.h_bound.to_le_bytes());
    put(&m.input.x.to_le_bytes());
    put(&m.input.y.to_le_bytes());
    put(&m.input_change.to_le_bytes());
    put(&m.heard_floor.to_le_bytes());
    put(&m.heard_mask.to_le_bytes());
    // no leash: all zero
    let z = Vec2::zeros();
    let l = m.leash;
    for v in l.map_or([z; 4], |l| [l.lo, l.hi, l.below, l.above]) {
        put(&v.x.to_le_bytes());
        put(&v.y.to_le_bytes());
    }
    put(&l.map_or(0, |l| l.epoch).to_le_bytes());
    put(&m.leash_mask.to_le_bytes());
    out
}

/// Decodes and checks a broadcast for fleet `fleet` of `agents` agents.
pub fn decode(bytes: &[u8], fleet: u64, agents: u32) -> Result<Message, WireError> {
    let len = bytes.len();
    if len != WIRE_LEN {
        return Err(WireError::Length { len });
    }
    if bytes[..4] != MAGIC {
        return Err(WireError::Version);
    }
    let u64_at = |i: usize| {
        let mut b = [0u8; 8];
        b.copy_from_slice(&bytes[i..i + 8]);
        u64::from_le_bytes(b)
    };
    let f64_at = |i: usize| f64::from_bits(u64_at(i));
    let vec_at = |i: usize| Vec2::new(f64_at(i), f64_at(i + 8));
    let mut id = [0u8; 4];
    id.copy_from_slice(&bytes[12..16]);
    let msg = Message {
        fleet: u64_at(4),
        id: u32::from_le_bytes(id),
        step: u64_at(16),
        sent_ns: u64_at(24),
        nominal: vec_at(32),
        half_extent: vec_at(48),
        speed: vec_at(64),
        tube: vec_at(80),
        h_bound: f64_at(96),
        input: vec_at(104),
        input_change: f64_at(120),
        heard_floor: u64_at(128),
        heard_mask: u64_at(136),
        leash: None,
        leash_mask: u64_at(216),
    };
    let leash = Leash {
        lo: vec_at(144),
        hi: vec_at(160),
        below: vec_at(176),
        above: vec_at(192),
        epoch: u64_at(208),
    };
    if msg.fleet != fleet {
        return Err(WireError::OtherFleet);
    }
    if msg.id >= agents {
        return Err(WireError::UnknownSender { id: msg.id, agents });
    }
    let ok =
        |v: f64, signed: bool| v.is_finite() && v.abs() <= MAX_COORDINATE && (signed || v >= 0.0);
    let vectors = [
        (msg.nominal, true),
        (msg.half_extent, false),
        (msg.speed, false),
        (msg.tube, false),
        (msg.input, true),
        (leash.lo, true),
        (leash.hi, true),
        (leash.below, false),
        (leash.above, false),
    ];
    let numbers_ok = vectors.iter().all(|&(v, s)| ok(v.x, s) && ok(v.y, s))
        && ok(msg.h_bound, false)
        && ok(msg.input_change, false);
    // a leash has a box and reaches out on every side; none is all zero
    let positive = |v: Vec2| v.x > 0.0 && v.y > 0.0;
    let z = Vec2::zeros();
    let none = leash.lo == z && leash.hi == z && leash.below == z && leash.above == z;
    let some = leash.lo.x <= leash.hi.x
        && leash.lo.y <= leash.hi.y
        && positive(leash.below)
        && positive(leash.above);
    if !numbers_ok || !(none || some) {
        return Err(WireError::BadNumber);
    }
    Ok(Message {
        leash: some.then_some(leash),
        ..msg
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use gvdeploy::geometry::Vec2;

    fn sample() -> Message {
        Message {
            fleet: 0xfeed,
            id: 3,
            step: 65,
            sent_ns: 1_700_000_000_123_456_789,
            nominal: Vec2::new(-2.607_669_064_677_837, 0.1 + 0.2),
            half_extent: Vec2::new(0.2, 0.0),
            speed: Vec2::new(3.0, 3.0),
            tube: Vec2::new(0.6272, 0.6272),
            h_bound: 0.282_842_712_474_619,
            input: Vec2::new(0.25, -0.125),
            input_change: 0.525_7,
            heard_floor: 64,
            heard_mask: 0b1011,
            leash: Some(Leash {
                lo: Vec2::new(-2.82, -0.07),
                hi: Vec2::new(-2.18, 0.57),
                below: Vec2::new(0.04, 0.5),
                above: Vec2::new(0.96, 0.04),
                epoch: 17,
            }),
            leash_mask: 0b0110,
        }
    }

    #[test]
    fn a_broadcast_survives_the_wire_to_the_last_bit() {
        let m = sample();
        let bytes = encode(&m);
        assert_eq!(decode(&bytes, 0xfeed, 4), Ok(m));
        assert_eq!(m.heard().rect.center(), m.nominal);
        assert_eq!(
            m.heard().leash.map(|l| (l.above.x, l.epoch)),
            Some((0.96, 17))
        );
        let none = Message { leash: None, ..m };
        assert_eq!(decode(&encode(&none), 0xfeed, 4), Ok(none));
        assert_eq!(none.heard().leash, None);
    }

    #[test]
    fn foreign_and_broken_messages_are_refused_never_trusted() {
        let bytes = encode(&sample());
        assert_eq!(decode(&bytes, 0xbeef, 4), Err(WireError::OtherFleet));
        assert!(matches!(
            decode(&bytes, 0xfeed, 3),
            Err(WireError::UnknownSender { id: 3, .. })
        ));
        assert_eq!(
            decode(&bytes[..50], 0xfeed, 4),
            Err(WireError::Length { len: 50 })
        );
        let mut v2 = bytes;
        v2[3] = b'1';
        assert_eq!(decode(&v2, 0xfeed, 4), Err(WireError::Version));
        let mut neg = sample();
        neg.half_extent.x = -0.1;
        assert_eq!(decode(&encode(&neg), 0xfeed, 4), Err(WireError::BadNumber));
        let mut nan = sample();
        nan.nominal.y = f64::NAN;
        assert_eq!(decode(&encode(&nan), 0xfeed, 4), Err(WireError::BadNumber));
        // every single-byte corruption decodes or is refused, never panics
        let mut rng = gvdeploy::rng::SplitMix64::new(99);
        for _ in 0..20_000 {
            let seed = rng.next_u64();
            let mut b = bytes;
            let at = (seed >> 33) as usize % WIRE_LEN;
            b[at] ^= (seed >> 7) as u8 | 1;
            if let Ok(m) = decode(&b, 0xfeed, 4) {
                assert!(m.half_extent.x >= 0.0 && m.nominal.x.is_finite());
            }
        }
    }
}
