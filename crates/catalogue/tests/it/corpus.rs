//! Every real fixture file, painted back: baked to a 128² LDT turned about its axis, blurred,
//! given noise, scaled and saved as an 8-bit PNG, finds its own luminaire first among all of
//! them, with the rotation and scale that were applied.

use std::f64::consts::PI;

use gonio_catalogue::descriptor::PHI_SAMPLES;
use gonio_catalogue::{SearchOptions, describe, query_shape};
use gonio_ldt::{BakeOptions, Ldt, luminance};
use gonio_photometry::{Distribution, read};

use crate::common::{catalogue_of, real_files};

fn linear_to_srgb(c: f64) -> f64 {
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// The painted query: `dist` turned by `alpha` about S, baked at 128², blurred by a 3×3
/// binomial kernel, with 5 % multiplicative and ±0.002 additive noise, times `factor`, as an
/// 8-bit grey sRGB PNG. Returns the PNG and the candela of a PNG value of 1.0 relative to the
/// original (so the expected scale).
fn paint(dist: &Distribution, alpha: f64, factor: f64, rng: &mut fastrand::Rng) -> (Vec<u8>, f64) {
    let opts = BakeOptions {
        size: 128,
        samples: 2,
        source: None,
    };
    let ldt = Ldt::bake_fn(|t, p| dist.intensity(t, p - alpha), &opts);
    let n = ldt.size() as usize;
    let y: Vec<f64> = ldt
        .texels()
        .iter()
        .map(|&t| f64::from(luminance(t)))
        .collect();
    let blur = |v: &[f64], dx: usize, dy: usize| -> Vec<f64> {
        let mut out = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..n {
                let at = |di: isize| {
                    let (x, yy) = (i as isize + di * dx as isize, j as isize + di * dy as isize);
                    let (x, yy) = (x.clamp(0, n as isize - 1), yy.clamp(0, n as isize - 1));
                    v[yy as usize * n + x as usize]
                };
                out[j * n + i] = 0.25 * at(-1) + 0.5 * at(0) + 0.25 * at(1);
            }
        }
        out
    };
    let y = blur(&blur(&y, 1, 0), 0, 1);
    let pixels: Vec<u8> = y
        .iter()
        .map(|&v| {
            let noisy =
                v * (1.0 + 0.05 * (2.0 * rng.f64() - 1.0)) + 0.002 * (2.0 * rng.f64() - 1.0);
            let v = (noisy * factor).clamp(0.0, 1.0);
            (linear_to_srgb(v) * 255.0).round() as u8
        })
        .collect();
    let mut png = Vec::new();
    image::ImageEncoder::write_image(
        image::codecs::png::PngEncoder::new(&mut png),
        &pixels,
        n as u32,
        n as u32,
        image::ExtendedColorType::L8,
    )
    .unwrap();
    (png, factor / ldt.meta.candela_scale)
}

/// Relative L2 difference between `dist` and itself turned by `delta`, on a grid: whether the
/// luminaire looks the same turned by `delta` (its own symmetry), computed from the photometry.
fn turned_difference(dist: &Distribution, delta: f64) -> f64 {
    let (mut diff, mut norm) = (0.0, 0.0);
    for i in 0..90 {
        let t = (i as f64 + 0.5) * PI / 90.0;
        let w = t.sin();
        for j in 0..180 {
            let p = j as f64 * 2.0 * PI / 180.0;
            let a = dist.intensity(t, p);
            let b = dist.intensity(t, p - delta);
            diff += w * (a - b).powi(2);
            norm += w * a * a;
        }
    }
    (diff / norm.max(1e-300)).sqrt()
}

#[test]
fn every_real_file_painted_back_finds_itself_first() {
    let files = real_files();
    let dir = tempfile::tempdir().unwrap();
    let cat = catalogue_of(dir.path(), &files);
    // Identical files (the corpus has copies in two folders) share their rows.
    let contents: std::collections::BTreeSet<&[u8]> =
        files.iter().map(|(_, b)| b.as_slice()).collect();
    assert!(contents.len() < files.len());
    assert!(cat.len().unwrap() >= contents.len());
    let mut rng = fastrand::Rng::with_seed(22);
    let step = 360.0 / PHI_SAMPLES as f64;
    let (mut strict_rotations, mut worst_rotation, mut worst_scale) = (0, 0.0f64, 0.0f64);
    for (name, bytes) in &files {
        let dist = read(bytes).unwrap().distribution();
        let own = &describe(bytes).unwrap()[0];
        let alpha = rng.f64() * 2.0 * PI;
        let factor = 0.3 + 0.65 * rng.f64();
        let (png, candela_of_one) = paint(&dist, alpha, factor, &mut rng);
        let query = query_shape(&png).unwrap();
        let (hits, _) = cat
            .search(
                &query,
                &SearchOptions {
                    n: 3,
                    ..SearchOptions::default()
                },
            )
            .unwrap();
        let first = &hits[0];
        // Several fixtures share one shape (the same measurement with other metadata, lamp
        // sets): any of them is the right answer, the original's own stored shape decides.
        let same_shape = own.shape.compare(&cat.shape(first.id).unwrap(), false);
        assert!(
            first.paths.contains(name) || same_shape.distance < 2e-3 * own.shape.norm2().sqrt(),
            "{name}: first hit {} ({:?}); next {:?}",
            first.path,
            first.distance,
            hits.iter()
                .skip(1)
                .map(|h| (&h.path, h.distance))
                .collect::<Vec<_>>()
        );
        // Scale: a PNG value of 1.0 is `candela_of_one` of the original's candela; a hit of
        // the same shape with other lumens needs that times their ratio.
        let expected = candela_of_one * own.lumens / first.lumens;
        let scale_err = (first.scale / expected - 1.0).abs();
        worst_scale = worst_scale.max(scale_err);
        assert!(
            scale_err < 0.02,
            "{name}: scale {} vs {expected}",
            first.scale
        );
        // Rotation: within one azimuth step of what was applied, unless the luminaire looks
        // the same turned by the difference (its own symmetry) or has no azimuthal structure.
        // A hit of the same shape may itself be the original turned (the same measurement
        // written about another plane): the query is then the hit turned by both.
        let applied = alpha.to_degrees()
            + if first.paths.contains(name) {
                0.0
            } else {
                same_shape.rotation.map_or(0.0, f64::to_degrees)
            };
        match first.rotation_deg {
            Some(r) => {
                let err = ((r - applied + 540.0).rem_euclid(360.0) - 180.0).abs();
                if err <= step {
                    strict_rotations += 1;
                    worst_rotation = worst_rotation.max(err);
                } else {
                    let sym = turned_difference(&dist, (r - applied).to_radians());
                    assert!(
                        sym < 0.05,
                        "{name}: rotation {r:.1}° for {applied:.1}° ({sym})"
                    );
                }
            }
            None => {
                for d in [30.0f64, 90.0, 137.0] {
                    let sym = turned_difference(&dist, d.to_radians());
                    assert!(
                        sym < 0.05,
                        "{name}: no rotation reported, but it is asymmetric"
                    );
                }
            }
        }
    }
    // What the run saw, for the report (shown with --nocapture).
    #[allow(clippy::print_stderr)]
    {
        eprintln!(
            "{} files: {strict_rotations} rotations within a step (worst {worst_rotation:.2}°), \
         worst scale error {:.2} %",
            files.len(),
            100.0 * worst_scale
        );
    }
    assert!(strict_rotations >= 10, "{strict_rotations}");
}
