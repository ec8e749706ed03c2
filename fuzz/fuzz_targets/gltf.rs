//! A glTF model (JSON or GLB) read into a mesh, its external buffers and images absent (so
//! those paths are refusals): every accepted model has whole triangles, indices in range,
//! materials that exist and finite positions, normals and reflectances.
#![no_main]

use std::path::Path;

use gonio_render::{MemoryAssets, Mesh, Transform};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut mesh = Mesh::new();
    let assets = MemoryAssets::new();
    if mesh
        .add_gltf(data, Path::new("model.gltf"), &Transform::default(), &assets)
        .is_ok()
    {
        gonio_fuzz::check_mesh(&mesh);
        for v in &mesh.vertices {
            let all = v.position.iter().chain(&v.normal);
            assert!(all.copied().all(f32::is_finite), "vertex {v:?}");
        }
    } else {
        // Nothing half-loaded: a refused model leaves the mesh as it was.
        assert_eq!(mesh.triangle_count(), 0, "a refused model added triangles");
        assert_eq!(mesh.materials.len(), 1, "a refused model added materials");
    }
});
