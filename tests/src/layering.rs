//! The crate graph keeps its layers: the CPU crates build without a GPU stack.
//!
//! `gonio-scene` is the CPU scene model under the renderer so that the shadow rays, the
//! interreflections and the calculation grids, which are CPU code, never compile wgpu or naga
//! to get a mesh or a light. Read from `cargo metadata` (the resolved graph, normal
//! dependencies only: dev-dependencies may use the GPU in tests) rather than from the manifests,
//! so a dependency that arrives through another crate counts too.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::{Path, PathBuf};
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
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../crates/render/shaders");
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

/// A source file's module path inside its crate: `src/gpu/clusters.rs` → `gpu::clusters`,
/// `src/gpu/mod.rs` → `gpu`, `src/lib.rs` → the root (empty).
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("mod" | "lib" | "main")
    ) {
        parts.pop();
    }
    parts
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The modules (files) each file of the crate at `src` names through `crate::…` or `super::…`
/// paths in its code (comments and its `mod tests` left out: a doc link or a test is no
/// dependency), each resolved to the longest prefix that is a file; a file's own ancestors
/// (whose `mod.rs` declares it) are not counted.
fn file_imports(src: &Path) -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let modules: BTreeSet<Vec<String>> = files.iter().map(|f| module_of(src, f)).collect();
    let mut graph = BTreeMap::new();
    for file in &files {
        let me = module_of(src, file);
        let text = std::fs::read_to_string(file).unwrap();
        let code = text.split("#[cfg(test)]\nmod tests").next().unwrap_or("");
        let mut names = BTreeSet::new();
        for line in code.lines() {
            let line = line.split("//").next().unwrap_or("");
            for (start, base) in [("crate::", 0usize), ("super::", 1)] {
                for (i, _) in line.match_indices(start) {
                    let before = line[..i].chars().next_back();
                    if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                        continue;
                    }
                    let mut target: Vec<String> = if base == 0 {
                        Vec::new()
                    } else {
                        me[..me.len().saturating_sub(1)].to_vec()
                    };
                    let rest = &line[i + start.len()..];
                    for seg in rest.split("::") {
                        let seg: String = seg
                            .chars()
                            .take_while(|c| c.is_alphanumeric() || *c == '_')
                            .collect();
                        if seg.is_empty() || !seg.starts_with(|c: char| c.is_lowercase()) {
                            break;
                        }
                        target.push(seg);
                    }
                    while !target.is_empty() && !modules.contains(&target) {
                        target.pop();
                    }
                    if !target.is_empty() && target != me && !me.starts_with(&target) {
                        names.insert(target);
                    }
                }
            }
        }
        graph.insert(me, names);
    }
    graph
}

/// The strongly connected components of more than one file (Tarjan's algorithm).
fn circles(graph: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Vec<Vec<String>> {
    struct Walk<'a> {
        graph: &'a BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        index: HashMap<&'a [String], (usize, usize)>,
        stack: Vec<&'a [String]>,
        on_stack: BTreeSet<&'a [String]>,
        found: Vec<Vec<String>>,
    }
    fn visit<'a>(w: &mut Walk<'a>, v: &'a [String]) {
        let n = w.index.len();
        w.index.insert(v, (n, n));
        w.stack.push(v);
        w.on_stack.insert(v);
        for t in w.graph.get(v).into_iter().flatten() {
            let t = t.as_slice();
            if !w.index.contains_key(t) {
                visit(w, t);
                let low = w.index[t].1.min(w.index[v].1);
                w.index.get_mut(v).unwrap().1 = low;
            } else if w.on_stack.contains(t) {
                let low = w.index[t].0.min(w.index[v].1);
                w.index.get_mut(v).unwrap().1 = low;
            }
        }
        if w.index[v].0 == w.index[v].1 {
            let mut component = Vec::new();
            loop {
                let x = w.stack.pop().unwrap();
                w.on_stack.remove(x);
                component.push(if x.is_empty() {
                    "lib".into()
                } else {
                    x.join("::")
                });
                if x == v {
                    break;
                }
            }
            if component.len() > 1 {
                component.sort();
                w.found.push(component);
            }
        }
    }
    let mut w = Walk {
        graph,
        index: HashMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        found: Vec::new(),
    };
    for v in graph.keys() {
        if !w.index.contains_key(v.as_slice()) {
            visit(&mut w, v);
        }
    }
    w.found
}

#[test]
fn no_file_imports_another_that_imports_it_back() {
    // The check sees a circle where there is one.
    let dir = tempfile_dir();
    std::fs::create_dir_all(dir.join("src/gpu")).unwrap();
    std::fs::write(dir.join("src/lib.rs"), "mod gpu;\n").unwrap();
    std::fs::write(dir.join("src/gpu/mod.rs"), "mod a;\nmod b;\n").unwrap();
    std::fs::write(dir.join("src/gpu/a.rs"), "use super::b::B; // crate::lib\n").unwrap();
    std::fs::write(
        dir.join("src/gpu/b.rs"),
        "pub struct B(crate::gpu::a::A);\n",
    )
    .unwrap();
    assert_eq!(
        circles(&file_imports(&dir.join("src"))),
        vec![vec!["gpu::a".to_string(), "gpu::b".to_string()]]
    );
    std::fs::remove_dir_all(&dir).unwrap();

    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut crates: Vec<PathBuf> = std::fs::read_dir(root.join("crates"))
        .unwrap()
        .map(|e| e.unwrap().path().join("src"))
        .collect();
    crates.push(root.join("xtask/src"));
    crates.sort();
    let mut found = Vec::new();
    for src in &crates {
        for c in circles(&file_imports(src)) {
            found.push(format!("{}: {}", src.display(), c.join(" → ")));
        }
    }
    assert!(crates.len() > 10);
    assert!(found.is_empty(), "import circles:\n{}", found.join("\n"));
}

/// A fresh folder under the system's temporary directory for this test alone.
fn tempfile_dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gonio-layering-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}
