//! Interoperability: ImageMagick (`convert`, Debian packages `imagemagick` and
//! `libmagickcore-6.q16-6-extra` for OpenEXR; `.ci/run` installs both) reads the `.hdr` and
//! `.exr` files we write back to the values we wrote, within RGBE precision.
//!
//! ImageMagick dumps each image as a float PFM, which this test parses itself. Debian's
//! ImageMagick is a Q16 (not HDRI) build and clamps to [0, 1], which is exactly the range a baked
//! LDT is normalised to, so the test image stays in it.

use std::path::Path;
use std::process::Command;

use gonio_ldt::{BakeOptions, Format, Ldt, Metadata};

/// `magick` (ImageMagick 7) or `convert` (ImageMagick 6), whichever is installed.
fn imagemagick() -> &'static str {
    for exe in ["magick", "convert"] {
        if Command::new(exe).arg("-version").output().is_ok_and(|o| {
            o.status.success() && String::from_utf8_lossy(&o.stdout).contains("ImageMagick")
        }) {
            return exe;
        }
    }
    panic!(
        "ImageMagick is needed for this test: apt-get install -y imagemagick \
         libmagickcore-6.q16-6-extra (as .ci/run does)"
    );
}

/// Parses a PFM (`PF` colour or `Pf` grey; the sign of the scale gives the byte order; rows
/// bottom to top) into top-to-bottom RGB rows.
fn parse_pfm(bytes: &[u8]) -> (usize, usize, Vec<[f32; 3]>) {
    let mut fields = Vec::new();
    let mut pos = 0;
    while fields.len() < 4 {
        while bytes[pos].is_ascii_whitespace() {
            pos += 1;
        }
        let start = pos;
        while !bytes[pos].is_ascii_whitespace() {
            pos += 1;
        }
        fields.push(std::str::from_utf8(&bytes[start..pos]).unwrap().to_owned());
    }
    pos += 1; // the single whitespace byte after the scale
    let channels = match fields[0].as_str() {
        "PF" => 3,
        "Pf" => 1,
        other => panic!("not a PFM: {other}"),
    };
    let w: usize = fields[1].parse().unwrap();
    let h: usize = fields[2].parse().unwrap();
    let little = fields[3].parse::<f32>().unwrap() < 0.0;
    let data = &bytes[pos..];
    assert_eq!(data.len(), w * h * channels * 4, "PFM size");
    let value = |i: usize| {
        let b = [
            data[4 * i],
            data[4 * i + 1],
            data[4 * i + 2],
            data[4 * i + 3],
        ];
        if little {
            f32::from_le_bytes(b)
        } else {
            f32::from_be_bytes(b)
        }
    };
    let mut out = vec![[0.0; 3]; w * h];
    for row in 0..h {
        for x in 0..w {
            let i = ((h - 1 - row) * w + x) * channels;
            out[row * w + x] = if channels == 3 {
                [value(i), value(i + 1), value(i + 2)]
            } else {
                [value(i); 3]
            };
        }
    }
    (w, h, out)
}

fn through_imagemagick(dir: &Path, ldt: &Ldt, format: Format) -> Vec<[f32; 3]> {
    let input = dir.join(format!("ldt.{}", format.extension()));
    std::fs::write(&input, ldt.encode(format).unwrap()).unwrap();
    let output = dir.join(format!("{}.pfm", format.extension()));
    let run = Command::new(imagemagick())
        .arg(&input)
        .args([
            "-strip",
            "-depth",
            "32",
            "-define",
            "quantum:format=floating-point",
        ])
        .arg(format!("pfm:{}", output.display()))
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "ImageMagick could not read our {}: {}",
        format.extension(),
        String::from_utf8_lossy(&run.stderr)
    );
    let (w, h, texels) = parse_pfm(&std::fs::read(&output).unwrap());
    assert_eq!((w, h), (ldt.size() as usize, ldt.size() as usize));
    texels
}

/// A coloured LDT in [0, 1]: a tinted beam, so channels differ and a mirror would show.
fn test_ldt() -> Ldt {
    let grey = Ldt::bake_fn(
        |t, p| 50.0 + 950.0 * t.cos().max(0.0).powi(3) * (1.0 + 0.5 * p.cos()),
        &BakeOptions {
            size: 64,
            samples: 2,
            source: Some("imagemagick-test".into()),
        },
    );
    let texels = grey
        .texels()
        .iter()
        .enumerate()
        .map(|(k, t)| {
            [
                t[0],
                t[1] * 0.8,
                t[2] * (0.3 + 0.7 * (k % 64) as f32 / 63.0),
            ]
        })
        .collect();
    Ldt::new(64, texels, Metadata::default()).unwrap()
}

/// The test LDT written as `format` and read by ImageMagick: every channel of every texel within
/// `tolerance(texel as written, channel)` of what we wrote.
fn assert_imagemagick_reads(format: Format, tolerance: impl Fn([f32; 3], usize) -> f32) {
    let dir = tempfile::tempdir().unwrap();
    let ldt = test_ldt();
    let theirs = through_imagemagick(dir.path(), &ldt, format);
    for (k, (a, b)) in ldt.texels().iter().zip(&theirs).enumerate() {
        for c in 0..3 {
            assert!(
                (a[c] - b[c]).abs() <= tolerance(*a, c),
                "{format:?} texel {k} ch {c}: wrote {}, ImageMagick read {}",
                a[c],
                b[c]
            );
        }
    }
}

#[test]
fn imagemagick_reads_our_hdr_within_rgbe_precision() {
    // Our writer rounds to within half an RGBE unit (of the texel's largest channel, 1/128 of
    // it); Q16 adds 1/65535.
    assert_imagemagick_reads(Format::Hdr, |a, _| {
        0.5 * a[0].max(a[1]).max(a[2]) / 128.0 + 2e-5
    });
}

#[test]
fn imagemagick_reads_our_exr_to_the_same_values() {
    // We write float; ImageMagick 6 reads OpenEXR through the half-float RGBA interface (11-bit
    // mantissa, rounded) and then quantises to Q16: both far inside RGBE precision.
    assert_imagemagick_reads(Format::Exr, |a, c| a[c] / 2048.0 + 2e-5);
}
