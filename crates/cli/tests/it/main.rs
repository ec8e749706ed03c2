//! gonio-cli's integration tests, one test binary with a module per command (each separate
//! binary would link wgpu again): the real `gonio` and `ies2ldt` binaries on the fixtures,
//! checking what they write, print and exit with.
//!
//! They live in the `gonio-cli` package because cargo only tells a package's own tests where
//! its binaries are (`CARGO_BIN_EXE_gonio`), which keeps `cargo test --workspace` on a clean
//! clone working without guessing target directories.

use std::path::Path;
use std::process::{Command, Output};

mod calc;
mod catalogue;
mod eulumdat;
mod fill;
mod gltf;
mod guide;
mod hostile;
mod ies2ldt;
mod indirect;
mod info;
mod ldt_info;
mod limits;
mod lumens;
mod new;
mod paths;
mod project_report;
mod render;
mod report;
mod setup;
mod view;

pub use gonio_testkit::{file_names, repo};

/// The `gonio` binary, on the CI adapter (lavapipe unless `WGPU_BACKEND` says otherwise).
pub fn gonio_command() -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_gonio"));
    if std::env::var_os("WGPU_BACKEND").is_none() {
        cmd.env("WGPU_BACKEND", "vulkan");
    }
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        cmd.env("XDG_RUNTIME_DIR", "/tmp");
    }
    // Interreflection transfers are cached outside the user's own cache folder.
    cmd.env("GONIO_CACHE_DIR", test_cache_dir());
    cmd
}

/// This run's interreflection cache: one folder per test process, so no run reads another's
/// transfers, under cargo's own scratch folder for tests. The folders of earlier runs whose
/// process has ended are removed first: each holds about 150 MB, and they used to pile up in
/// `/tmp` run after run.
fn test_cache_dir() -> &'static Path {
    static DIR: std::sync::OnceLock<std::path::PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let parent = Path::new(env!("CARGO_TARGET_TMPDIR"));
        if let Ok(entries) = std::fs::read_dir(parent) {
            for entry in entries.flatten() {
                let name = entry.file_name();
                let pid = name
                    .to_str()
                    .and_then(|n| n.strip_prefix("gonio-test-cache-"));
                // A process that still runs (`/proc/PID` exists) may be another run using it.
                let ended = pid.is_some_and(|p| !Path::new("/proc").join(p).exists());
                if ended && Path::new("/proc/self").exists() {
                    let _ = std::fs::remove_dir_all(entry.path());
                }
            }
        }
        parent.join(format!("gonio-test-cache-{}", std::process::id()))
    })
}

/// Runs `gonio ARGS…` to the end.
pub fn gonio(args: &[&str]) -> Output {
    gonio_command().args(args).output().expect("run gonio")
}

/// `gonio info PATH --json`, which must succeed, as the JSON object it prints.
pub fn info_json(path: &Path) -> serde_json::Value {
    let out = gonio(&["info", path.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(0), "stderr: {}", stderr(&out));
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

/// What a finished command wrote on stderr.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs poppler's `PROGRAM ARGS… PDF` (`pdftotext`, `pdffonts`), which must succeed, and returns
/// what it printed.
pub fn poppler(program: &str, args: &[&str], pdf: &Path) -> String {
    let out = Command::new(program)
        .args(args)
        .arg(pdf)
        .args(if program == "pdftotext" {
            &["-"][..]
        } else {
            &[]
        })
        .output()
        .unwrap_or_else(|e| panic!("run {program} (apt-get install poppler-utils): {e}"));
    assert!(out.status.success(), "{program}: {}", stderr(&out));
    String::from_utf8(out.stdout).expect("UTF-8 text")
}

/// The PDF's text as pdftotext reads it (`-layout`: each cell of a table stays a word of its
/// own), split into its words.
pub fn pdf_words(pdf: &Path) -> Vec<String> {
    poppler("pdftotext", &["-layout"], pdf)
        .split_whitespace()
        .map(str::to_owned)
        .collect()
}

/// Checks the PDF's fonts as pdffonts lists them: every one embedded (and a subset), DejaVu Sans
/// among them.
pub fn assert_fonts_embedded(pdf: &Path) {
    let list = poppler("pdffonts", &[], pdf);
    // name, type, encoding, emb, sub, uni, object ID: two heading lines, then a font a line.
    let fonts: Vec<&str> = list.lines().skip(2).collect();
    assert!(
        fonts.iter().any(|l| l.contains("DejaVuSans")),
        "no DejaVu Sans: {list}"
    );
    for l in &fonts {
        let cols: Vec<&str> = l.split_whitespace().collect();
        let n = cols.len();
        assert!(n >= 7, "{l}");
        // emb, sub, uni are the 4th, 3rd and 2nd columns from the object ID's two.
        assert_eq!(cols[n - 5], "yes", "not embedded: {l}");
    }
}

/// A scratch copy of every file of `fixtures/scenes/NAME`, for tests that write beside a scene.
pub fn copy_of_fixture_scene(name: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for e in std::fs::read_dir(repo().join("fixtures/scenes").join(name)).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), dir.path().join(e.file_name())).unwrap();
    }
    dir
}
