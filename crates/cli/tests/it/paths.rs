//! Every repository path that `ARCHITECTURE.md` and the guide (`README.md`, `docs/**/*.md`) name
//! exists, so a moved or deleted file cannot leave the map or the guide pointing at nothing.
//!
//! Which inline code spans (outside fences) are paths, and where they are looked up:
//!
//! - A span is a candidate when it is one word with no placeholder in it (`<kind>`, `…`, `$VAR`,
//!   `~`, `**`). `*` stands for any part of one name and `{a,b}` for either, as in a shell.
//! - **Rooted**: a candidate whose first component is one of the repository's top folders
//!   ([`TOP`]) is resolved against the repository root, wherever it is named, except the folders
//!   that cargo and cargo-fuzz make ([`GENERATED`]).
//! - **In the code map** (`ARCHITECTURE.md`'s "Code map", one bullet per crate or folder, the
//!   bullet's first span naming it): a candidate that ends in `/` or in a known extension
//!   ([`EXTENSIONS`]), with or without `/`, may also be named relative to the bullet's folder,
//!   its `src/`, or a folder the same bullet names (`gpu/clusters.rs` in the renderer's bullet is
//!   `crates/render/src/gpu/clusters.rs`, `common.wgsl` is in its `shaders/`); a bare file name
//!   (`photometric.rs`) may be anywhere below those folders. It must resolve in one of them.
//! - Everything else (an output an example writes, `cd/m²`) is not checked.
//!
//! Links (`[text](path)`) are the guide test's: it checks the guide's, and this module runs the
//! same check on `ARCHITECTURE.md`'s.

use std::path::{Path, PathBuf};

use crate::repo;

/// The repository's top folders that the documents name paths under.
const TOP: &[&str] = &[
    "crates", "docs", "fixtures", "fonts", "fuzz", "shaders", "tests", "xtask",
];

/// Folders that tools make and git ignores: named in the guide, absent from a clean clone.
const GENERATED: &[&str] = &["fuzz/corpus/", "fuzz/artifacts/", "fuzz/coverage/"];

/// Extensions that make a span with no top folder a path (in the code map).
const EXTENSIONS: &[&str] = &[
    "rs", "wgsl", "md", "toml", "tsv", "json", "obj", "mtl", "ies", "ldt", "hdr", "exr", "png",
    "svg", "html",
];

/// A path named in a document, with what it may be relative to.
#[derive(Debug)]
struct Named {
    /// `FILE:LINE`.
    at: String,
    /// The span as written.
    path: String,
    /// Folders it may be relative to (besides the root, for a rooted path), from the root.
    bases: Vec<PathBuf>,
    /// A bare file name: it may be anywhere below `bases`.
    bare: bool,
}

/// The pieces between single backticks of a line.
fn spans(line: &str) -> impl Iterator<Item = &str> {
    line.split('`').skip(1).step_by(2).filter(|s| !s.is_empty())
}

/// Whether `span` can be a path at all: one word, no placeholder, not a URL or absolute path.
fn candidate(span: &str) -> bool {
    !span.contains(char::is_whitespace)
        && !["<", ">", "…", "$", "~", "**", "://", "::"]
            .iter()
            .any(|p| span.contains(p))
        && !span.starts_with('/')
        && (span.contains('/') || span.contains('.'))
}

/// A rooted span: its first component is a top folder.
fn rooted(span: &str) -> bool {
    TOP.contains(&span.split('/').next().unwrap_or(""))
}

/// A span that looks like a file or folder: ends in `/` or in a known extension.
fn looks_like_path(span: &str) -> bool {
    let last = span.trim_end_matches('/').rsplit('/').next().unwrap_or("");
    span.ends_with('/')
        || last
            .rsplit_once('.')
            .is_some_and(|(stem, ext)| !stem.is_empty() && EXTENSIONS.contains(&ext))
}

/// The paths `text` (the document `name`, from the root) names, by the rules of the module doc.
fn named_paths(root: &Path, name: &str, text: &str) -> Vec<Named> {
    let code_map = name == "ARCHITECTURE.md";
    let mut out = Vec::new();
    let mut section = String::new();
    // The code map's bullet being read: its folder and the folders it names.
    let mut bullet: Option<Vec<PathBuf>> = None;
    let mut pending: Vec<(String, String)> = Vec::new();
    let flush = |bullet: &Option<Vec<PathBuf>>,
                 pending: &mut Vec<(String, String)>,
                 out: &mut Vec<Named>| {
        for (at, span) in pending.drain(..) {
            let bases = bullet.clone().unwrap_or_default();
            let in_bullet = bullet.is_some() && looks_like_path(&span);
            if rooted(&span) || in_bullet {
                out.push(Named {
                    at,
                    bare: in_bullet && !span.trim_end_matches('/').contains('/'),
                    path: span,
                    bases,
                });
            }
        }
    };
    for (n, line) in crate::guide::parse_markdown(name, text).prose {
        let at = format!("{name}:{n}");
        let starts_bullet = line.starts_with("- ");
        let continues = line.starts_with("  ") && !line.trim().is_empty();
        if line.starts_with('#') {
            section = line.trim_start_matches('#').trim().to_owned();
        }
        if !continues {
            flush(&bullet, &mut pending, &mut out);
            bullet = None;
        }
        if code_map && section == "Code map" && starts_bullet {
            // The bullet's first span is its folder (or a file at the root: then the root).
            let first = spans(&line).next().unwrap_or("").trim_end_matches('/');
            let folder = if root.join(first).is_dir() {
                PathBuf::from(first)
            } else {
                PathBuf::new()
            };
            bullet = Some(vec![folder.join("src"), folder]);
        }
        for span in spans(&line).filter(|s| candidate(s)) {
            if let Some(bases) = bullet.as_mut()
                && rooted(span)
                && span.ends_with('/')
            {
                bases.push(PathBuf::from(span));
            }
            pending.push((at.clone(), span.to_owned()));
        }
    }
    flush(&bullet, &mut pending, &mut out);
    out
}

/// `{a,b}` expanded, as a shell does.
fn expand(path: &str) -> Vec<String> {
    let Some(open) = path.find('{') else {
        return vec![path.to_owned()];
    };
    let Some(close) = path[open..].find('}').map(|k| open + k) else {
        return vec![path.to_owned()];
    };
    path[open + 1..close]
        .split(',')
        .flat_map(|alt| expand(&format!("{}{alt}{}", &path[..open], &path[close + 1..])))
        .collect()
}

/// Whether `name` matches `pattern`, where `*` stands for any part of a name.
fn matches(pattern: &str, name: &str) -> bool {
    let mut parts = pattern.split('*');
    let first = parts.next().unwrap_or("");
    let Some(mut rest) = name.strip_prefix(first) else {
        return false;
    };
    let parts: Vec<&str> = parts.collect();
    for (k, part) in parts.iter().enumerate() {
        if k + 1 == parts.len() {
            return rest.ends_with(part);
        }
        match rest.find(part) {
            Some(i) => rest = &rest[i + part.len()..],
            None => return false,
        }
    }
    rest.is_empty()
}

/// Whether `path` (`*` allowed within a name; a trailing `/` asks for a folder) exists below
/// `dir`.
fn exists(dir: &Path, path: &str) -> bool {
    let folder = path.ends_with('/');
    let components: Vec<&str> = path.trim_end_matches('/').split('/').collect();
    fn walk(dir: &Path, components: &[&str], folder: bool) -> bool {
        let Some((first, rest)) = components.split_first() else {
            return !folder || dir.is_dir();
        };
        if !first.contains('*') {
            let next = dir.join(first);
            return (next.exists() || next.is_symlink()) && walk(&next, rest, folder);
        }
        std::fs::read_dir(dir)
            .into_iter()
            .flatten()
            .flatten()
            .any(|e| {
                matches(first, &e.file_name().to_string_lossy()) && walk(&e.path(), rest, folder)
            })
    }
    walk(dir, &components, folder)
}

/// Whether a file called `name` lies anywhere below `dir` (not in `target/` or hidden folders).
fn below(dir: &Path, name: &str) -> bool {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return false;
    };
    entries.flatten().any(|e| {
        let file = e.file_name().to_string_lossy().into_owned();
        let path = e.path();
        matches(name, &file)
            || (path.is_dir() && file != "target" && !file.starts_with('.') && below(&path, name))
    })
}

/// Whether `named` resolves, by the rules of the module doc.
fn resolves(root: &Path, named: &Named) -> bool {
    expand(&named.path).iter().all(|p| {
        (rooted(p) && exists(root, p))
            || named.bases.iter().any(|b| {
                let base = root.join(b);
                exists(&base, p) || (named.bare && b != Path::new("") && below(&base, p))
            })
    })
}

/// What `files` (each `(path from the root, text)`) name that does not exist below `root`, as
/// `FILE:LINE: PATH` lines; and how many paths were checked.
fn missing(root: &Path, files: &[(String, String)]) -> (Vec<String>, usize) {
    let mut problems = Vec::new();
    let mut checked = 0;
    for (name, text) in files {
        for named in named_paths(root, name, text) {
            if GENERATED.iter().any(|g| named.path.starts_with(g)) {
                continue;
            }
            checked += 1;
            if !resolves(root, &named) {
                problems.push(format!(
                    "{}: `{}`: no such file or folder",
                    named.at, named.path
                ));
            }
        }
    }
    (problems, checked)
}

/// `ARCHITECTURE.md` and the guide, with their text.
fn documents() -> Vec<(String, String)> {
    let root = repo();
    let text = std::fs::read_to_string(root.join("ARCHITECTURE.md")).expect("ARCHITECTURE.md");
    let mut files = vec![("ARCHITECTURE.md".to_owned(), text)];
    files.extend(crate::guide::guide());
    files
}

#[test]
fn every_path_the_architecture_and_the_guide_name_exists() {
    let files = documents();
    let (problems, checked) = missing(&repo(), &files[..1]);
    // The code map names well over a hundred files and folders; far fewer means the rules no
    // longer see them.
    assert!(
        checked > 150,
        "only {checked} paths found in ARCHITECTURE.md"
    );
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    let broken = crate::guide::check_links(&repo(), &files[..1]);
    assert!(broken.is_empty(), "{}", broken.join("\n"));
    let (problems, checked) = missing(&repo(), &files[1..]);
    assert!(checked > 40, "only {checked} paths found in the guide");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn a_missing_path_is_caught_rooted_or_relative_to_its_crate() {
    let root = tempfile::tempdir().unwrap();
    for f in [
        "crates/render/src/gpu/clusters.rs",
        "crates/render/tests/it/shadows.rs",
        "shaders/light.wgsl",
        "fixtures/ies/valid/a.ies",
        "fixtures/ldt/valid/b.hdr",
    ] {
        let p = root.path().join(f);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, "").unwrap();
    }
    let map = "# A\n\n## Code map\n\n\
        - `crates/render` (`gonio-render`): `gpu/clusters.rs` and `gpu/clustrs.rs`, the\n  \
          shaders of `shaders/`: `light.wgsl`, `lihgt.wgsl`; tests `shadows.rs`, `shadow.rs`;\n  \
          `cd/m²` and `gonio_render::Renderer` are no paths.\n\
        - `fixtures/`: `fixtures/{ies,ldt}/valid/` and `fixtures/*/invalid/`.\n\n\
        ## Invariants\n\n- `gpu/clustrs.rs` outside the map is not checked; `crates/nope/` is.\n";
    let guide = "See `crates/render/src/gpu/clusters.rs`, `docs/nope.md`, `out/room.png`,\n\
        `fixtures/<kind>/` and `fuzz/corpus/x/`.\n\n```sh\ncat crates/fenced/away.rs\n```\n";
    let files = [
        ("ARCHITECTURE.md".to_owned(), map.to_owned()),
        ("docs/page.md".to_owned(), guide.to_owned()),
    ];
    let (problems, checked) = missing(root.path(), &files);
    assert_eq!(
        problems,
        [
            "ARCHITECTURE.md:5: `gpu/clustrs.rs`: no such file or folder",
            "ARCHITECTURE.md:6: `lihgt.wgsl`: no such file or folder",
            "ARCHITECTURE.md:6: `shadow.rs`: no such file or folder",
            "ARCHITECTURE.md:8: `fixtures/*/invalid/`: no such file or folder",
            "ARCHITECTURE.md:12: `crates/nope/`: no such file or folder",
            "docs/page.md:1: `docs/nope.md`: no such file or folder",
        ]
    );
    // The bullets' own folders, the six above and the ones that exist: `crates/render`,
    // `gpu/clusters.rs`, `shaders/`, `light.wgsl`, `shadows.rs`, `fixtures/`,
    // `fixtures/{ies,ldt}/valid/`, and the guide's `crates/render/src/gpu/clusters.rs`.
    assert_eq!(checked, 14);
}

#[test]
fn braces_expand_and_stars_match_within_a_name() {
    assert_eq!(expand("a/{b,c}/d"), ["a/b/d", "a/c/d"]);
    assert_eq!(
        expand("x/{p,q}/{1,2}"),
        ["x/p/1", "x/p/2", "x/q/1", "x/q/2"]
    );
    assert!(matches("shadow*.wgsl", "shadow_atlas.wgsl"));
    assert!(matches("shadow*.wgsl", "shadow.wgsl"));
    assert!(!matches("shadow*.wgsl", "light.wgsl"));
    assert!(matches("*", "anything"));
    assert!(matches("short-colour.*", "short-colour.toml"));
    assert!(!matches("a*b*c", "acb"));
}
