//! A real, asymmetric luminaire from the corpus, tilted over a floor: IES bytes →
//! `gonio_photometry::parse` → `Distribution` → `Ldt::bake` → an OpenEXR LDT → a scene built in
//! memory (a floor and the one light) → rendered on the CI adapter → the illuminance attachment
//! read back, pixel by pixel, against E = I(θ, φ) · cos ε / d² from the `Distribution`.
//!
//! Each pixel's floor point comes from the documented camera model (`Camera::pixel_ray` through
//! the pixel centre, met with the plane y = 0); θ and φ are measured in the light's frame
//! (S = aim, O = orient made orthogonal to S, φ counter-clockwise seen along S, i.e. towards
//! O × S) and ε is the angle of incidence at the floor. None of it uses the renderer's or the
//! LDT's own lookup.
//!
//! Tolerance: 2 % wherever E is at least 5 % of its maximum. What separates the GPU from the
//! photometry there: the bake averages 4×4 samples per texel of 360°/512 = 0.7° (the IES grid is
//! 5°, so the averaging and the GPU's bilinear filter move a value by well under 1 % except at
//! the grid's kinks); the LDT is stored as half floats in the EXR and the illuminance attachment
//! is `Rgba16Float` (each 2⁻¹¹ ≈ 0.05 %); the shader works in f32. The renderer's own tests hold
//! the GPU to 0.5 % of the CPU LDT sampler; the remaining budget is the bake's (on lavapipe the
//! worst of the ~4,200 pixels compared is 1.5 %). Below 5 % of the maximum, near the beam's
//! cut-off, a relative error of a tiny value says nothing.

use glam::DVec3;
use gonio_ldt::{BakeOptions, Format, Ldt};
use gonio_render::{MemoryAssets, Scene};

use gonio_testkit::{assert_close_where_lit, fixture, floor_hits, lux_samples, renderer};

use crate::harness::{LightToml, TopDown, floor_obj, render};

/// Type C, 37 × 37 angles, symmetric about the C90–C270 plane only: more light to one side
/// (C90) than the other, so a mirrored φ or a wrong O cannot pass.
const IES: &str = "fixtures/ies/valid/corpus/mrdoob+three.js/02a7562c650498ebb301153dbbf59207.ies";
/// Image side in pixels (a square picture).
const N: u32 = 80;

/// The light hangs 2.4 m up, tilted 20° from straight down towards +X, with O along +Z.
fn light() -> LightToml<'static> {
    let tilt = 20f64.to_radians();
    LightToml {
        name: "tilted",
        source: ("ldt", "light.exr"),
        position: [-0.4, 2.4, 0.3],
        aim: [tilt.sin(), -tilt.cos(), 0.0],
        orient: [0.0, 0.0, 1.0],
    }
}

#[test]
fn illuminance_on_the_floor_is_the_ies_distribution_over_distance_squared() {
    let bytes = fixture(IES);
    let dist = gonio_photometry::Distribution::from_ies(&gonio_photometry::parse(&bytes).unwrap());
    let ldt = Ldt::bake(
        &dist,
        &BakeOptions {
            size: 512,
            samples: 4,
            source: Some("02a7562c.ies".into()),
        },
    );
    let mut assets = MemoryAssets::new();
    assets
        .insert("floor.obj", floor_obj(40.0))
        .insert("light.exr", ldt.encode(Format::Exr).unwrap());
    let toml = TopDown {
        height: 4.0,
        fov_deg: 110.0,
        n: N,
        render: "ldt_size = 512",
        models: &["floor.obj"],
        lights: &[light()],
    }
    .toml();
    let scene = Scene::load(&toml, "e2e.toml", &assets).unwrap();
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let img = render(&renderer(), &scene);

    // The light's frame, from the scene as written (not from the loaded light).
    let frame = light().frame();
    let position = DVec3::from(light().position);

    let hits = || floor_hits(&scene.desc.camera, N, position);
    let samples = lux_samples(&img, hits(), |h| {
        let (theta, phi) = frame.angles(h.dir);
        [dist.intensity(theta, phi) * h.cos_eps / h.d2]
    });
    // Each pixel's φ, for the asymmetry check at the end.
    let phis: Vec<f64> = hits().map(|h| frame.angles(h.dir).1).collect();
    let compared = assert_close_where_lit(&samples, 0.05, [("photometry", 0.02)]);
    let max = compared.max;
    assert!(max > 1.0, "the floor is lit (max {max} lx)");
    assert!(
        compared.checked >= 400,
        "only {} pixels lit enough to compare",
        compared.checked
    );
    // Dark stays dark: nothing lights what the photometry leaves (nearly) unlit.
    for s in samples.iter().filter(|s| s.want[0] < 0.05 * max) {
        let ((i, j), got, want) = (s.pixel, s.gpu, s.want[0]);
        assert!(
            got <= 0.05 * max + 0.02 * max,
            "pixel ({i}, {j}): GPU {got:.3} lx where the photometry gives {want:.3} lx"
        );
    }

    // The test means something only if the luminaire is asymmetric in φ here: the side towards
    // C90 (φ ≈ +90°) is lit differently from the side towards C270.
    let side = |sign: f64| -> f64 {
        samples
            .iter()
            .zip(&phis)
            .filter(|(_, phi)| (*phi - sign * std::f64::consts::FRAC_PI_2).abs() < 0.3)
            .map(|(s, _)| s.want[0])
            .sum()
    };
    let (c90, c270) = (side(1.0), side(-1.0));
    assert!(
        (c90 - c270).abs() > 0.2 * c90.max(c270),
        "C90 side {c90:.1}, C270 side {c270:.1}: not asymmetric enough to test φ"
    );
}
