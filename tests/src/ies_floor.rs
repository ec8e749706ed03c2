//! A real IES luminaire 2.5 m above a floor, aimed down, seen by a
//! camera looking down. The `illuminance` attachment must equal `I(θ, φ) · cos ε / d²` computed on
//! the CPU from the photometry (within 2 % wherever E ≥ 5 % of its maximum) and from the CPU LDT
//! sampler (within 0.5 %), with each pixel's floor point rebuilt from the documented camera model.
//! The scene goes through the scene file and IES baking, as a user's would.

use glam::DVec3;
use gonio_render::{MemoryAssets, Scene};

use crate::harness::{LightFrame, TopDown, fixture, floor_obj, floor_point, rel, render, renderer};

const IES: &str = "fixtures/ies/valid/corpus/mrdoob+three.js/06b4cfdc8805709e767b5e2e904be8ad.ies";
const N: u32 = 96;

/// A downlight 2.5 m up, off the camera's axis, O at 45° so that φ = 0 is no image axis.
pub const LIGHT: &str = r#"
[[light]]
name = "down"
ies = "downlight.ies"
position = [0.3, 2.5, -0.2]
aim = [0.0, -1.0, 0.0]
orient = [1.0, 0.0, 1.0]
"#;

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
        lights: LIGHT,
    }
    .toml();
    let scene = Scene::load(&toml, "floor.toml", &assets).unwrap();
    let img = render(&renderer(), &scene);

    let dist = gonio_photometry::Distribution::from_ies(&gonio_photometry::parse(&ies).unwrap());
    let ldt = &scene.ldts[0];
    let light = &scene.lights[0];
    let frame = LightFrame::new(DVec3::from(light.aim), DVec3::new(1.0, 0.0, 1.0));
    let cam = scene.desc.camera;
    let mut rows = Vec::new();
    for j in 0..N {
        for i in 0..N {
            let p = floor_point(&cam, i, j, N);
            let to_p = p - DVec3::from(light.position);
            let d2 = to_p.length_squared();
            let dir = to_p.normalize();
            let cos_eps = -dir.y;
            let (theta, phi) = frame.angles(dir);
            let photometry = dist.intensity(theta, phi) * cos_eps / d2;
            let sampler = ldt.intensity(dir.into(), light.aim, light.orient) * cos_eps / d2;
            rows.push((
                i,
                j,
                img.illuminance.get(i, j)[1] as f64,
                photometry,
                sampler,
            ));
        }
    }
    let max = rows.iter().map(|r| r.3).fold(0.0, f64::max);
    // Nadir of a 2160 cd downlight at 2.5 m is about 346 lx; the maximum is near it.
    assert!(max > 300.0 && max < 400.0, "max {max}");
    let (mut checked, mut worst_p, mut worst_s) = (0, 0.0f64, 0.0f64);
    for &(i, j, gpu, photometry, sampler) in &rows {
        if photometry >= 0.05 * max {
            checked += 1;
            worst_p = worst_p.max(rel(gpu, photometry));
            worst_s = worst_s.max(rel(gpu, sampler));
            assert!(
                rel(gpu, photometry) <= 0.02,
                "({i}, {j}): GPU {gpu:.3} lx, photometry {photometry:.3} lx"
            );
            assert!(
                rel(gpu, sampler) <= 0.005,
                "({i}, {j}): GPU {gpu:.3} lx, LDT sampler {sampler:.3} lx"
            );
        }
    }
    assert!(
        checked >= 50,
        "{checked} pixels; worst vs photometry {worst_p:.4}, vs sampler {worst_s:.4}"
    );
}
