//! What gonio's test suites share, written once: the repository's fixtures, the sorted names in
//! a folder, corpus walks, relative differences, OBJ quads for scenes built in memory, the per-pixel check of
//! a rendered frame against independent values, glTF files written by hand ([`gltf`]), and (feature `render`) a renderer on the
//! adapter CI uses and the floor point each pixel sees from the documented camera model.
//!
//! It exists because the same helpers had been copied into the tests of gonio-photometry,
//! gonio-ldt, gonio-render, gonio-calc, gonio-cli, gonio-files, gonio-golden and the end-to-end
//! `tests/` crate. It is a
//! dev-dependency only (`publish = false`): nothing in a library or binary may use it. It holds
//! no expectations: the values a test compares against stay in that test.

use std::path::{Path, PathBuf};

pub mod gltf;
#[cfg(feature = "render")]
mod render;
#[cfg(feature = "render")]
pub use render::{FloorHit, floor_hits, floor_point, lux_samples, renderer, renderer_with};

/// The repository root (the checkout the tests were built from).
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The bytes of a file of the repository, such as `fixtures/ies/valid/…`; panics naming it.
pub fn fixture(path: &str) -> Vec<u8> {
    let p = repo().join(path);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The names of the entries in `dir`, sorted (a test of an atomic write sees any temporary file
/// left among them).
pub fn file_names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Every file under `dir`, recursively, whose extension is `ext` in any case, sorted (the
/// corpus walks of the parser tests and benches).
pub fn files_with(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display())) {
            let p = entry.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|e| e.eq_ignore_ascii_case(ext)) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Relative difference |a − b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// IEC 61966-2-1's decoding of an 8-bit sRGB value to linear light, written here from the
/// standard (not gonio's own decoder): the independent expectation of texture tests.
pub fn srgb_by_hand(v: u8) -> f64 {
    let c = f64::from(v) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// An LM-63-2002 file of a Lambertian luminaire (I = 1000 cd · cos θ below, nothing above,
/// every 5°) whose photometric line states the luminous opening `width length height`
/// (metres, LM-63's signs): the distribution whose area-source closed forms are known.
pub fn lambertian_ies(width: f64, length: f64, height: f64) -> String {
    let angles: Vec<String> = (0..=36).map(|k| format!("{}", 5 * k)).collect();
    let values: Vec<String> = (0..=36)
        .map(|k| {
            let c = (5.0 * k as f64).to_radians().cos().max(0.0) * 1000.0;
            format!("{c:.4}")
        })
        .collect();
    format!(
        "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 37 1 1 2 {width} {length} {height}\n1 1 0\n{}\n0\n{}\n",
        angles.join(" "),
        values.join(" ")
    )
}

/// An OBJ quad with corners `a`, `a + u`, `a + u + v`, `a + v` (its normal is u × v).
pub fn quad_obj(a: [f64; 3], u: [f64; 3], v: [f64; 3]) -> String {
    let p = |s: f64, t: f64| [0, 1, 2].map(|k| a[k] + s * u[k] + t * v[k]);
    let mut text = String::new();
    for c in [p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)] {
        text += &format!("v {} {} {}\n", c[0], c[1], c[2]);
    }
    text + "f 1 2 3 4\n"
}

/// One pixel of a rendered frame: the illuminance (lux) the GPU read back there and the `K`
/// values, each computed independently of the renderer, that it is held to.
#[derive(Clone, Copy, Debug)]
pub struct Sample<const K: usize> {
    /// Column and row.
    pub pixel: (u32, u32),
    /// The value read back from the GPU.
    pub gpu: f64,
    /// The independent values, in the order of the checks.
    pub want: [f64; K],
}

/// What [`assert_close_where_lit`] compared.
#[derive(Clone, Copy, Debug)]
pub struct Compared<const K: usize> {
    /// How many pixels were lit enough to compare.
    pub checked: usize,
    /// The largest relative difference seen against each reference.
    pub worst: [f64; K],
    /// The maximum of the first reference over all samples.
    pub max: f64,
}

/// Holds every sample whose first reference is at least `fraction` of that reference's maximum
/// within a relative `tolerance` of each reference: `checks[k] = (name, tolerance)` for
/// `want[k]`, the name used in the failure message. Below the threshold a relative error of a
/// tiny value says nothing, so those pixels are left to the caller. The caller asserts how many
/// pixels must have been compared.
#[track_caller]
pub fn assert_close_where_lit<const K: usize>(
    samples: &[Sample<K>],
    fraction: f64,
    checks: [(&str, f64); K],
) -> Compared<K> {
    let max = samples.iter().map(|s| s.want[0]).fold(0.0, f64::max);
    let mut compared = Compared {
        checked: 0,
        worst: [0.0; K],
        max,
    };
    for s in samples.iter().filter(|s| s.want[0] >= fraction * max) {
        compared.checked += 1;
        for (k, (name, tolerance)) in checks.iter().enumerate() {
            let (gpu, want) = (s.gpu, s.want[k]);
            let (i, j) = s.pixel;
            let r = rel(gpu, want);
            compared.worst[k] = compared.worst[k].max(r);
            assert!(
                r <= *tolerance,
                "pixel ({i}, {j}): GPU {gpu:.3} lx, {name} {want:.3} lx"
            );
        }
    }
    compared
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_quad_has_its_four_corners_in_order() {
        let text = quad_obj([1.0, 0.0, 2.0], [2.0, 0.0, 0.0], [0.0, 0.0, -4.0]);
        assert_eq!(text, "v 1 0 2\nv 3 0 2\nv 3 0 -2\nv 1 0 -2\nf 1 2 3 4\n");
    }

    #[test]
    fn only_lit_samples_are_compared_and_a_far_one_fails() {
        let s = |gpu: f64, a: f64, b: f64| Sample {
            pixel: (0, 0),
            gpu,
            want: [a, b],
        };
        // 100 is the maximum; 4 is under 5 % of it, so its 50 % error is not looked at.
        let ok = [
            s(101.0, 100.0, 100.5),
            s(6.0, 4.0, 6.0),
            s(50.5, 50.0, 50.0),
        ];
        let c = assert_close_where_lit(&ok, 0.05, [("a", 0.02), ("b", 0.02)]);
        assert_eq!(c.checked, 2);
        assert_eq!(c.max, 100.0);
        assert!((c.worst[0] - 0.01).abs() < 1e-12, "{:?}", c.worst);
        let bad = [s(100.0, 100.0, 100.0), s(60.0, 50.0, 60.0)];
        let failed = std::panic::catch_unwind(|| {
            assert_close_where_lit(&bad, 0.05, [("a", 0.02), ("b", 0.02)])
        });
        assert!(failed.is_err());
    }
}
