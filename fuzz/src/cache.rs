//! The interreflection cache target's harness: a small fixed scene (a closed 1 m box, 0.5 m
//! patches, 16 rays a side), its fresh transfer, and the bytes a run hands
//! `Indirect::prepare` as "the cached file".
//!
//! An input's first byte picks how the rest becomes a file, so the fuzzer reaches past the
//! magic, key and checksum without having to guess them:
//! - `0`: the rest as it is;
//! - `1`: the rest as the payload (cut or padded to a whole one), under a header with the right magic, version, key, counts
//!   and checksum (what the row, index and weight checks see);
//! - anything else: the fresh file, edited by the rest taken as (offset, xor) byte pairs and
//!   a final length (every truncation and every bit of every section).

use std::sync::OnceLock;

use gonio_radiosity::{Cache, Indirect, Settings, Stage, cache_key, max_cache_bytes};
use gonio_raycast::Occluder;
use gonio_render::{MemoryAssets, Scene};

/// The fixed scene, its occluder, settings, key and fresh solution.
pub struct Fixed {
    /// The box.
    pub scene: Scene,
    /// Its BVH.
    pub occluder: Occluder,
    /// 0.5 m patches, 16 rays a side.
    pub settings: Settings,
    /// The transfer's cache key.
    pub key: u64,
    /// The solution with no cache.
    pub fresh: Indirect,
    /// The fresh transfer's bytes.
    pub bytes: Vec<u8>,
}

/// The fixed scene, built once per process.
pub fn fixed() -> &'static Fixed {
    static FIXED: OnceLock<Fixed> = OnceLock::new();
    FIXED.get_or_init(|| {
        let obj = "mtllib m.mtl\nusemtl m\n\
                   v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nv 0 1 0\nv 1 1 0\nv 1 1 1\nv 0 1 1\n\
                   f 1 2 3 4\nf 5 8 7 6\nf 1 4 8 5\nf 2 6 7 3\nf 1 5 6 2\nf 4 3 7 8\n";
        let ies = "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 3 1 1 2 0 0 0\n1 1 0\n0 90 180\n0\n\
                   100 100 100\n";
        let toml = "[camera]\nposition = [0.5, 0.5, 3.0]\nlook_at = [0.5, 0.5, 0.5]\n\n\
                    [[model]]\npath = \"m.obj\"\n\n[[light]]\nies = \"l.ies\"\n\
                    position = [0.5, 0.9, 0.5]\naim = [0.0, -1.0, 0.0]\n";
        let mut assets = MemoryAssets::new();
        assets.insert("m.obj", obj.as_bytes());
        assets.insert("m.mtl", &b"newmtl m\nKd 0.6 0.6 0.6\n"[..]);
        assets.insert("l.ies", ies.as_bytes());
        let scene = Scene::load(toml, "scene.toml", &assets).expect("the fuzz scene loads");
        let occluder = Occluder::new(&scene.mesh);
        let settings = Settings::for_mesh(&scene.mesh, Some(0.5), None, Some(16))
            .expect("the fuzz settings are valid");
        let key = cache_key(&scene.mesh, &settings);
        let fresh = Indirect::prepare(&scene, &occluder, settings.clone(), None, &|_: Stage| {})
            .expect("the fuzz scene prepares");
        let bytes = fresh.transfer().to_bytes(key);
        Fixed {
            scene,
            occluder,
            settings,
            key,
            fresh,
            bytes,
        }
    })
}

/// 64-bit FNV-1a, as the cache's checksum (of everything but the checksum field).
fn fnv(parts: &[&[u8]]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for part in parts {
        for &b in *part {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

/// The file an input stands for (see the module doc).
pub fn file_of(data: &[u8]) -> Vec<u8> {
    let f = fixed();
    let Some((&mode, rest)) = data.split_first() else {
        return Vec::new();
    };
    match mode {
        0 => rest.to_vec(),
        1 => {
            // The rest cut or padded with zeros to a whole payload: the row offsets, then
            // as many (target, weight) pairs as it holds.
            let sides = f.fresh.transfer().sides();
            let entries = (rest.len() / 4).saturating_sub(sides + 1) / 2;
            let mut payload = rest.to_vec();
            payload.resize(4 * (sides + 1 + 2 * entries), 0);
            let mut out = f.bytes[..40].to_vec();
            out[28..36].copy_from_slice(&(entries as u64).to_le_bytes());
            let sum = fnv(&[&out, &payload]);
            out.extend(sum.to_le_bytes());
            out.extend(payload);
            out
        }
        _ => {
            let mut out = f.bytes.clone();
            let mut pairs = rest.chunks_exact(3);
            for p in &mut pairs {
                let at = usize::from(u16::from_le_bytes([p[0], p[1]]));
                if let Some(b) = out.get_mut(at % f.bytes.len()) {
                    *b ^= p[2];
                }
            }
            if let [a, b] = pairs.remainder() {
                out.truncate(usize::from(u16::from_le_bytes([*a, *b])));
            }
            out
        }
    }
}

/// Prepares the fixed scene with `file` as its cached transfer and checks the outcome: a file
/// taken is exactly what the transfer writes back (so nothing was guessed or repaired), one
/// refused says why and gives the fresh solution bit for bit.
pub fn check_cache(file: &[u8]) {
    let f = fixed();
    let limit = max_cache_bytes(f.fresh.patches(), f.settings.rays_per_patch);
    let load = |_: &str, max: u64| -> Option<Vec<u8>> {
        assert_eq!(max, limit, "the read limit is the scene's");
        Some(file[..file.len().min(max as usize + 1)].to_vec())
    };
    let save = |_: &str, _: &[u8]| Ok(());
    let cache = Cache {
        load: &load,
        save: &save,
    };
    let ind = Indirect::prepare(
        &f.scene,
        &f.occluder,
        f.settings.clone(),
        Some(&cache),
        &|_: Stage| {},
    )
    .expect("a cached file never fails a preparation");
    let r = ind.report();
    if r.cached {
        assert!(r.cache_refused.is_none());
        assert_eq!(
            ind.transfer().to_bytes(f.key),
            file,
            "a transfer taken from the cache writes back other bytes"
        );
        for s in ind.vertex_irradiance(&f.scene.lights) {
            assert!(
                s.iter().all(|v| v.is_finite() && *v >= 0.0),
                "irradiance {s:?} from a cached transfer"
            );
        }
    } else {
        assert!(r.cache_refused.is_some(), "refused without a reason");
        assert!(
            ind.transfer() == f.fresh.transfer(),
            "a refused cache left another transfer"
        );
        assert!(
            ind.vertex_irradiance(&f.scene.lights) == f.fresh.vertex_irradiance(&f.scene.lights),
            "a refused cache left another solution"
        );
    }
}
