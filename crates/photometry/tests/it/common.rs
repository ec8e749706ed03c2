//! Helpers shared by the photometry integration tests: fixture paths and hand-made files.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// `fixtures/ies` at the workspace root.
pub fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/ies")
}

/// `fixtures/eulumdat` at the workspace root.
pub fn eulumdat_fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/eulumdat")
}

/// Every `.ies` file under `dir`, recursively, sorted.
pub fn ies_files(dir: &Path) -> Vec<PathBuf> {
    files_with(dir, "ies")
}

/// Every `.ldt` file under `dir`, recursively, sorted.
pub fn ldt_files(dir: &Path) -> Vec<PathBuf> {
    files_with(dir, "ldt")
}

pub use gonio_testkit::files_with;

/// An LM-63-2002 type C file with the given angles (degrees) and `f(h, v)` candela.
pub fn type_c(vertical: &[f64], horizontal: &[f64], f: impl Fn(f64, f64) -> f64) -> String {
    let mut s = format!(
        "IESNA:LM-63-2002\n[TEST] hand-made\nTILT=NONE\n1 -1 1 {} {} 1 2 0 0 0\n1 1 0\n",
        vertical.len(),
        horizontal.len()
    );
    let join = |xs: &mut dyn Iterator<Item = f64>| {
        xs.map(|x| format!("{x}")).collect::<Vec<_>>().join(" ")
    };
    s += &join(&mut vertical.iter().copied());
    s += "\n";
    s += &join(&mut horizontal.iter().copied());
    s += "\n";
    for &h in horizontal {
        s += &join(&mut vertical.iter().map(|&v| f(h, v)));
        s += "\n";
    }
    s
}

/// `n + 1` evenly spaced angles from `a` to `b` degrees.
pub fn steps(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|k| a + (b - a) * k as f64 / n as f64).collect()
}

/// Flux by a fine midpoint quadrature of `intensity` over the sphere: an integration
/// independent of the zonal sum (it only uses the interpolated intensity).
pub fn quadrature_flux(intensity: impl Fn(f64, f64) -> f64, n_theta: usize, n_phi: usize) -> f64 {
    use std::f64::consts::{PI, TAU};
    let (dt, dp) = (PI / n_theta as f64, TAU / n_phi as f64);
    let mut total = 0.0;
    for i in 0..n_theta {
        let t = (i as f64 + 0.5) * dt;
        // Exact solid angle of the band, so the only approximation is the intensity's mean.
        let band = (i as f64 * dt).cos() - ((i + 1) as f64 * dt).cos();
        let mut ring = 0.0;
        for j in 0..n_phi {
            ring += intensity(t, (j as f64 + 0.5) * dp);
        }
        total += ring * dp * band;
    }
    total
}
