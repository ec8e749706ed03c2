//! The crate graph keeps its layers: the CPU crates build without a GPU stack.
//!
//! `gonio-scene` is the CPU scene model under the renderer so that the shadow rays, the
//! interreflections and the calculation grids, which are CPU code, never compile wgpu or naga
//! to get a mesh or a light. Read from `cargo metadata` (the resolved graph, normal
//! dependencies only: dev-dependencies may use the GPU in tests) rather than from the manifests,
//! so a dependency that arrives through another crate counts too.

use std::collections::{BTreeSet, HashMap};
use std::process::Command;

/// The graph as package name → the names of its normal (non-dev, non-build) dependencies.
fn normal_dependencies() -> HashMap<String, Vec<String>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--locked"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let names: HashMap<&str, &str> = meta["packages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p["id"].as_str().unwrap(), p["name"].as_str().unwrap()))
        .collect();
    meta["resolve"]["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|node| {
            let deps = node["deps"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|d| {
                    d["dep_kinds"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .any(|k| k["kind"].is_null())
                })
                .map(|d| names[d["pkg"].as_str().unwrap()].to_string())
                .collect();
            (names[node["id"].as_str().unwrap()].to_string(), deps)
        })
        .collect()
}

/// Every package `root` needs to build, itself excluded.
fn closure(graph: &HashMap<String, Vec<String>>, root: &str) -> BTreeSet<String> {
    let mut seen = BTreeSet::new();
    let mut todo = vec![root.to_string()];
    while let Some(p) = todo.pop() {
        for d in graph.get(&p).into_iter().flatten() {
            if seen.insert(d.clone()) {
                todo.push(d.clone());
            }
        }
    }
    seen
}

#[test]
fn the_cpu_crates_build_without_wgpu_or_naga() {
    let graph = normal_dependencies();
    // The renderer itself needs wgpu: the check sees the GPU stack where it is.
    assert!(closure(&graph, "gonio-render").contains("wgpu"));
    for krate in [
        "gonio-scene",
        "gonio-raycast",
        "gonio-radiosity",
        "gonio-calc",
    ] {
        let needs = closure(&graph, krate);
        assert!(needs.contains("gonio-photometry"), "{krate}: {needs:?}");
        let gpu: Vec<&String> = needs
            .iter()
            .filter(|p| p.starts_with("wgpu") || *p == "naga" || *p == "gonio-render")
            .collect();
        assert!(gpu.is_empty(), "{krate} builds {gpu:?}");
    }
}

/// The renderer's shaders sit inside its crate, so a packaged `gonio-render` (what
/// `cargo package` would publish) compiles: `include_str!` reaches no file outside it.
#[test]
fn the_renderer_packages_its_shaders() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["package", "-p", "gonio-render", "--list", "--allow-dirty"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo package runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let listed: BTreeSet<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(str::to_string)
        .collect();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../crates/render/shaders");
    let mut shaders = 0;
    for entry in std::fs::read_dir(&dir).expect("crates/render/shaders") {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        if name.ends_with(".wgsl") {
            shaders += 1;
            assert!(
                listed.contains(&format!("shaders/{name}")),
                "{name} not packaged: {listed:?}"
            );
        }
    }
    assert!(shaders >= 9, "{shaders} shaders");
    // Every source file the crate includes is inside it: no `../` in an include.
    let src =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../crates/render/src/shaders.rs");
    let text = std::fs::read_to_string(src).unwrap();
    assert!(
        !text.contains("include_str!(\"../../"),
        "an include reaches outside the crate"
    );
}
