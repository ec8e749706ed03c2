//! An `[[array]]` computes exactly what the same lights written out as `[[light]]` tables do:
//! identical lux at every point of the floor grid of `fixtures/scene-files/valid/arrays.toml`
//! and of `arrays-written-out.toml`, its members placed by hand.

use std::path::Path;

use gonio_calc::{Occluder, compute, parse_grids};
use gonio_scene::Scene;

fn calc(name: &str) -> (Scene, Vec<Vec<f64>>) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scene-files/valid");
    let text = std::fs::read_to_string(dir.join(name)).unwrap();
    let assets = move |p: &Path| std::fs::read(dir.join(p));
    let scene = Scene::load(&text, name, &assets).unwrap();
    let occluder = Occluder::new(&scene.mesh);
    let lux = parse_grids(&text, name)
        .unwrap()
        .iter()
        .map(|g| compute(&scene, &occluder, g).lux)
        .collect();
    (scene, lux)
}

#[test]
fn an_array_computes_the_same_lux_as_its_lights_written_out() {
    let (arrays, from_arrays) = calc("arrays.toml");
    let (lights, from_lights) = calc("arrays-written-out.toml");
    assert_eq!(arrays.lights.len(), 10);
    assert_eq!(arrays.lights, lights.lights);
    assert_eq!(from_arrays.len(), 1);
    let mean = from_arrays[0].iter().sum::<f64>() / from_arrays[0].len() as f64;
    assert!(mean > 10.0, "{mean} lx");
    assert_eq!(from_arrays, from_lights);
}
