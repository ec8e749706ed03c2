//! The renderer against the calculation: `illuminance` of a GPU frame (shadow maps on) of a
//! floor partly shaded by a slab, against the exact point-by-point calculation at the floor
//! points the pixels see. Each is an independent method for the other.

use glam::DVec3;
use gonio_calc::{Occluder, point_illuminance};
use gonio_render::{MemoryAssets, Scene};

use gonio_testkit::{fixture, quad_obj, rel, renderer};

use crate::harness::{TopDown, floor_obj, pixel_ray, render};
use crate::ies_floor::LIGHT;

const IES: &str = "fixtures/ies/valid/corpus/mrdoob+three.js/06b4cfdc8805709e767b5e2e904be8ad.ies";
const N: u32 = 96;

/// The slab: x from −2 to 0, z from −1 to 1, at y = 1.2.
const SLAB: ([f64; 3], [f64; 3], [f64; 3]) = ([-2.0, 1.2, 1.0], [2.0, 0.0, 0.0], [0.0, 0.0, -2.0]);

#[test]
fn the_renderers_lux_matches_the_calculation_at_the_same_floor_points() {
    let mut assets = MemoryAssets::new();
    assets
        .insert("floor.obj", floor_obj(20.0))
        .insert("slab.obj", quad_obj(SLAB.0, SLAB.1, SLAB.2))
        .insert("downlight.ies", fixture(IES));
    // The downlight over the floor of `ies_floor`, with a slab between them and shadows on.
    let toml = TopDown {
        height: 3.0,
        fov_deg: 100.0,
        n: N,
        render: "shadows = true",
        models: &["floor.obj", "slab.obj"],
        lights: &[LIGHT],
    }
    .toml();
    let scene = Scene::load(&toml, "floor.toml", &assets).unwrap();
    let img = render(&renderer(), &scene);

    let occluder = Occluder::new(&scene.mesh);
    let mut pairs = Vec::new();
    for j in 0..N {
        for i in 0..N {
            let (c, d) = pixel_ray(&scene.desc.camera, i, j, N);
            // Pixels that see the slab rather than the floor are left out.
            let t_slab = (SLAB.0[1] - c.y) / d.y;
            let s = c + t_slab * d;
            if s.x > -2.0 && s.x < 0.0 && s.z > -1.0 && s.z < 1.0 {
                continue;
            }
            let p = c + (-c.y / d.y) * d;
            let calc = point_illuminance(&scene, &occluder, &scene.lights[0], p, DVec3::Y);
            pairs.push((img.illuminance.get(i, j)[1] as f64, calc));
        }
    }
    let max = pairs.iter().map(|p| p.1).fold(0.0, f64::max);
    assert!(max > 300.0, "max {max}");
    // Lit points: the median relative difference is within 1 %.
    let mut lit: Vec<f64> = pairs
        .iter()
        .filter(|p| p.1 >= 0.05 * max)
        .map(|&(g, c)| rel(g, c))
        .collect();
    lit.sort_by(f64::total_cmp);
    assert!(lit.len() > 500, "{} lit points", lit.len());
    let median = lit[lit.len() / 2];
    assert!(median <= 0.01, "median relative difference {median}");
    // Shadowed points: the calculation says exactly 0; the renderer agrees except near the
    // edge of the shadow (its shadow map softens over a texel).
    let dark: Vec<f64> = pairs.iter().filter(|p| p.1 == 0.0).map(|p| p.0).collect();
    assert!(dark.len() > 200, "{} shadowed points", dark.len());
    let agree = dark.iter().filter(|&&g| g < 0.05 * max).count();
    assert!(
        agree as f64 >= 0.95 * dark.len() as f64,
        "{agree} of {} shadowed points dark on the GPU",
        dark.len()
    );
}
