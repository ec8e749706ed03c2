//! Every WGSL file in `shaders/` parses and validates with naga, on the CPU (no adapter needed).

use std::path::Path;

#[test]
fn every_wgsl_file_validates() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders");
    let mut checked = Vec::new();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("wgsl") {
            continue;
        }
        let source = std::fs::read_to_string(&path).unwrap();
        let module = naga::front::wgsl::parse_str(&source)
            .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&source)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&source)));
        checked.push(path.file_name().unwrap().to_string_lossy().into_owned());
    }
    checked.sort();
    // The renderer embeds these two; a rename must update both the code and this list.
    assert_eq!(checked, ["scene.wgsl", "tonemap.wgsl"]);
}

#[test]
fn embedded_shaders_are_the_files_on_disk() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shaders");
    assert_eq!(
        std::fs::read_to_string(dir.join("scene.wgsl")).unwrap(),
        gonio_render::gpu::SCENE_WGSL
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("tonemap.wgsl")).unwrap(),
        gonio_render::gpu::TONEMAP_WGSL
    );
}

#[test]
fn a_broken_shader_is_caught() {
    // The validator is not a rubber stamp: a type error fails.
    let module = naga::front::wgsl::parse_str("fn f() -> f32 { return vec2<f32>(1.0); }").unwrap();
    let r = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module);
    assert!(r.is_err());
}
