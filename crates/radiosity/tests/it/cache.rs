//! The cached transfer: read back whole, refused when damaged, stale or for other materials.

use gonio_radiosity::{Settings, Transfer, cache_key};

use crate::{box_quads, key_of, prepare, scene};

#[test]
fn a_cached_transfer_reads_back_and_damage_is_refused() {
    let quads = box_quads([0.0; 3], [2.0, 2.0, 2.0]);
    let s = scene(&quads, 0.5, &[([1.0, 1.0, 1.0], 10.0)]);
    let (ind, _) = prepare(&s, 0.5, 16);
    let key = key_of(&s, &ind);
    let bytes = ind.transfer().to_bytes(key);
    let back = Transfer::from_bytes(&bytes, key, ind.patches(), 16).unwrap();
    assert_eq!(back.to_bytes(key), bytes);
    assert_eq!(back.entries(), ind.transfer().entries());
    // Truncated, one byte changed anywhere, or another key: refused, never trusted.
    assert!(Transfer::from_bytes(&bytes[..bytes.len() - 1], key, ind.patches(), 16).is_err());
    assert!(Transfer::from_bytes(&bytes[..10], key, ind.patches(), 16).is_err());
    for at in [0, 9, 30, bytes.len() / 2, bytes.len() - 1] {
        let mut edited = bytes.clone();
        edited[at] ^= 0x40;
        assert!(
            Transfer::from_bytes(&edited, key, ind.patches(), 16).is_err(),
            "byte {at}"
        );
    }
    assert!(Transfer::from_bytes(&bytes, key ^ 1, ind.patches(), 16).is_err());
    // Another material (the same geometry) has another key.
    let other = scene(&quads, 0.7, &[([1.0, 1.0, 1.0], 10.0)]);
    let settings = Settings::for_mesh(&other.mesh, Some(0.5), None, Some(16)).unwrap();
    assert_ne!(cache_key(&other.mesh, &settings), key);
    assert_eq!(cache_key(&s.mesh, ind.settings()), key);
}
