//! A real IES luminaire 2.5 m above a floor, aimed down, seen by a
//! camera looking down. The `illuminance` attachment must equal `I(θ, φ) · cos ε / d²` computed on
//! the CPU from the photometry (within 2 % wherever E ≥ 5 % of its maximum) and from the CPU LDT
//! sampler (within 0.5 %), with each pixel's floor point rebuilt from the documented camera model.
//! The scene goes through the scene file and IES baking, as a user's would.

use glam::DVec3;
use gonio_render::{MemoryAssets, Scene};
use gonio_testkit::{assert_close_where_lit, fixture, floor_hits, lux_samples, renderer};

use crate::harness::{LightToml, TopDown, floor_obj, render};

const IES: &str = "fixtures/ies/valid/corpus/mrdoob+three.js/06b4cfdc8805709e767b5e2e904be8ad.ies";
const N: u32 = 96;

/// A downlight 2.5 m up, off the camera's axis, O at 45° so that φ = 0 is no image axis.
pub const LIGHT: LightToml = LightToml {
    name: "down",
    source: ("ies", "downlight.ies"),
    position: [0.3, 2.5, -0.2],
    aim: [0.0, -1.0, 0.0],
    orient: [1.0, 0.0, 1.0],
};

#[test]
fn ies_illuminance_on_the_floor_matches_the_photometry_and_the_ldt_sampler() {
    let ies = fixture(IES);
    let mut assets = MemoryAssets::new();
    assets
        .insert("floor.obj", floor_obj(20.0))
        .insert("downlight.ies", ies.clone());
    let toml = TopDown {
        height: 3.0,
        fov_deg: 100.0,
        n: N,
        render: "",
        models: &["floor.obj"],
        lights: &[LIGHT],
    }
    .toml();
    let scene = Scene::load(&toml, "floor.toml", &assets).unwrap();
    let img = render(&renderer(), &scene);

    let dist = gonio_photometry::Distribution::from_ies(&gonio_photometry::parse(&ies).unwrap());
    let ldt = &scene.ldts[0];
    let light = &scene.lights[0];
    let frame = LIGHT.frame();
    let hits = floor_hits(&scene.desc.camera, N, DVec3::from(LIGHT.position));
    let samples = lux_samples(&img, hits, |h| {
        let (theta, phi) = frame.angles(h.dir);
        let photometry = dist.intensity(theta, phi) * h.cos_eps / h.d2;
        let sampler = ldt.intensity(h.dir.into(), light.aim, light.orient) * h.cos_eps / h.d2;
        [photometry, sampler]
    });
    let compared = assert_close_where_lit(
        &samples,
        0.05,
        [("photometry", 0.02), ("LDT sampler", 0.005)],
    );
    // Nadir of a 2160 cd downlight at 2.5 m is about 346 lx; the maximum is near it.
    let max = compared.max;
    assert!(max > 300.0 && max < 400.0, "max {max}");
    assert!(
        compared.checked >= 50,
        "{} pixels; worst vs photometry {:.4}, vs sampler {:.4}",
        compared.checked,
        compared.worst[0],
        compared.worst[1]
    );
}
