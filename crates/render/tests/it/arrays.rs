//! An `[[array]]` renders exactly what the same lights written out as `[[light]]` tables do:
//! identical illuminance at every pixel of `fixtures/scene-files/valid/arrays.toml` and of
//! `arrays-written-out.toml`, its members placed by hand.

use std::path::Path;

use crate::common;
use gonio_render::*;

fn illuminance(r: &Renderer, name: &str) -> HdrImage {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scene-files/valid");
    let text = std::fs::read_to_string(dir.join(name)).unwrap();
    let assets = move |p: &Path| std::fs::read(dir.join(p));
    let scene = Scene::load(&text, name, &assets).unwrap();
    assert_eq!(scene.lights.len(), 10);
    let gpu = r.upload(&scene, scene.desc.render.ldt_size).unwrap();
    let out = common::out(64);
    let frame = FrameSettings::from_desc(&scene.desc);
    r.render_image(&gpu, &frame, &out).unwrap().illuminance
}

#[test]
fn an_array_renders_the_same_illuminance_as_its_lights_written_out() {
    let r = common::renderer();
    let arrays = illuminance(&r, "arrays.toml");
    let lights = illuminance(&r, "arrays-written-out.toml");
    let lit = arrays.pixels.iter().filter(|p| p[1] > 1.0).count();
    assert!(lit > arrays.pixels.len() / 4, "{lit} pixels above 1 lx");
    assert_eq!(arrays.pixels, lights.pixels);
}
