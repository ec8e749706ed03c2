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

/// Prepares `s` with `file` as its cached transfer; returns the solution and what was saved.
fn prepare_with(
    s: &gonio_scene::Scene,
    occluder: &gonio_raycast::Occluder,
    settings: &Settings,
    file: &[u8],
) -> (gonio_radiosity::Indirect, Vec<Vec<u8>>) {
    let saved = std::sync::Mutex::new(Vec::new());
    let load = |_: &str, limit: u64| Some(file[..file.len().min(limit as usize + 1)].to_vec());
    let save = |_: &str, bytes: &[u8]| {
        saved.lock().unwrap().push(bytes.to_vec());
        Ok(())
    };
    let cache = gonio_radiosity::Cache {
        load: &load,
        save: &save,
    };
    let ind = gonio_radiosity::Indirect::prepare(
        s,
        occluder,
        settings.clone(),
        Some(&cache),
        &|_: gonio_radiosity::Stage| {},
    )
    .expect("a damaged cache never fails a preparation");
    (ind, saved.into_inner().unwrap())
}

#[test]
fn every_damaged_cache_is_recomputed_to_the_fresh_result() {
    let quads = box_quads([0.0; 3], [1.0, 1.0, 1.0]);
    let s = scene(&quads, 0.5, &[([0.5, 0.9, 0.5], 10.0)]);
    let (fresh, occluder) = prepare(&s, 0.5, 16);
    let settings = fresh.settings().clone();
    let key = key_of(&s, &fresh);
    let good = fresh.transfer().to_bytes(key);
    let fresh_light = fresh.vertex_irradiance(&s.lights);
    // The whole file is taken as it is, and nothing is written back.
    let (ind, saved) = prepare_with(&s, &occluder, &settings, &good);
    assert!(ind.report().cached && saved.is_empty());
    assert!(ind.vertex_irradiance(&s.lights) == fresh_light);

    // The header's fields (magic, version, key, sides, entries, rays, checksum) and the
    // payload's sections (offsets, targets, weights), by where `to_bytes` puts them.
    let sides = fresh.transfer().sides();
    let entries = fresh.transfer().entries();
    assert!(entries > 0);
    let payload = 48;
    let sections = [
        ("magic", 0),
        ("version", 8),
        ("key", 12),
        ("sides", 20),
        ("entries", 28),
        ("rays", 36),
        ("checksum", 40),
        ("offsets", payload + 4 * (sides / 2)),
        ("targets", payload + 4 * (sides + 1 + entries / 2)),
        ("weights", payload + 4 * (sides + 1 + entries + entries / 2)),
    ];
    let mut damaged: Vec<(String, Vec<u8>)> = Vec::new();
    for k in 0..8 {
        let at = good.len() * k / 8;
        damaged.push((format!("cut at {k}/8"), good[..at].to_vec()));
    }
    for (name, at) in [("sides", 20), ("entries", 28)] {
        let mut f = good.clone();
        f[at..at + 8].copy_from_slice(&(1u64 << 62).to_le_bytes());
        damaged.push((format!("{name} = 2^62"), f));
    }
    for (name, at) in sections {
        for bit in [0, 5] {
            let mut f = good.clone();
            f[at + bit % 4] ^= 1 << bit;
            damaged.push((format!("bit {bit} of {name} flipped"), f));
        }
    }
    let mut padded = good.clone();
    padded.resize(good.len() + (1 << 20), 0);
    damaged.push(("padded by 1 MiB".into(), padded));
    for (what, file) in damaged {
        let (ind, saved) = prepare_with(&s, &occluder, &settings, &file);
        let r = ind.report();
        assert!(!r.cached, "{what}: taken");
        assert!(
            r.cache_refused.is_some(),
            "{what}: refused without a reason"
        );
        assert!(
            ind.transfer() == fresh.transfer(),
            "{what}: another transfer"
        );
        assert!(
            ind.vertex_irradiance(&s.lights) == fresh_light,
            "{what}: another solution"
        );
        // Written back whole: the fresh file.
        assert!(saved == [good.clone()], "{what}: not re-cached whole");
    }
}
