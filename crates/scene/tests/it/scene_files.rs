//! The scene-file fixtures: every file in `fixtures/scene-files/valid/` loads (with the one
//! warning its first line announces, if it announces one: `# expect warning: TEXT`); every file in
//! `fixtures/scene-files/invalid/` fails with an error naming the file, the line and the key that
//! its first line announces (`# expect: line N, key K`).

use gonio_scene::{Error, Scene};
use std::path::{Path, PathBuf};

fn dir(kind: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/scene-files")
        .join(kind)
}

fn load(path: &Path) -> Result<Scene, Error> {
    let text = std::fs::read_to_string(path).unwrap();
    let root = path.parent().unwrap().to_path_buf();
    let assets = move |p: &Path| std::fs::read(root.join(p));
    Scene::load(&text, &path.display().to_string(), &assets)
}

fn toml_files(kind: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir(kind))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn valid_scene_files_load() {
    let files = toml_files("valid");
    assert!(!files.is_empty());
    for path in files {
        let scene = load(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            scene.mesh.triangle_count() > 0 && !scene.lights.is_empty(),
            "{}",
            path.display()
        );
        // A scene that loads despite a broken file it names says so in its first line
        // (`# expect warning: TEXT`); every other valid scene loads without warnings.
        let text = std::fs::read_to_string(&path).unwrap();
        match text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# expect warning: "))
        {
            Some(want) => assert!(
                scene.warnings.len() == 1 && scene.warnings[0].contains(want),
                "{}: expected one warning containing `{want}`, got {:?}",
                path.display(),
                scene.warnings
            ),
            None => assert!(scene.warnings.is_empty(), "{:?}", scene.warnings),
        }
    }
}

#[test]
fn invalid_scene_files_fail_naming_file_line_and_key() {
    let files = toml_files("invalid");
    assert!(files.len() >= 10, "{} invalid fixtures", files.len());
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        let header = text.lines().next().unwrap();
        let spec = header
            .strip_prefix("# expect: line ")
            .unwrap_or_else(|| panic!("{}: no expect header", path.display()));
        let (line, key) = spec.split_once(", key ").unwrap();
        let line: usize = line.parse().unwrap();
        match load(&path) {
            Err(Error::Scene {
                file,
                location,
                key: got,
                message,
            }) => {
                assert_eq!(file, path.display().to_string());
                assert_eq!(
                    (location.line, got.as_str()),
                    (line, key),
                    "{}: {message}",
                    path.display()
                );
                let shown = Error::Scene {
                    file: file.clone(),
                    location,
                    key: got,
                    message,
                }
                .to_string();
                assert!(shown.starts_with(&format!("{file}:{line}:")), "{shown}");
                assert!(shown.contains(key), "{shown}");
            }
            Err(e @ Error::SceneAsset { .. }) => {
                let Error::SceneAsset {
                    file,
                    location,
                    key: got,
                    ..
                } = &e
                else {
                    unreachable!()
                };
                // A file the scene names cannot be read: the scene's line and key, and the
                // reader's error kept as the cause.
                assert_eq!(file, &path.display().to_string());
                assert_eq!((location.line, got.as_str()), (line, key), "{e}");
                let cause = std::error::Error::source(&e).expect("the I/O error is kept");
                assert!(cause.downcast_ref::<std::io::Error>().is_some(), "{cause}");
                assert!(e.to_string().starts_with(&format!("{file}:{line}:")), "{e}");
            }
            Err(other) => panic!("{}: expected a scene error, got: {other}", path.display()),
            Ok(_) => panic!("{}: loaded but should fail", path.display()),
        }
    }
}
