//! The whole bake, checked against the photometry for every IES file in
//! `fixtures/ies/valid/` (copied from the shared corpus): bake at 512², write `.hdr` and `.exr`,
//! read them back, then
//! - the CPU sampler agrees with `Distribution::intensity` within 1.5 % at 1,000 random
//!   directions away from steep gradients (RGBE precision plus bilinear filtering), and on the
//!   axis;
//! - the flux integrated from the texture agrees with the photometry's zonal flux within 1 %.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use gonio_ldt::{BakeOptions, Format, Ldt};
use gonio_photometry::Distribution;

fn ies_files() -> Vec<PathBuf> {
    gonio_testkit::files_with(&gonio_testkit::repo().join("fixtures/ies/valid"), "ies")
}

/// Below this fraction of the peak, "1.5 %" is taken of this fraction of the peak instead of the
/// value itself: a relative error of a near-zero intensity says nothing about the bake.
const FLOOR: f64 = 1e-3;

/// Whether the photometry varies by more than 3 % (of the local value, or of `FLOOR` of the
/// peak where the value is tiny) within two texels of (θ, φ): there bilinear filtering of texel means
/// cannot be held to 1.5 %, so such directions are not sampled.
fn steep(dist: &Distribution, theta: f64, phi: f64, n: u32, peak: f64) -> bool {
    let centre = dist.intensity(theta, phi);
    let floor = centre.max(FLOOR * peak);
    let step = 2.0 * 2.0 * PI / f64::from(n); // two texels of θ
    let (s, t) = gonio_ldt::st_from_angles(theta, phi);
    for k in 0..8 {
        let a = f64::from(k) * PI / 4.0;
        let (th, ph) = gonio_ldt::angles_from_st(
            s + step / (2.0 * PI) * a.cos(),
            t + step / (2.0 * PI) * a.sin(),
        );
        if th > PI {
            return true;
        }
        if (dist.intensity(th, ph) - centre).abs() > 0.03 * floor {
            return true;
        }
    }
    false
}

fn check(path: &Path, dist: &Distribution, ldt: &Ldt, what: &str) -> usize {
    let name = format!("{} ({what})", path.display());
    let peak = dist.max_candela();
    let n = ldt.size();
    let mut rng = fastrand::Rng::with_seed(0x9e37_79b9_7f4a_7c15);
    let mut compared = 0;
    for _ in 0..1000 {
        // Uniform on the sphere.
        let theta = (1.0 - 2.0 * rng.f64()).clamp(-1.0, 1.0).acos();
        let phi = 2.0 * PI * rng.f64();
        if steep(dist, theta, phi, n, peak) {
            continue;
        }
        let want = dist.intensity(theta, phi);
        let got = ldt.intensity_angles(theta, phi);
        assert!(
            (got - want).abs() <= 0.015 * want.max(FLOOR * peak),
            "{name}: θ {:.2}° φ {:.2}°: LDT {got} cd, photometry {want} cd, peak {peak} cd",
            theta.to_degrees(),
            phi.to_degrees()
        );
        compared += 1;
    }
    // At the centre of the centre texel (N/2, N/2), 0.25·√2 texels from the axis, steep or
    // not: the sampler returns the texel itself there, the mean of the intensity over it.
    let c = (f64::from(n / 2) + 0.5) / f64::from(n);
    let (theta, phi) = gonio_ldt::angles_from_st(c, c);
    let want = dist.intensity(theta, phi);
    let got = ldt.intensity_angles(theta, phi);
    assert_eq!(
        ldt.sample_st(c as f32, c as f32),
        ldt.texel(n / 2, n / 2),
        "{name}: the sampler at a texel centre is that texel"
    );
    assert!(
        (got - want).abs() <= 0.015 * want.max(FLOOR * peak),
        "{name}: at the centre texel LDT {got} cd, photometry {want} cd"
    );
    // On the axis itself (a corner of four texels) where the distribution is smooth there; a
    // distribution that peaks in a cone on the axis is lowered by the four texels' mean.
    if !steep(dist, 0.0, 0.0, n, peak) {
        let axis = dist.intensity(0.0, 0.0);
        let got = ldt.intensity_angles(0.0, 0.0);
        assert!(
            (got - axis).abs() <= 0.015 * axis.max(FLOOR * peak),
            "{name}: on the axis LDT {got} cd, photometry {axis} cd"
        );
    }
    // The texture's flux must equal the integral of the intensity it was baked from (an
    // independent brute-force quadrature of `intensity`) within 0.1 %, and the photometry's
    // zonal flux within 1 %, unless the zonal method itself departs from that integral: it
    // averages cell corners, which on a coarse grid (22.5° steps) is several per cent off.
    let got = ldt.flux();
    let fine = fine_flux(dist);
    assert!(
        (got / fine - 1.0).abs() < 1e-3,
        "{name}: flux from the texture {got} lm, quadrature of the intensity {fine} lm"
    );
    let zonal = dist.flux();
    let zonal_off = (zonal / fine - 1.0).abs();
    assert!(
        (got / zonal - 1.0).abs() < 0.01 || zonal_off > 0.009,
        "{name}: flux from the texture {got} lm, photometry {zonal} lm"
    );
    compared
}

/// The flux of `intensity` by brute force: midpoint rule on a 1000 × 720 (θ, φ) grid.
fn fine_flux(dist: &Distribution) -> f64 {
    let (nt, np) = (1000, 720);
    let (dt, dp) = (PI / nt as f64, 2.0 * PI / np as f64);
    let mut sum = 0.0;
    for i in 0..nt {
        let theta = (i as f64 + 0.5) * dt;
        let w = theta.sin() * dt * dp;
        for j in 0..np {
            sum += dist.intensity(theta, (j as f64 + 0.5) * dp) * w;
        }
    }
    sum
}

#[test]
fn every_corpus_file_round_trips_through_hdr_and_exr() {
    let files = ies_files();
    assert!(files.len() >= 20, "only {} IES fixtures found", files.len());
    let mut baked = 0;
    let mut seen = std::collections::HashSet::new();
    for path in &files {
        let bytes = std::fs::read(path).unwrap();
        // The corpus holds byte-identical copies from different repositories; bake each once.
        if !seen.insert(bytes.clone()) {
            continue;
        }
        let Ok(file) = gonio_photometry::parse(&bytes) else {
            continue; // valid/ holds files that parse; a stray one is the parser's test's business
        };
        let dist = Distribution::from_ies(&file);
        if dist.max_candela() <= 0.0 {
            continue;
        }
        let opts = BakeOptions {
            size: 512,
            samples: 4,
            source: path.file_name().map(|n| n.to_string_lossy().into_owned()),
        };
        let ldt = Ldt::bake(&dist, &opts);
        assert_eq!(ldt.meta.flux_lm, Some(dist.flux()));
        let mut compared = 0;
        for format in [Format::Hdr, Format::Exr] {
            let back = Ldt::decode(&ldt.encode(format).unwrap(), format).unwrap();
            assert_eq!(back.meta, ldt.meta, "{}", path.display());
            compared = check(path, &dist, &back, format.extension());
        }
        // The gradient filter must leave most of the sphere to compare, or the test says little.
        assert!(
            compared >= 100,
            "{}: only {compared} of 1000 directions were smooth enough to compare",
            path.display()
        );
        baked += 1;
    }
    assert!(baked >= 15, "only {baked} distinct corpus files baked");
}
