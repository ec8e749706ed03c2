//! Walks `fixtures/ldt/`: every painted LDT reads and says what it was painted to say; every
//! broken image fails with the error that names its fault.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use gonio_ldt::{Error, Format, Ldt, luminance};

fn dir(kind: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/ldt")
        .join(kind)
}

fn load(name: &str) -> Ldt {
    let path = dir("painted").join(name);
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let ext = path.extension().and_then(|e| e.to_str()).unwrap();
    Ldt::decode(&bytes, Format::from_extension(ext).unwrap())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn deg(d: f64) -> f64 {
    d.to_radians()
}

#[test]
fn every_painted_fixture_reads() {
    let mut names: Vec<String> = std::fs::read_dir(dir("painted"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "coloured-gobo.exr",
            "narrow-spot.exr",
            "sketch.png",
            "soft-spot.hdr",
            "star-cookie.hdr",
            "wall-washer.hdr"
        ]
    );
    for name in &names {
        let ldt = load(name);
        // Painted, not baked: nothing outside the disc, nothing negative.
        assert_eq!(ldt.texel(0, 0), [0.0; 3], "{name}");
        assert!(ldt.flux() > 0.0, "{name}");
    }
}

#[test]
fn soft_spot_falls_to_one_over_e_at_25_degrees() {
    let ldt = load("soft-spot.hdr");
    assert_eq!(ldt.meta.candela_scale, 2000.0);
    let at = ldt.intensity_angles(deg(25.0), deg(30.0));
    let want = 2000.0 / std::f64::consts::E;
    assert!((at / want - 1.0).abs() < 0.02, "{at} vs {want}");
}

#[test]
fn narrow_spot_is_hard_edged_and_its_flux_is_that_of_a_cone() {
    let ldt = load("narrow-spot.exr");
    assert_eq!(ldt.intensity_angles(deg(4.0), 1.0), 25000.0);
    assert_eq!(ldt.intensity_angles(deg(12.0), 1.0), 0.0);
    // A uniform cone of half-angle α: Φ = I · 2π(1 − cos α). The painted edge is a staircase
    // about 5.7 texels in radius, so allow a few per cent.
    let want = 25000.0 * 2.0 * PI * (1.0 - deg(8.0).cos());
    assert!(
        (ldt.flux() / want - 1.0).abs() < 0.06,
        "{} vs {want}",
        ldt.flux()
    );
}

#[test]
fn star_cookie_without_metadata_defaults_to_one_candela() {
    let ldt = load("star-cookie.hdr");
    assert_eq!(ldt.meta.candela_scale, 1.0);
    assert_eq!(ldt.meta.source, None);
    // A spoke at φ = 0 reaches 45°; between spokes (φ = 36°) only the dim pool is there.
    assert!((ldt.intensity_angles(deg(40.0), 0.0) - 1.0).abs() < 0.01);
    assert!((ldt.intensity_angles(deg(40.0), deg(36.0)) - 0.08).abs() < 0.01);
}

#[test]
fn coloured_gobo_sectors_keep_their_colours() {
    let ldt = load("coloured-gobo.exr");
    let red = ldt.sample_angles(deg(18.0), deg(45.0));
    let green = ldt.sample_angles(deg(18.0), deg(225.0));
    let blue = ldt.sample_angles(deg(18.0), deg(315.0));
    assert!(red[0] > 10.0 * red[1], "{red:?}");
    assert!(green[1] > 5.0 * green[0], "{green:?}");
    assert!(blue[2] > 4.0 * blue[1], "{blue:?}");
    // Intensity is the scale times luminance: for the blue glass 3000 · Y(0.1, 0.2, 1.0).
    let want = 3000.0 * f64::from(luminance([0.1, 0.2, 1.0]));
    assert!((ldt.intensity_angles(deg(18.0), deg(315.0)) / want - 1.0).abs() < 1e-6);
}

#[test]
fn wall_washer_throws_toward_its_orientation_vector() {
    let ldt = load("wall-washer.hdr");
    let n = ldt.size();
    // Where the light goes: the centroid of the texels above 80 % of the peak (RGBE rounds
    // many texels near the peak to the same value, so the first maximum would be arbitrary).
    let peak = ldt
        .texels()
        .iter()
        .map(|&t| luminance(t))
        .fold(0.0, f32::max);
    let (mut sx, mut sy, mut w) = (0.0, 0.0, 0.0);
    for y in 0..n {
        for x in 0..n {
            let v = f64::from(luminance(ldt.texel(x, y)));
            if v > 0.8 * f64::from(peak) {
                sx += v * (f64::from(x) + 0.5);
                sy += v * (f64::from(y) + 0.5);
                w += v;
            }
        }
    }
    let at = (sx / w, sy / w);
    // φ = 0 is the right of the image; 50° is 50/180 of the disc radius right of the centre.
    let want_x = f64::from(n) / 2.0 * (1.0 + 50.0 / 180.0);
    assert!((at.0 - want_x).abs() <= 1.0, "{at:?}");
    assert!((at.1 - f64::from(n) / 2.0).abs() <= 0.5, "{at:?}");
    // Hung as a downlight with O = +X, it lights +X, not −X.
    let (down, o) = ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0]);
    let (s, c) = deg(50.0).sin_cos();
    let forward = ldt.intensity([s, -c, 0.0], down, o);
    let back = ldt.intensity([-s, -c, 0.0], down, o);
    assert!(forward > 1200.0 && back < 100.0, "{forward} {back}");
}

#[test]
fn sketch_png_is_decoded_from_srgb() {
    let ldt = load("sketch.png");
    assert_eq!(ldt.size(), 128);
    assert_eq!(ldt.meta.candela_scale, 1.0);
    assert!((ldt.intensity_angles(0.1, 0.0) - 1.0).abs() < 1e-6);
    // A gap at 25°, then the ring painted to 0.4 linear at 40°: its brightest texel on a
    // radius is a little less, as texel centres miss the exact peak (2.8° per texel).
    assert_eq!(ldt.intensity_angles(deg(25.0), 0.3), 0.0);
    let ring = (0..64)
        .map(|i| ldt.intensity_angles(deg(35.0 + 10.0 * f64::from(i) / 64.0), 0.0))
        .fold(0.0, f64::max);
    assert!(ring > 0.3 && ring < 0.41, "{ring}");
}

#[test]
fn every_invalid_fixture_fails_with_its_own_error() {
    let mut seen = 0;
    for entry in std::fs::read_dir(dir("invalid")).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_str().unwrap().to_owned();
        let format = Format::from_extension(path.extension().unwrap().to_str().unwrap()).unwrap();
        let err = Ldt::decode(&std::fs::read(&path).unwrap(), format)
            .expect_err(&format!("{name} must not decode"));
        let ok = match name.as_str() {
            "non-square.hdr" | "non-square.png" => matches!(err, Error::NotSquare { .. }),
            "absurd-size.hdr" => matches!(err, Error::TooLarge { .. }),
            "truncated.hdr" | "truncated.exr" => matches!(err, Error::Truncated { .. }),
            "truncated.png" => matches!(err, Error::Truncated { .. } | Error::Png(_)),
            "bad-candela-scale.hdr" => {
                err.to_string().contains("GONIO_CANDELA_SCALE") && err.to_string().contains("line")
            }
            "not-an-image.exr" => matches!(err, Error::Exr(_)),
            other => panic!("no expectation for invalid fixture {other}"),
        };
        assert!(ok, "{name}: unexpected error {err:?}");
        seen += 1;
    }
    assert_eq!(seen, 8);
}
