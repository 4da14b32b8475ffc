//! The bus's admission of broadcasts: refusals counted by reason.

use super::*;
use crate::wire::WIRE_LEN;

#[test]
fn refusals_are_counted_by_reason_and_the_first_names_the_claimed_sender() {
    let dir = std::env::temp_dir().join(format!("gvdeploy-admit-{}", std::process::id()));
    crate::keys::generate(&dir, 3).unwrap();
    let (k1, k2) = (
        FleetKeys::load(&dir, 1, 3).unwrap(),
        FleetKeys::load(&dir, 2, 3).unwrap(),
    );
    let mut h = Heard {
        history: vec![VecDeque::new(); 3],
        newest: vec![None; 3],
        ..Heard::default()
    };
    // too short to claim anyone: unsigned, first sender 0 (none)
    assert!(h.admit(&[1, 2, 3], &k2, 3).is_none());
    assert_eq!(h.rejected.first.map(|f| f.1), Some(0));
    let mut wire = [0u8; WIRE_LEN];
    wire[12..16].copy_from_slice(&7u32.to_le_bytes()); // an id beyond the fleet
    assert!(h.admit(&k1.sign(&wire), &k2, 3).is_none());
    wire[12..16].copy_from_slice(&0u32.to_le_bytes()); // agent 1, step 0
    let signed = k1.sign(&wire);
    assert_eq!(h.admit(&signed, &k2, 3), Some(&signed[..WIRE_LEN]));
    let mut forged = signed;
    forged[40] ^= 1;
    assert!(h.admit(&forged, &k2, 3).is_none());
    wire[16..24].copy_from_slice(&9u64.to_le_bytes()); // a step out of reach
    assert!(h.admit(&k1.sign(&wire), &k2, 3).is_none());
    h.newest[0] = Some(5);
    wire[16..24].copy_from_slice(&1u64.to_le_bytes()); // older than the newest but one
    assert!(h.admit(&k1.sign(&wire), &k2, 3).is_none());
    let r = h.rejected;
    assert_eq!(
        (r.unsigned, r.bad_signature, r.out_of_rate, r.replayed),
        (2, 1, 1, 1)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
