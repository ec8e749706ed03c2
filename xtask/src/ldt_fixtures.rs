//! `cargo xtask ldt-fixtures`: the hand-painted Light Distribution Textures under
//! `fixtures/ldt/painted/` and the broken images under `fixtures/ldt/invalid/`.
//!
//! The painted ones are made the way a person would paint them in an image editor: shapes drawn
//! in image space (discs, spokes, sectors, hard edges without anti-aliasing), placed with the
//! layout rule that the centre is the main axis and the rim is θ = 180°. They are committed, and
//! this task makes them again byte for byte.

use std::f64::consts::PI;
use std::path::Path;

use anyhow::{Result, bail};
use gonio_files::write_if_changed as write;
use gonio_ldt::{Format, Ldt, Metadata, angles_from_st};

/// Paints an N×N image: `f(θ°, φ°)` per texel centre, 0 outside the disc.
fn paint(n: u32, f: impl Fn(f64, f64) -> [f32; 3]) -> Vec<[f32; 3]> {
    let mut out = Vec::with_capacity((n * n) as usize);
    for y in 0..n {
        for x in 0..n {
            let s = (f64::from(x) + 0.5) / f64::from(n);
            let t = (f64::from(y) + 0.5) / f64::from(n);
            let (theta, phi) = angles_from_st(s, t);
            if theta > PI {
                out.push([0.0; 3]);
            } else {
                out.push(f(theta.to_degrees(), phi.to_degrees()));
            }
        }
    }
    out
}

fn grey(v: f64) -> [f32; 3] {
    [v as f32; 3]
}

fn meta(candela: f64, what: &str) -> Metadata {
    Metadata {
        candela_scale: candela,
        source: Some(format!("painted by `cargo xtask ldt-fixtures`: {what}")),
        flux_lm: None,
    }
}

/// A soft spot: Gaussian fall-off, 1/e at 25°, 2000 cd on the axis.
fn soft_spot() -> Result<Ldt> {
    let tex = paint(256, |th, _| grey((-(th / 25.0).powi(2)).exp()));
    Ok(Ldt::new(256, tex, meta(2000.0, "soft spot"))?)
}

/// A hard-edged narrow spot: a flat disc to 8°, nothing outside, 25 000 cd.
fn narrow_spot() -> Result<Ldt> {
    let tex = paint(256, |th, _| grey(if th <= 8.0 { 1.0 } else { 0.0 }));
    Ok(Ldt::new(256, tex, meta(25000.0, "hard-edged narrow spot"))?)
}

/// A cookie with a five-pointed star: sharp spokes out to 45° on a dim 60° pool.
fn star_cookie() -> Vec<[f32; 3]> {
    paint(256, |th, ph| {
        let spoke = (0.5 + 0.5 * (5.0 * ph.to_radians()).cos()).powi(6);
        let reach = 12.0 + 33.0 * spoke;
        let v = if th <= reach {
            1.0
        } else if th <= 60.0 {
            0.08
        } else {
            0.0
        };
        grey(v)
    })
}

/// A coloured gobo: four coloured sectors (red, amber, green, blue) to 30° around a white core.
fn coloured_gobo() -> Result<Ldt> {
    let tex = paint(256, |th, ph| {
        if th <= 6.0 {
            return [1.0, 1.0, 1.0];
        }
        if th > 30.0 {
            return [0.0; 3];
        }
        let sector = (ph.rem_euclid(360.0) / 90.0) as u32;
        match sector {
            0 => [1.0, 0.05, 0.05],
            1 => [1.0, 0.55, 0.0],
            2 => [0.05, 0.9, 0.1],
            _ => [0.1, 0.2, 1.0],
        }
    });
    Ok(Ldt::new(256, tex, meta(3000.0, "coloured gobo"))?)
}

/// An asymmetric wall-washer: light thrown toward φ = 0 (O, the right of the image) between
/// 20° and 70°, peaking at 50°; a little spill backward.
fn wall_washer() -> Result<Ldt> {
    let tex = paint(256, |th, ph| {
        let ph = ph.to_radians();
        let forward = ph.cos().max(0.0).powi(2);
        let lobe = (-((th - 50.0) / 15.0).powi(2)).exp();
        grey(0.05 * (th <= 90.0) as u8 as f64 + 0.95 * forward * lobe)
    });
    Ok(Ldt::new(256, tex, meta(1500.0, "asymmetric wall-washer"))?)
}

/// A sketch as a person would draw it in a paint program: an 8-bit grey PNG, a bright disc with
/// a ring around it, brushed with a soft edge. sRGB-encoded as such tools save it.
fn sketch_png() -> Result<Vec<u8>> {
    let n = 128u32;
    let tex = paint(n, |th, _| {
        let core = 1.0 - ((th - 15.0) / 5.0).clamp(0.0, 1.0);
        let ring = (1.0 - ((th - 40.0).abs() / 4.0)).max(0.0) * 0.4;
        grey(core.max(ring))
    });
    let bytes: Vec<u8> = tex
        .iter()
        .map(|t| {
            let c = f64::from(t[0]);
            let e = if c <= 0.003_130_8 {
                12.92 * c
            } else {
                1.055 * c.powf(1.0 / 2.4) - 0.055
            };
            (e * 255.0).round() as u8
        })
        .collect();
    let mut out = Vec::new();
    image::ImageEncoder::write_image(
        image::codecs::png::PngEncoder::new(&mut out),
        &bytes,
        n,
        n,
        image::ExtendedColorType::L8,
    )?;
    Ok(out)
}

/// The star cookie written by the image crate alone, as an editor that knows nothing of LDTs
/// would save it: no `GONIO_*` header lines, so its candela scale defaults to 1.
fn plain_hdr(n: u32, tex: &[[f32; 3]]) -> Result<Vec<u8>> {
    let px: Vec<image::Rgb<f32>> = tex.iter().map(|&t| image::Rgb(t)).collect();
    let mut out = Vec::new();
    image::codecs::hdr::HdrEncoder::new(&mut out).encode(&px, n as usize, n as usize)?;
    Ok(out)
}

/// Broken images, each failing in one way a reader must report cleanly.
fn invalid() -> Result<Vec<(&'static str, Vec<u8>)>> {
    let small = Ldt::new(
        32,
        paint(32, |th, _| grey(1.0 - th / 180.0)),
        Metadata::default(),
    )?;
    let hdr = small.encode(Format::Hdr)?;
    let exr = small.encode(Format::Exr)?;
    let png = small.encode(Format::Png)?;
    let px = vec![image::Rgb([0.5f32; 3]); 32 * 16];
    let mut wide = Vec::new();
    image::codecs::hdr::HdrEncoder::new(&mut wide).encode(&px, 32, 16)?;
    let mut absurd =
        b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2000000000 +X 2000000000\n".to_vec();
    absurd.extend_from_slice(&[2, 2, 0, 16]);
    let mut wide_png = Vec::new();
    image::ImageEncoder::write_image(
        image::codecs::png::PngEncoder::new(&mut wide_png),
        &[128u8; 32 * 16],
        32,
        16,
        image::ExtendedColorType::L8,
    )?;
    let bad_scale = String::from_utf8_lossy(&hdr)
        .replace("GONIO_CANDELA_SCALE=1\n", "GONIO_CANDELA_SCALE=lots\n")
        .into_bytes();
    if bad_scale == hdr {
        bail!("the .hdr header has no GONIO_CANDELA_SCALE=1 line to break");
    }
    Ok(vec![
        ("non-square.hdr", wide),
        ("non-square.png", wide_png),
        ("absurd-size.hdr", absurd),
        ("truncated.hdr", hdr[..hdr.len() * 2 / 3].to_vec()),
        ("truncated.exr", exr[..exr.len() * 2 / 3].to_vec()),
        ("truncated.png", png[..png.len() / 2].to_vec()),
        ("bad-candela-scale.hdr", bad_scale),
        (
            "not-an-image.exr",
            b"this is a text file, not OpenEXR\n".to_vec(),
        ),
    ])
}

/// Every fixture: its path under the workspace root and its bytes.
fn all() -> Result<Vec<(String, Vec<u8>)>> {
    let mut out = vec![
        (
            "soft-spot.hdr".to_owned(),
            soft_spot()?.encode(Format::Hdr)?,
        ),
        (
            "narrow-spot.exr".to_owned(),
            narrow_spot()?.encode(Format::Exr)?,
        ),
        (
            "star-cookie.hdr".to_owned(),
            plain_hdr(256, &star_cookie())?,
        ),
        (
            "coloured-gobo.exr".to_owned(),
            coloured_gobo()?.encode(Format::Exr)?,
        ),
        (
            "wall-washer.hdr".to_owned(),
            wall_washer()?.encode(Format::Hdr)?,
        ),
        ("sketch.png".to_owned(), sketch_png()?),
    ]
    .into_iter()
    .map(|(name, bytes)| (format!("fixtures/ldt/painted/{name}"), bytes))
    .collect::<Vec<_>>();
    for (name, bytes) in invalid()? {
        out.push((format!("fixtures/ldt/invalid/{name}"), bytes));
    }
    Ok(out)
}

/// Writes every fixture.
pub fn run(root: &Path, args: &[String]) -> Result<()> {
    if let Some(arg) = args.first() {
        bail!("`cargo xtask ldt-fixtures` takes no arguments, got `{arg}`");
    }
    let files = all()?;
    for (rel, bytes) in &files {
        write(&root.join(rel), bytes)?;
    }
    println!(
        "ldt-fixtures: {} files under fixtures/ldt/painted and fixtures/ldt/invalid",
        files.len()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The committed fixtures are exactly what this task paints: they can be made again.
    #[test]
    fn committed_fixtures_are_reproducible() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        for (rel, bytes) in all().unwrap() {
            let on_disk = std::fs::read(root.join(&rel)).unwrap_or_else(|e| panic!("{rel}: {e}"));
            assert!(
                on_disk == bytes,
                "{rel} differs from what `cargo xtask ldt-fixtures` paints"
            );
        }
    }
}
