//! A scene bundle (`gonio_fuzz::split_bundle`: the scene TOML and the files it names, OBJ, MTL,
//! LDT images and photometry) parsed and loaded through `MemoryAssets`, all on the CPU.
#![no_main]

use gonio_render::{MemoryAssets, Scene};
use libfuzzer_sys::fuzz_target;

/// Bakes of photometric files happen at `[render] ldt_size` (up to 8192²): legitimate, but far
/// too slow for a fuzzer's millions of runs, so the harness caps it; the bake code is the same.
const MAX_FUZZ_LDT_SIZE: u32 = 32;

fuzz_target!(|data: &[u8]| {
    let (scene, files) = gonio_fuzz::split_bundle(data);
    let Ok(text) = std::str::from_utf8(scene) else {
        return;
    };
    let mut assets = MemoryAssets::new();
    for (name, bytes) in files {
        assets.insert(String::from_utf8_lossy(name).into_owned(), bytes);
    }
    let Ok(mut desc) = gonio_render::scene::parse_scene(text, "scene.toml") else {
        return;
    };
    desc.render.ldt_size = desc.render.ldt_size.min(MAX_FUZZ_LDT_SIZE);
    if let Ok(scene) = Scene::from_desc(desc, "scene.toml", &assets) {
        gonio_fuzz::check_scene(&scene);
    }
});
