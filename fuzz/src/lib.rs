//! The invariants the fuzz targets check after every successful read, shared by the targets in
//! `fuzz_targets/`, and the scene bundle format.
//!
//! A target that only calls a reader proves "no panic"; these checks make the fuzzer also find
//! inputs that are accepted but wrong: a distribution with a NaN or negative candela value or an
//! infinite flux, an LDT that is not square or holds a non-finite texel, a scene whose lights or
//! meshes would send NaN to the GPU. Each check panics with what it found, which libFuzzer
//! reports as a crash and saves the input.
//!
//! The scene target reads a *bundle*: the scene TOML followed by the files it names, each after
//! a line `#@file NAME` (see [`split_bundle`]; `cargo xtask fuzz` writes the seeds).
//!
//! [`cache`] and [`catalogue`] are the harnesses of the interreflection cache and catalogue
//! targets, which turn an input into a file starting from a valid one.

pub mod cache;
pub mod catalogue;

use gonio_ldt::Ldt;
use gonio_photometry::{Distribution, Summary};
use gonio_render::Scene;

/// Finite and non-negative: a candela value, a flux, an angle's magnitude.
fn ok(x: f64) -> bool {
    x.is_finite() && x >= 0.0
}

/// A distribution's grid, its interpolated intensities and its fluxes are finite and
/// non-negative.
pub fn check_distribution(d: &Distribution) {
    let (nh, nv) = (
        d.horizontal_angles_deg().len(),
        d.vertical_angles_deg().len(),
    );
    for (name, angles) in [
        ("horizontal", d.horizontal_angles_deg()),
        ("vertical", d.vertical_angles_deg()),
    ] {
        assert!(
            angles.iter().all(|a| a.is_finite()),
            "non-finite {name} angle in {angles:?}"
        );
    }
    for i in 0..nh {
        for k in 0..nv {
            let c = d.grid_candela(i, k);
            assert!(ok(c), "grid candela {c} at ({i}, {k})");
        }
    }
    // Directions all over the sphere, including the poles and the seam at φ = 0.
    for a in 0..=18 {
        let theta = f64::from(a) * std::f64::consts::PI / 18.0;
        for b in -1..=24 {
            let phi = f64::from(b) * std::f64::consts::TAU / 24.0;
            let i = d.intensity(theta, phi);
            assert!(ok(i), "intensity {i} at θ {theta}, φ {phi}");
        }
    }
    let flux = d.flux();
    assert!(ok(flux), "flux {flux}");
    let max = d.max_candela();
    assert!(ok(max), "max candela {max}");
    if let Some(down) = d.downward_flux() {
        assert!(ok(down), "downward flux {down}");
        // Cells straddling 90° are split by solid angle, so allow rounding.
        assert!(
            down <= flux * (1.0 + 1e-9) + 1e-9,
            "downward {down} > total {flux}"
        );
    }
    let (theta, phi) = d.max_direction();
    assert!(
        theta.is_finite() && phi.is_finite(),
        "max direction ({theta}, {phi})"
    );
}

/// Every number of a summary is finite; the angles are within 0–360°.
pub fn check_summary(s: &Summary) {
    assert!(ok(s.total_flux_lm), "summary flux {}", s.total_flux_lm);
    assert!(ok(s.max_candela), "summary max candela {}", s.max_candela);
    assert!(
        ok(s.nadir_candela),
        "summary nadir candela {}",
        s.nadir_candela
    );
    let (t, p) = s.max_direction_deg;
    assert!(
        t.is_finite() && p.is_finite(),
        "summary max direction ({t}, {p})"
    );
    for (name, v) in [
        ("downward fraction", s.downward_flux_fraction),
        ("lamp lumens", s.lamp_lumens),
        ("LOR", s.lor),
        ("input watts", s.input_watts),
        ("efficacy", s.efficacy_lm_per_w),
    ] {
        if let Some(v) = v {
            assert!(ok(v), "summary {name} {v}");
        }
    }
    if let Some(f) = s.downward_flux_fraction {
        assert!(f <= 1.0 + 1e-9, "downward fraction {f}");
    }
    for (name, pair) in [("beam", s.beam_angle_deg), ("field", s.field_angle_deg)] {
        for v in [pair.c0_c180, pair.c90_c270] {
            assert!(ok(v) && v <= 360.0, "{name} angle {v}");
        }
    }
}

/// A decoded LDT is square, within the size limits, finite and non-negative, with a finite
/// positive candela scale and a finite flux.
pub fn check_ldt(ldt: &Ldt) {
    let n = ldt.size();
    assert!(
        (gonio_ldt::MIN_SIZE..=gonio_ldt::MAX_SIZE).contains(&n),
        "size {n}"
    );
    assert_eq!(ldt.texels().len(), n as usize * n as usize, "not square");
    for (k, t) in ldt.texels().iter().enumerate() {
        assert!(
            t.iter().all(|&v| v.is_finite() && v >= 0.0),
            "texel {k} is {t:?}"
        );
    }
    let scale = ldt.meta.candela_scale;
    assert!(scale.is_finite() && scale > 0.0, "candela scale {scale}");
    if let Some(f) = ldt.meta.flux_lm {
        assert!(f.is_finite(), "metadata flux {f}");
    }
    let flux = ldt.flux();
    assert!(ok(flux), "LDT flux {flux}");
}

/// What a loaded scene hands the GPU is well formed: every index points at a vertex, every
/// light at an LDT, and the numbers that go into the light buffer are finite.
pub fn check_scene(scene: &Scene) {
    check_mesh(&scene.mesh);
    for light in &scene.lights {
        let index = light.ldt.expect("a loaded light has its LDT");
        assert!(index < scene.ldts.len(), "light LDT index {index}");
        let (s, o, p) = light.frame();
        for v in [s, o, p, light.position] {
            assert!(v.iter().all(|c| c.is_finite()), "light frame {v:?}");
        }
        assert!(ok(light.intensity), "light intensity {}", light.intensity);
        assert!(
            light.candela_scale.is_finite() && light.candela_scale >= 0.0,
            "candela scale {}",
            light.candela_scale
        );
    }
    for ldt in &scene.ldts {
        check_ldt(ldt);
    }
}

/// What every mesh a reader accepted must be: whole triangles, indices and materials in range,
/// finite materials.
pub fn check_mesh(mesh: &gonio_render::Mesh) {
    assert_eq!(mesh.indices.len() % 3, 0, "index count not a multiple of 3");
    assert!(
        mesh.indices
            .iter()
            .all(|&i| (i as usize) < mesh.vertices.len()),
        "index past the {} vertices",
        mesh.vertices.len()
    );
    assert!(
        mesh.vertices
            .iter()
            .all(|v| (v.material as usize) < mesh.materials.len().max(1)),
        "material index past the {} materials",
        mesh.materials.len()
    );
    for m in &mesh.materials {
        let all = m.kd.iter().chain(&m.ks).chain([&m.ns]);
        assert!(all.copied().all(f32::is_finite), "material {m:?}");
    }
    // Vertex positions are not checked here: NaN or huge OBJ coordinates are issue 15's
    // limits part (a clear error naming file and line), not a reader crash.
}

/// The line that starts each bundled file: `#@file NAME`, at the start of a line.
pub const FILE_MARK: &[u8] = b"\n#@file ";

/// Splits a scene bundle into the scene text and the files it carries (path, bytes).
///
/// Layout: the scene TOML, then for each file `\n#@file NAME\n` and its bytes. Anything before
/// the first mark is the scene; a mark without a line end names an empty file.
pub fn split_bundle(data: &[u8]) -> (&[u8], Vec<(&[u8], &[u8])>) {
    let mut parts = split_on(data, FILE_MARK);
    let scene = parts.remove(0);
    let files = parts
        .into_iter()
        .map(|part| match part.iter().position(|&b| b == b'\n') {
            Some(end) => (&part[..end], &part[end + 1..]),
            None => (part, &[][..]),
        })
        .collect();
    (scene, files)
}

fn split_on<'a>(mut data: &'a [u8], mark: &[u8]) -> Vec<&'a [u8]> {
    let mut out = Vec::new();
    while let Some(at) = data.windows(mark.len()).position(|w| w == mark) {
        out.push(&data[..at]);
        data = &data[at + mark.len()..];
    }
    out.push(data);
    out
}

/// Largest LDT side [`decode_and_check`] round-trips through OpenEXR.
pub const ROUND_TRIP_MAX_SIZE: u32 = 64;

/// Decodes `data` as an LDT in `format`; one that decodes must pass [`check_ldt`] and survive an
/// OpenEXR round trip (32-bit float, so every texel and the metadata come back exactly).
///
/// The round trip is only made up to [`ROUND_TRIP_MAX_SIZE`]: compressing a large image costs
/// more than decoding it, and the metadata (what the round trip is for) does not depend on size.
pub fn decode_and_check(data: &[u8], format: gonio_ldt::Format) {
    let Ok(ldt) = Ldt::decode(data, format) else {
        return;
    };
    check_ldt(&ldt);
    if ldt.size() > ROUND_TRIP_MAX_SIZE {
        return;
    }
    let exr = ldt
        .encode(gonio_ldt::Format::Exr)
        .unwrap_or_else(|e| panic!("a decoded LDT does not encode: {e}"));
    let again = Ldt::decode(&exr, gonio_ldt::Format::Exr)
        .unwrap_or_else(|e| panic!("our own OpenEXR does not decode: {e}"));
    assert_eq!(again.size(), ldt.size(), "size changed in the round trip");
    assert!(
        again.texels() == ldt.texels(),
        "texels changed in the round trip"
    );
    assert_eq!(
        again.meta.candela_scale, ldt.meta.candela_scale,
        "candela scale changed in the round trip"
    );
}
