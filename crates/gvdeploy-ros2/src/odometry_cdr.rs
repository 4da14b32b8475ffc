//! `nav_msgs/msg/Odometry` written as CDR by hand, into a reused buffer: a recording holds one
//! per quadrotor per millisecond, and serde's CDR writes its 72 covariance numbers one call at a
//! time (most of a recording's cost, measured). Byte for byte what [`encode`](crate::encode)
//! writes (tested on random messages).

use crate::msgs::{Header, Odometry, Pose, Twist};

/// Pads `out` to a multiple of `n` bytes after the 4-byte encapsulation header (CDR aligns
/// from the start of the body).
fn align(out: &mut Vec<u8>, n: usize) {
    while (out.len() - 4) % n != 0 {
        out.push(0);
    }
}

fn string(out: &mut Vec<u8>, s: &str) {
    align(out, 4);
    out.extend_from_slice(&(s.len() as u32 + 1).to_le_bytes());
    out.extend_from_slice(s.as_bytes());
    out.push(0);
}

fn f64s(out: &mut Vec<u8>, values: &[f64]) {
    align(out, 8);
    let start = out.len();
    out.resize(start + 8 * values.len(), 0);
    for (slot, v) in out[start..].chunks_exact_mut(8).zip(values) {
        slot.copy_from_slice(&v.to_le_bytes());
    }
}

fn header(out: &mut Vec<u8>, h: &Header) {
    align(out, 4);
    out.extend_from_slice(&h.stamp.sec.to_le_bytes());
    out.extend_from_slice(&h.stamp.nanosec.to_le_bytes());
    string(out, &h.frame_id);
}

fn pose(p: &Pose) -> [f64; 7] {
    let (a, q) = (p.position, p.orientation);
    [a.x, a.y, a.z, q.x, q.y, q.z, q.w]
}

fn twist(t: &Twist) -> [f64; 6] {
    let (l, a) = (t.linear, t.angular);
    [l.x, l.y, l.z, a.x, a.y, a.z]
}

/// `m` as [`encode`](crate::encode) writes it, replacing what `out` held.
pub fn encode_odometry(m: &Odometry, out: &mut Vec<u8>) {
    out.clear();
    out.extend_from_slice(&[0, 1, 0, 0]);
    header(out, &m.header);
    string(out, &m.child_frame_id);
    f64s(out, &pose(&m.pose.pose));
    f64s(out, &m.pose.covariance.0);
    f64s(out, &twist(&m.twist.twist));
    f64s(out, &m.twist.covariance.0);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msgs::{Covariance, Time};

    /// Deterministic numbers in [-10, 10).
    fn next(rng: &mut gvdeploy::rng::SplitMix64) -> f64 {
        rng.range(-10.0, 10.0)
    }

    #[test]
    fn random_odometry_is_written_as_serde_writes_it() {
        let mut seed = gvdeploy::rng::SplitMix64::new(7);
        let mut out = Vec::new();
        for i in 0..500 {
            // frame names of every length modulo 8, for the padding
            let mut m = Odometry {
                child_frame_id: "b".repeat(i as usize % 7),
                ..Odometry::default()
            };
            m.header.stamp = Time::from_ns(i * 1_000_003);
            m.header.frame_id = "m".repeat(i as usize % 9);
            m.pose.pose.position.x = next(&mut seed);
            m.pose.pose.orientation.w = next(&mut seed);
            m.pose.covariance = Covariance(std::array::from_fn(|_| next(&mut seed)));
            m.twist.twist.angular.z = next(&mut seed);
            m.twist.covariance = Covariance(std::array::from_fn(|_| next(&mut seed)));
            encode_odometry(&m, &mut out);
            assert_eq!(out, crate::encode(&m).unwrap(), "message {i}");
            assert_eq!(crate::decode::<Odometry>(&out), Some(m));
        }
    }

    /// A recording reuses one message for every sample: what it writes equals a fresh
    /// message's bytes, sample after sample.
    #[test]
    fn a_reused_message_writes_what_a_fresh_one_writes() {
        let mut seed = gvdeploy::rng::SplitMix64::new(11);
        let mut reused = crate::topics::odometry(Time::default(), &[0.0; 12]);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for i in 0..500 {
            let state: [f64; 12] = std::array::from_fn(|_| next(&mut seed));
            let stamp = Time::from_ns(i * 1_000_000);
            crate::topics::set_odometry(&mut reused, stamp, &state);
            encode_odometry(&reused, &mut a);
            encode_odometry(&crate::topics::odometry(stamp, &state), &mut b);
            assert_eq!(a, b, "sample {i}");
        }
    }
}
