//! The shaders as the GPU receives them: every composed module parses and validates with naga on
//! the CPU (no adapter needed), every file in `shaders/` is part of a composition, and every
//! prefix of the forward composition validates on its own (a module uses only what the modules
//! before it define, as `gonio_render::shaders` documents).

use gonio_render::shaders;

fn validate(name: &str, source: &str) -> naga::Module {
    let module = naga::front::wgsl::parse_str(source)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
    module
}

#[test]
fn the_composed_shaders_validate_and_have_their_entry_points() {
    for (name, source, entries) in [
        (
            "forward",
            shaders::forward(),
            vec!["vs_main", "fs_main", "vs_face", "fs_face"],
        ),
        (
            "shadow depth",
            shaders::shadow_depth(),
            vec!["vs_depth", "fs_depth", "vs_clear"],
        ),
        ("display", shaders::display(), vec!["vs_main", "fs_main"]),
    ] {
        let module = validate(name, &source);
        let found: Vec<&str> = module
            .entry_points
            .iter()
            .map(|e| e.name.as_str())
            .collect();
        assert_eq!(found, entries, "{name}");
    }
    // The forward shader's pipelines are specialised by these constants (pass/forward.rs sets
    // each; a pipeline given one the shader lacks is refused).
    let module = validate("forward", &shaders::forward());
    let names: Vec<&str> = module
        .overrides
        .iter()
        .filter_map(|(_, o)| o.name.as_deref())
        .collect();
    for name in [
        "SHADING",
        "SHADOWS",
        "AREA",
        "CLUSTERED",
        "TEXTURED",
        "INDIRECT",
    ] {
        assert!(names.contains(&name), "{name} in {names:?}");
    }
}

#[test]
fn each_module_needs_only_the_modules_before_it() {
    // Slots + common, + light, + brdf: each prefix is a valid module by itself.
    let slots = gonio_render::gpu::bindings::wgsl_slots();
    let mut source = slots.clone();
    for (name, text) in &shaders::FORWARD_MODULES[..shaders::FORWARD_MODULES.len() - 1] {
        source.push('\n');
        source.push_str(text);
        validate(name, &source);
    }
}

#[test]
fn every_file_in_shaders_is_composed() {
    let mut on_disk = gonio_testkit::file_names(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders"),
    );
    on_disk.retain(|n| n.ends_with(".wgsl"));
    let mut composed: Vec<String> = shaders::FORWARD_MODULES
        .iter()
        .chain(&shaders::SHADOW_DEPTH_MODULES)
        .chain(&shaders::DISPLAY_MODULES)
        .map(|(n, _)| n.to_string())
        .collect();
    composed.sort();
    composed.dedup();
    assert_eq!(on_disk, composed, "a shader file that no pass composes");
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
    // And a module that uses a later module's names does not parse alone.
    assert!(naga::front::wgsl::parse_str(shaders::FORWARD).is_err());
}
