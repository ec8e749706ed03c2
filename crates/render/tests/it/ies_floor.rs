//! Test 1 of the renderer issue: a real IES luminaire 2.5 m above a floor, aimed down, seen by a
//! camera looking down. The `illuminance` attachment must equal `I(θ, φ) · cos ε / d²` computed on
//! the CPU from the photometry (within 2 % wherever E ≥ 5 % of its maximum) and from the CPU LDT
//! sampler (within 0.5 %), with each pixel's floor point rebuilt from the documented camera model.
//! The scene goes through the scene file and IES baking, as a user's would.

use crate::common::*;
use glam::DVec3;
use gonio_render::*;
use std::path::Path;

const IES: &str = "fixtures/ies/valid/corpus/mrdoob+three.js/06b4cfdc8805709e767b5e2e904be8ad.ies";
const N: u32 = 96;

const SCENE: &str = r#"
[camera]
position = [0.0, 3.0, 0.0]
look_at = [0.0, 0.0, 0.0]
up = [0.0, 0.0, -1.0]
fov_y_deg = 100.0

[render]
width = 96
height = 96
exposure_ev = 0

[[model]]
path = "floor.obj"

[[light]]
name = "down"
ies = "downlight.ies"
position = [0.3, 2.5, -0.2]
aim = [0.0, -1.0, 0.0]
orient = [1.0, 0.0, 1.0]
"#;

const FLOOR: &str = "v -10 0 10\nv 10 0 10\nv 10 0 -10\nv -10 0 -10\nf 1 2 3 4\n";

#[test]
fn ies_illuminance_on_the_floor_matches_the_photometry_and_the_ldt_sampler() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let ies = std::fs::read(root.join(IES)).unwrap();
    let mut assets = MemoryAssets::new();
    assets
        .insert("floor.obj", FLOOR)
        .insert("downlight.ies", ies.clone());
    let scene = Scene::load(SCENE, "floor.toml", &assets).unwrap();
    let r = renderer();
    let gpu = r.upload(&scene, scene.desc.render.ldt_size).unwrap();
    let img = r
        .render_image(
            &gpu,
            &FrameSettings::from_desc(&scene.desc),
            &OutputSettings::from_render(&scene.desc.render),
        )
        .unwrap();

    let dist = gonio_photometry::Distribution::from_ies(&gonio_photometry::parse(&ies).unwrap());
    let ldt = &scene.ldts[0];
    let light = &scene.lights[0];
    let s = DVec3::from(light.aim);
    let o = DVec3::new(1.0, 0.0, 1.0).normalize();
    let w = o.cross(s);
    let cam = scene.desc.camera;
    let mut rows = Vec::new();
    for j in 0..N {
        for i in 0..N {
            let p = DVec3::from(floor_point(&cam, i, j, N, N));
            let to_p = p - DVec3::from(light.position);
            let d2 = to_p.length_squared();
            let dir = to_p.normalize();
            let cos_eps = -dir.y;
            let theta = dir.dot(s).clamp(-1.0, 1.0).acos();
            let phi = dir.dot(w).atan2(dir.dot(o));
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
