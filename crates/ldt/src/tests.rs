//! Unit tests of the core: sampler, flux, baking, and the three file formats.
//! Expected values are computed by hand or by an independent formula, never by the code itself.

use super::*;
use std::f64::consts::PI;

fn opts(size: u32) -> BakeOptions {
    BakeOptions {
        size,
        samples: 4,
        source: None,
    }
}

fn ramp(n: u32) -> Ldt {
    // R grows with the column, G with the row, B is constant: bilinear reproduces it exactly.
    let texels = (0..n * n)
        .map(|k| [(k % n) as f32, (k / n) as f32, 0.25])
        .collect();
    Ldt::new(n, texels, Metadata::default()).unwrap()
}

#[test]
fn uniform_source_flux_is_four_pi_times_intensity() {
    let ldt = Ldt::bake_fn(|_, _| 1000.0, &opts(256));
    let expected = 4.0 * PI * 1000.0;
    let got = ldt.flux();
    assert!((got / expected - 1.0).abs() < 2e-3, "{got} vs {expected}");
    assert_eq!(ldt.meta.candela_scale, 1000.0);
    assert_eq!(ldt.meta.flux_lm, Some(got));
}

#[test]
fn cosine_lobe_flux_is_pi_times_peak() {
    // A Lambertian emitter of peak I0 radiates π·I0 lumens into its hemisphere.
    let ldt = Ldt::bake_fn(|theta, _| 500.0 * theta.cos().max(0.0), &opts(512));
    let got = ldt.flux();
    assert!((got / (PI * 500.0) - 1.0).abs() < 2e-3, "{got}");
}

#[test]
fn bake_normalises_to_the_brightest_texel() {
    let ldt = Ldt::bake_fn(|theta, _| 800.0 * theta.cos().max(0.0), &opts(64));
    let max = ldt.texels().iter().map(|t| t[0]).fold(0.0f32, f32::max);
    assert_eq!(max, 1.0);
    assert!(ldt.texels().iter().all(|t| t[0] == t[1] && t[1] == t[2]));
    // The brightest texels sit next to the centre; the peak is 800 cd less a little for the
    // averaging over a texel that is ~2.8° from the axis at 64².
    let expected = 800.0 * (PI * 2f64.sqrt() / 64.0).cos();
    assert!((ldt.meta.candela_scale - expected).abs() / expected < 2e-3);
}

#[test]
fn texels_far_outside_the_disc_stay_black() {
    let ldt = Ldt::bake_fn(|_, _| 1.0, &opts(32));
    // Corners are at disc radius √2.
    assert_eq!(ldt.texel(0, 0), [0.0; 3]);
    assert_eq!(ldt.texel(31, 31), [0.0; 3]);
    // The guard ring just outside the rim is baked (the continuation through θ = π).
    assert_eq!(ldt.texel(0, 16), [1.0; 3]);
}

#[test]
fn sampler_returns_texels_at_their_centres() {
    let n = 16;
    let mut rng = fastrand::Rng::with_seed(7);
    let texels: Vec<[f32; 3]> = (0..n * n)
        .map(|_| [rng.f32(), rng.f32(), rng.f32()])
        .collect();
    let ldt = Ldt::new(n, texels.clone(), Metadata::default()).unwrap();
    for y in 0..n {
        for x in 0..n {
            let s = (x as f32 + 0.5) / n as f32;
            let t = (y as f32 + 0.5) / n as f32;
            assert_eq!(ldt.sample_st(s, t), texels[(y * n + x) as usize]);
        }
    }
}

#[test]
fn sampler_is_bilinear_with_clamp_to_edge() {
    let n = 16;
    let ldt = ramp(n);
    // Inside, a bilinear filter reproduces a linear ramp: value = s·N − 0.5 along s.
    let got = ldt.sample_st(0.3, 0.7);
    assert!((got[0] - (0.3 * 16.0 - 0.5)).abs() < 1e-4);
    assert!((got[1] - (0.7 * 16.0 - 0.5)).abs() < 1e-4);
    assert_eq!(got[2], 0.25);
    // Half-way between two texel centres is their mean.
    let mid = ldt.sample_st(4.0 / 16.0, 8.5 / 16.0);
    assert_eq!(mid[0], 3.5);
    // Beyond the outer texel centres, clamp-to-edge holds the edge texel.
    assert_eq!(ldt.sample_st(0.0, 0.0), [0.0, 0.0, 0.25]);
    assert_eq!(ldt.sample_st(1.0, 1.0), [15.0, 15.0, 0.25]);
    assert_eq!(ldt.sample_st(-3.0, 9.0), [0.0, 15.0, 0.25]);
    assert_eq!(ldt.sample_st(f32::NAN, 0.5), [0.0; 3]);
}

/// Samples a bake of `f` at `n` directions from `direction(rng)` and holds each to 0.2 % of `f`.
fn assert_bake_reproduces(
    f: impl Fn(f64, f64) -> f64 + Sync,
    size: u32,
    seed: u64,
    n: usize,
    direction: impl Fn(&mut fastrand::Rng) -> (f64, f64),
) {
    let ldt = Ldt::bake_fn(&f, &opts(size));
    let mut rng = fastrand::Rng::with_seed(seed);
    for _ in 0..n {
        let (theta, phi) = direction(&mut rng);
        let got = ldt.intensity_angles(theta, phi);
        let want = f(theta, phi);
        assert!(
            (got / want - 1.0).abs() < 2e-3,
            "θ {theta} φ {phi}: {got} vs {want}"
        );
    }
}

#[test]
fn sampling_a_bake_reproduces_a_smooth_distribution() {
    let f = |theta: f64, phi: f64| 300.0 + 200.0 * theta.cos() + 80.0 * theta.sin() * phi.cos();
    assert_bake_reproduces(f, 256, 42, 1000, |rng| {
        (rng.f64() * PI * 0.98, rng.f64() * 2.0 * PI - PI)
    });
}

#[test]
fn the_guard_ring_keeps_the_rim_exact() {
    // Right at θ = 180° a bilinear tap reaches texels outside the disc; they hold the
    // directions beyond the pole, so an uplight's zenith is not blended with black.
    let f = |theta: f64, phi: f64| 500.0 - 200.0 * theta.cos() + 30.0 * theta.sin() * phi.sin();
    assert_bake_reproduces(f, 128, 3, 500, |rng| {
        (PI * (1.0 - 0.01 * rng.f64()), 2.0 * PI * rng.f64())
    });
}

#[test]
fn asymmetric_distribution_lands_where_the_layout_says() {
    // A beam 40° off the axis toward φ = 90°: in the image, up from the centre; for a downlight
    // (S = −Z, O = +X) toward +Y.
    let beam = |theta: f64, phi: f64| {
        let f = Frame::new([0.0, 0.0, 1.0], [1.0, 0.0, 0.0]).unwrap();
        let d = f.direction(theta, phi);
        let c = f.direction(40f64.to_radians(), PI / 2.0);
        let cosang = d[0] * c[0] + d[1] * c[1] + d[2] * c[2];
        1000.0 * cosang.max(0.0).powi(20)
    };
    let ldt = Ldt::bake_fn(beam, &opts(128));
    let (mut best, mut at) = (0.0, (0, 0));
    for y in 0..128 {
        for x in 0..128 {
            if ldt.texel(x, y)[0] > best {
                best = ldt.texel(x, y)[0];
                at = (x, y);
            }
        }
    }
    // θ = 40° is 40/180 of the disc radius (64 texels) above the centre: row 64 − 14.2.
    assert!(
        (at.0 as i32 - 63).abs() <= 1 && (at.0 as i32 - 64).abs() <= 1,
        "{at:?}"
    );
    assert!(
        (at.1 as f64 - (64.0 - 64.0 * 40.0 / 180.0)).abs() <= 1.0,
        "{at:?}"
    );
    let down = [0.0, 0.0, -1.0];
    let o = [1.0, 0.0, 0.0];
    let toward_y = [0.0, 40f64.to_radians().sin(), -40f64.to_radians().cos()];
    let toward_minus_y = [0.0, -toward_y[1], toward_y[2]];
    assert!(ldt.intensity(toward_y, down, o) > 900.0);
    assert!(ldt.intensity(toward_minus_y, down, o) < 1.0);
    // Rotating O by 90° about S moves the beam with it: now toward −X.
    let o2 = [0.0, 1.0, 0.0];
    let toward_minus_x = [-toward_y[1], 0.0, toward_y[2]];
    assert!(ldt.intensity(toward_minus_x, down, o2) > 900.0);
    assert_eq!(ldt.intensity([0.0; 3], down, o), 0.0);
    assert_eq!(ldt.intensity(toward_y, down, down), 0.0);
}

#[test]
fn new_rejects_bad_texels_and_sizes() {
    let m = Metadata::default();
    assert!(matches!(
        Ldt::new(8, vec![[0.0; 3]; 64], m.clone()),
        Err(Error::Size { size: 8, .. })
    ));
    assert!(matches!(
        Ldt::new(16, vec![[0.0; 3]; 255], m.clone()),
        Err(Error::TexelCount { got: 255, .. })
    ));
    let mut t = vec![[0.0; 3]; 256];
    t[17] = [0.0, -1.0, 0.0];
    assert!(matches!(
        Ldt::new(16, t.clone(), m.clone()),
        Err(Error::BadTexel { x: 1, y: 1, .. })
    ));
    t[17] = [0.0, f32::NAN, 0.0];
    assert!(Ldt::new(16, t, m.clone()).is_err());
    let bad = Metadata {
        candela_scale: 0.0,
        ..m
    };
    assert!(matches!(
        Ldt::new(16, vec![[0.0; 3]; 256], bad),
        Err(Error::BadScale(_))
    ));
}

#[test]
fn format_names_and_signatures() {
    assert_eq!(Format::from_extension("EXR"), Some(Format::Exr));
    assert_eq!(Format::from_extension("hdr"), Some(Format::Hdr));
    assert_eq!(Format::from_extension("png"), Some(Format::Png));
    assert_eq!(Format::from_extension("ies"), None);
    assert_eq!(Format::sniff(b"#?RADIANCE\n"), Some(Format::Hdr));
    assert_eq!(Format::sniff(b"IESNA:LM-63"), None);
}

// ---- Radiance HDR ----

fn meta_full() -> Metadata {
    Metadata {
        candela_scale: 1234.5678901234,
        source: Some("Ω downlight.ies".into()),
        flux_lm: Some(987.654321),
    }
}

/// Texels exactly representable in RGBE (k/128 for a shared exponent 2^0), so a round trip
/// through `.hdr` must be exact.
fn representable(n: u32) -> Ldt {
    let texels = (0..n * n)
        .map(|k| {
            let a = (k % 129) as f32 / 128.0;
            [a, a * 0.5, 0.0]
        })
        .collect();
    Ldt::new(n, texels, meta_full()).unwrap()
}

#[test]
fn hdr_round_trip_is_exact_for_representable_values_and_keeps_metadata() {
    let ldt = representable(32);
    let bytes = ldt.encode(Format::Hdr).unwrap();
    let text = String::from_utf8_lossy(&bytes[..200]);
    assert!(text.contains("FORMAT=32-bit_rle_rgbe\nGONIO_LAYOUT=polar-equidistant-v1\n"));
    let back = Ldt::decode(&bytes, Format::Hdr).unwrap();
    assert_eq!(back, ldt);
}

#[test]
fn hdr_round_trip_is_within_rgbe_precision() {
    let ldt = Ldt::bake_fn(
        |t, p| 10.0 + 90.0 * (t.cos() * 0.5 + 0.5) * (1.0 + 0.3 * p.sin()),
        &opts(64),
    );
    let back = Ldt::decode(&ldt.encode(Format::Hdr).unwrap(), Format::Hdr).unwrap();
    for (a, b) in ldt.texels().iter().zip(back.texels()) {
        let mx = a[0].max(a[1]).max(a[2]);
        for k in 0..3 {
            // Rounded to nearest: at most half a unit of 1/256 of the exponent's range.
            assert!((a[k] - b[k]).abs() <= mx / 256.0 + 1e-9, "{a:?} {b:?}");
        }
    }
    assert_eq!(back.meta, ldt.meta);
}

fn hdr_header(extra: &str, res: &str) -> Vec<u8> {
    let extra = if extra.is_empty() {
        String::new()
    } else {
        format!("{extra}\n")
    };
    format!("#?RADIANCE\n# made by hand\nFORMAT=32-bit_rle_rgbe\n{extra}\n{res}\n").into_bytes()
}

#[test]
fn hdr_reads_flat_pixels_with_defaults_for_missing_metadata() {
    let mut bytes = hdr_header("", "-Y 16 +X 16");
    for k in 0..256u32 {
        // (128, 64, 32, e = 129) is (1.0, 0.5, 0.25); the top-left pixel is twice as bright.
        let e = if k == 0 { 130 } else { 129 };
        bytes.extend_from_slice(&[128, 64, 32, e]);
    }
    let ldt = Ldt::decode(&bytes, Format::Hdr).unwrap();
    assert_eq!(ldt.meta, Metadata::default());
    assert_eq!(ldt.texel(0, 0), [2.0, 1.0, 0.5]);
    assert_eq!(ldt.texel(1, 0), [1.0, 0.5, 0.25]);
}

#[test]
fn hdr_reads_bottom_up_and_old_style_runs() {
    let mut bytes = hdr_header("EXPOSURE=2", "+Y 16 +X 16");
    // First scanline stored is the bottom row: one pixel, then a repeat marker for 15 more.
    bytes.extend_from_slice(&[128, 128, 128, 130, 1, 1, 1, 15]);
    for _ in 1..16 {
        for _ in 0..16 {
            bytes.extend_from_slice(&[128, 0, 0, 129]);
        }
    }
    let ldt = Ldt::decode(&bytes, Format::Hdr).unwrap();
    // EXPOSURE=2 means the stored pixels were doubled: 2.0 stored is 1.0.
    assert_eq!(ldt.texel(5, 15), [1.0, 1.0, 1.0]);
    assert_eq!(ldt.texel(5, 0), [0.5, 0.0, 0.0]);
}

#[test]
fn hdr_reads_adaptive_runs_written_by_hand() {
    let mut bytes = hdr_header("", "-Y 16 +X 16");
    for _ in 0..16 {
        bytes.extend_from_slice(&[2, 2, 0, 16]);
        // R: a run of 16 × 64; G: 16 literals 0..15; B: runs 8 × 0 and 8 × 128; E: 16 × 129.
        bytes.extend_from_slice(&[128 + 16, 64]);
        bytes.push(16);
        bytes.extend(0..16u8);
        bytes.extend_from_slice(&[128 + 8, 0, 128 + 8, 128]);
        bytes.extend_from_slice(&[128 + 16, 129]);
    }
    let ldt = Ldt::decode(&bytes, Format::Hdr).unwrap();
    assert_eq!(ldt.texel(3, 7), [0.5, 3.0 / 128.0, 0.0]);
    assert_eq!(ldt.texel(12, 7), [0.5, 12.0 / 128.0, 1.0]);
}

#[test]
fn hdr_bad_files_fail_cleanly() {
    let good = representable(16).encode(Format::Hdr).unwrap();
    // Truncated pixel data.
    let cut = &good[..good.len() - 40];
    assert!(matches!(
        Ldt::decode(cut, Format::Hdr),
        Err(Error::Truncated { .. })
    ));
    // Absurd size: refused before allocating anything.
    let absurd = hdr_header("", "-Y 100000 +X 100000");
    assert!(matches!(
        Ldt::decode(&absurd, Format::Hdr),
        Err(Error::TooLarge { width: 100000, .. })
    ));
    // Plausible size, no data.
    let empty = hdr_header("", "-Y 4096 +X 4096");
    assert!(matches!(
        Ldt::decode(&empty, Format::Hdr),
        Err(Error::Truncated { .. })
    ));
    let wide = hdr_header("", "-Y 16 +X 32");
    assert!(matches!(
        Ldt::decode(&wide, Format::Hdr),
        Err(Error::NotSquare {
            width: 32,
            height: 16
        })
    ));
    match Ldt::decode(b"P6\n16 16\n255\n", Format::Hdr) {
        Err(Error::Header { line: 1, .. }) => {}
        other => panic!("{other:?}"),
    }
    // Bad metadata names its line: line 4 below.
    let bad = hdr_header("GONIO_CANDELA_SCALE=-3", "-Y 16 +X 16");
    match Ldt::decode(&bad, Format::Hdr) {
        Err(Error::Header {
            line: 4, message, ..
        }) => {
            assert!(message.contains("GONIO_CANDELA_SCALE"), "{message}")
        }
        other => panic!("{other:?}"),
    }
    let other_layout = hdr_header("GONIO_LAYOUT=cube-v9", "-Y 16 +X 16");
    assert!(Ldt::decode(&other_layout, Format::Hdr).is_err());
    let garbage = hdr_header("", "hello");
    assert!(matches!(
        Ldt::decode(&garbage, Format::Hdr),
        Err(Error::Header { line: 5, .. })
    ));
}

// ---- OpenEXR ----

#[test]
fn exr_round_trip_is_exact_and_keeps_metadata() {
    let ldt = Ldt::bake_fn(
        |t, p| 5.0 + (t * 3.0).sin().abs() * 70.0 * (1.1 + p.cos()),
        &opts(32),
    );
    let ldt = Ldt {
        meta: meta_full(),
        ..ldt
    };
    let back = Ldt::decode(&ldt.encode(Format::Exr).unwrap(), Format::Exr).unwrap();
    assert_eq!(back, ldt);
}

#[test]
fn exr_encoding_is_deterministic() {
    // Attributes come out of a randomly seeded HashMap inside the exr crate; every encode in this
    // process gets a fresh map, so without sorting these would differ now and then.
    let ldt = Ldt {
        meta: meta_full(),
        ..representable(16)
    };
    let first = ldt.encode(Format::Exr).unwrap();
    for _ in 0..20 {
        assert_eq!(ldt.encode(Format::Exr).unwrap(), first);
    }
    let pos = |name: &[u8]| first.windows(name.len()).position(|w| w == name).unwrap();
    assert!(pos(b"GONIO_CANDELA_SCALE\0") < pos(b"GONIO_FLUX_LM\0"));
    assert!(pos(b"GONIO_LAYOUT\0") < pos(b"GONIO_SOURCE\0"));
    assert!(pos(b"channels\0") < pos(b"compression\0"));
}

/// Writes an OpenEXR file with the exr crate directly, as another tool would.
macro_rules! exr_bytes {
    ($size:expr, $channels:expr) => {{
        let image = exr::prelude::Image::from_channels($size, $channels);
        let mut out = std::io::Cursor::new(Vec::new());
        exr::prelude::WritableImage::write(&image)
            .to_buffered(&mut out)
            .unwrap();
        out.into_inner()
    }};
}

#[test]
fn exr_reads_a_single_half_y_channel_and_rgba() {
    use exr::prelude::*;
    let y: Vec<half::f16> = (0..256)
        .map(|k| half::f16::from_f32(k as f32 / 8.0))
        .collect();
    let chans = AnyChannels::sort(vec![AnyChannel::new("Y", FlatSamples::F16(y))].into());
    let ldt = Ldt::decode(&exr_bytes!((16, 16), chans), Format::Exr).unwrap();
    assert_eq!(ldt.texel(3, 2), [35.0 / 8.0; 3]);
    assert_eq!(ldt.meta, Metadata::default());

    let rgba =
        SpecificChannels::rgba(|Vec2(x, y): Vec2<usize>| (x as f32, y as f32, 0.5f32, 0.0f32));
    let ldt = Ldt::decode(&exr_bytes!((16, 16), rgba), Format::Exr).unwrap();
    assert_eq!(ldt.texel(3, 9), [3.0, 9.0, 0.5]);
}

#[test]
fn exr_bad_files_fail_cleanly() {
    use exr::prelude::*;
    let wide = SpecificChannels::rgb(|_: Vec2<usize>| (1.0f32, 1.0f32, 1.0f32));
    assert!(matches!(
        Ldt::decode(&exr_bytes!((32, 16), wide), Format::Exr),
        Err(crate::Error::NotSquare { .. })
    ));
    let uv = AnyChannels::sort(vec![AnyChannel::new("U", FlatSamples::F32(vec![0.0; 256]))].into());
    assert!(matches!(
        Ldt::decode(&exr_bytes!((16, 16), uv), Format::Exr),
        Err(crate::Error::ExrChannels { .. })
    ));
    let good = representable(64).encode(Format::Exr).unwrap();
    assert!(Ldt::decode(&good[..good.len() / 2], Format::Exr).is_err());
    assert!(Ldt::decode(&good[..20], Format::Exr).is_err());
    assert!(Ldt::decode(b"not an exr", Format::Exr).is_err());
}

// ---- PNG ----

fn png_bytes(w: u32, h: u32, color: image::ExtendedColorType, data: &[u8]) -> Vec<u8> {
    use image::ImageEncoder;
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(data, w, h, color)
        .unwrap();
    out
}

#[test]
fn png_is_srgb_decoded_and_alpha_multiplies() {
    // sRGB 188/255 = 0.7373 decodes to ((0.7373 + 0.055) / 1.055)^2.4 = 0.5029.
    let mut data = Vec::new();
    for k in 0..256 {
        let a = if k == 0 { 0 } else { 255 };
        data.extend_from_slice(&[188, 255, 0, a]);
    }
    let ldt = Ldt::decode(
        &png_bytes(16, 16, image::ExtendedColorType::Rgba8, &data),
        Format::Png,
    )
    .unwrap();
    let t = ldt.texel(1, 0);
    assert!((t[0] - 0.5029).abs() < 1e-4, "{t:?}");
    assert_eq!(t[1], 1.0);
    assert_eq!(t[2], 0.0);
    assert_eq!(ldt.texel(0, 0), [0.0; 3]);
}

#[test]
fn png_16_bit_grey_and_round_trip() {
    let data: Vec<u8> = (0..256u32)
        .flat_map(|k| ((k * 256) as u16).to_ne_bytes())
        .collect();
    let ldt = Ldt::decode(
        &png_bytes(16, 16, image::ExtendedColorType::L16, &data),
        Format::Png,
    )
    .unwrap();
    let c = 16.0 * 256.0 / 65535.0;
    let want = ((c + 0.055) / 1.055f32).powf(2.4);
    assert!((ldt.texel(0, 1)[1] - want).abs() < 1e-5);

    let sketch = Ldt::bake_fn(|t, _| t.cos().max(0.0), &opts(32));
    let back = Ldt::decode(&sketch.encode(Format::Png).unwrap(), Format::Png).unwrap();
    for (a, b) in sketch.texels().iter().zip(back.texels()) {
        assert!((a[0] - b[0]).abs() < 2e-4, "{a:?} {b:?}");
    }
    let bright = Ldt::new(16, vec![[2.0; 3]; 256], Metadata::default()).unwrap();
    assert!(matches!(
        bright.encode(Format::Png),
        Err(Error::PngRange { .. })
    ));
}

#[test]
fn png_bad_files_fail_cleanly() {
    let wide = png_bytes(32, 16, image::ExtendedColorType::L8, &[0u8; 512]);
    assert!(matches!(
        Ldt::decode(&wide, Format::Png),
        Err(Error::NotSquare { .. })
    ));
    let good = png_bytes(64, 64, image::ExtendedColorType::L8, &[7u8; 4096]);
    assert!(Ldt::decode(&good[..good.len() - 30], Format::Png).is_err());
    assert!(Ldt::decode(&good[..30], Format::Png).is_err());
}

#[test]
fn hdr_lumens_set_the_scale_and_refuse_a_candela_scale_beside_them() {
    let flat = |extra: &str| {
        let mut bytes = hdr_header(extra, "-Y 64 +X 64");
        // (128, 128, 128, e = 129) is (1, 1, 1): Y = 1 everywhere, a uniform source.
        for _ in 0..64 * 64 {
            bytes.extend_from_slice(&[128, 128, 128, 129]);
        }
        bytes
    };
    let ldt = Ldt::decode(&flat("GONIO_LUMENS=1000"), Format::Hdr).unwrap();
    // A uniform source of I cd gives 4π·I lm, so 1000 lm is 1000/4π = 79.58 cd.
    let by_hand = 1000.0 / (4.0 * PI);
    assert!(
        (ldt.meta.candela_scale / by_hand - 1.0).abs() < 5e-3,
        "{}",
        ldt.meta.candela_scale
    );
    assert!((ldt.flux() - 1000.0).abs() < 1e-6, "{}", ldt.flux());
    for extra in [
        "GONIO_CANDELA_SCALE=5\nGONIO_LUMENS=1000",
        "GONIO_LUMENS=1000\nGONIO_CANDELA_SCALE=5",
    ] {
        match Ldt::decode(&flat(extra), Format::Hdr) {
            Err(Error::Header {
                line: 5, message, ..
            }) => {
                assert!(
                    message.contains("GONIO_CANDELA_SCALE") && message.contains("GONIO_LUMENS"),
                    "{message}"
                )
            }
            other => panic!("{other:?}"),
        }
    }
    assert!(Ldt::decode(&flat("GONIO_LUMENS=-2"), Format::Hdr).is_err());
    // A black texture has no flux to scale.
    let mut dark = hdr_header("GONIO_LUMENS=1000", "-Y 16 +X 16");
    dark.extend(std::iter::repeat_n(0u8, 16 * 16 * 4));
    assert!(Ldt::decode(&dark, Format::Hdr).is_err());
}
