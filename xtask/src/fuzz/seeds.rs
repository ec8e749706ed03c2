//! The seeds of each target's corpus: the fixtures of its kind, small LDTs painted here in all
//! three formats, the IES fixtures' tilt data, scene bundles (a scene file with the files it
//! names, see [`bundle`]), and the one-byte mode seeds of the cache and catalogue harnesses.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use gonio_ldt::{Format, Ldt, Metadata};

use super::max_len;

/// Copies the target's seeds into its corpus folder (those not there yet); returns how many.
pub(super) fn seed(root: &Path, target: &str, corpus: &Path) -> Result<usize> {
    std::fs::create_dir_all(corpus)?;
    let mut added = 0;
    for (name, bytes) in seeds(root, target)? {
        let path = corpus.join(format!("seed-{name}"));
        if !path.exists() {
            std::fs::write(&path, bytes).with_context(|| format!("{}", path.display()))?;
            added += 1;
        }
    }
    Ok(added)
}

/// Every file under `dir` (recursively) whose name ends in one of `exts`, sorted.
fn files_with(dir: &Path, exts: &[&str]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for entry in
            std::fs::read_dir(&d).with_context(|| format!("cannot list {}", d.display()))?
        {
            let p = entry?.path();
            if p.is_dir() {
                todo.push(p);
            } else if p
                .extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| exts.iter().any(|x| e.eq_ignore_ascii_case(x)))
            {
                out.push(p);
            }
        }
    }
    out.sort();
    Ok(out)
}

/// A seed's name: its path under `fixtures/` with the separators flattened.
fn seed_name(root: &Path, path: &Path) -> String {
    let rel = path.strip_prefix(root.join("fixtures")).unwrap_or(path);
    rel.to_string_lossy().replace(['/', '\\'], "_")
}

/// The seeds of one target: (name, bytes).
fn seeds(root: &Path, target: &str) -> Result<Vec<(String, Vec<u8>)>> {
    let fixtures = root.join("fixtures");
    let read_all = |paths: Vec<PathBuf>| -> Result<Vec<(String, Vec<u8>)>> {
        paths
            .into_iter()
            .filter(|p| std::fs::metadata(p).is_ok_and(|m| m.len() as usize <= max_len(target)))
            .map(|p| Ok((seed_name(root, &p), std::fs::read(&p)?)))
            .collect()
    };
    let painted = |format: Format| -> Result<Vec<(String, Vec<u8>)>> {
        small_ldts()?
            .into_iter()
            .map(|(name, ldt)| {
                Ok((
                    format!("{name}.{}", format.extension()),
                    ldt.encode(format)?,
                ))
            })
            .collect()
    };
    Ok(match target {
        "ies" => read_all(files_with(&fixtures, &["ies"])?)?,
        // EULUMDAT files, not LDT images: `.ldt` is only ever EULUMDAT under fixtures/.
        "eulumdat" => read_all(files_with(&fixtures, &["ldt"])?)?,
        "tilt" => {
            let mut out = read_all(files_with(&fixtures, &["tlt"])?)?;
            // The tilt data of every `TILT=INCLUDE` file is a tilt file's contents.
            for p in files_with(&fixtures, &["ies"])? {
                let text = String::from_utf8_lossy(&std::fs::read(&p)?).into_owned();
                if let Some(at) = text.find("TILT=INCLUDE") {
                    let body = text[at + "TILT=INCLUDE".len()..].trim_start();
                    out.push((seed_name(root, &p) + ".tilt", body.as_bytes().to_vec()));
                }
            }
            out
        }
        "ldt_hdr" | "ldt_exr" | "ldt_png" => {
            let (ext, format) = match target {
                "ldt_hdr" => ("hdr", Format::Hdr),
                "ldt_exr" => ("exr", Format::Exr),
                _ => ("png", Format::Png),
            };
            let mut files = files_with(&fixtures.join("ldt"), &[ext])?;
            files.extend(files_with(&fixtures.join("scene-files"), &[ext])?);
            let mut out = read_all(files)?;
            out.extend(painted(format)?);
            out
        }
        "scene" => scene_seeds(root)?,
        // These harnesses build their valid file themselves (`fuzz/src/cache.rs`,
        // `fuzz/src/catalogue.rs`); a seed's first byte picks how the rest edits it.
        "radiosity_cache" => vec![
            ("raw".into(), vec![0]),
            ("restamped".into(), vec![1]),
            ("valid".into(), vec![2]),
        ],
        "catalogue" => vec![("raw".into(), vec![0]), ("valid".into(), vec![1])],
        // The hand-written glTF fixtures, valid and refused (see fixtures/gltf/SOURCES.md).
        "gltf" => read_all(files_with(&fixtures.join("gltf"), &["gltf", "glb"])?)?,
        other => bail!("no seeds for target `{other}`"),
    })
}

/// Small LDTs with metadata, so each image format's fuzzer starts from valid files of 1–4 KB
/// (the committed ones are up to 200 KB, where every execution is slow).
fn small_ldts() -> Result<Vec<(&'static str, Ldt)>> {
    let disc = |n: u32| -> Vec<[f32; 3]> {
        (0..n * n)
            .map(|k| {
                let (x, y) = ((k % n) as f32 + 0.5, (k / n) as f32 + 0.5);
                let r = ((x / n as f32 - 0.5).powi(2) + (y / n as f32 - 0.5).powi(2)).sqrt();
                let v = (1.0 - 2.0 * r).max(0.0);
                [v, v * 0.8, v * 0.6]
            })
            .collect()
    };
    let meta = Metadata {
        candela_scale: 1234.5,
        source: Some("gonio fuzz seed".into()),
        flux_lm: Some(800.0),
    };
    Ok(vec![
        ("painted-16", Ldt::new(16, disc(16), meta.clone())?),
        ("painted-32", Ldt::new(32, disc(32), Metadata::default())?),
    ])
}

/// The line that starts each file of a scene bundle; the fuzz target splits on it
/// (`gonio_fuzz::split_bundle` in `fuzz/src/lib.rs`).
pub const FILE_MARK: &str = "\n#@file ";

/// A scene bundle: the scene text, then each file as `\n#@file NAME\n` and its bytes.
pub fn bundle(scene: &str, files: &[(String, Vec<u8>)]) -> Vec<u8> {
    let mut out = scene.as_bytes().to_vec();
    for (name, bytes) in files {
        out.extend_from_slice(FILE_MARK.as_bytes());
        out.extend_from_slice(name.as_bytes());
        out.push(b'\n');
        out.extend_from_slice(bytes);
    }
    out
}

/// Files bigger than this are replaced in a bundle by a small file of the same kind.
const BUNDLE_FILE_MAX: usize = 16 * 1024;

/// One bundle per scene file under `fixtures/scene-files/` and `fixtures/scenes/`: the scene and
/// every file of its folder that it names in quotes, plus the MTL libraries its OBJ files name.
/// Large files are swapped for small ones of the same kind (the loader decides by content, so an
/// OpenEXR under a `.hdr` name still loads).
fn scene_seeds(root: &Path) -> Result<Vec<(String, Vec<u8>)>> {
    let fixtures = root.join("fixtures");
    let small_obj = std::fs::read(fixtures.join("scene-files/valid/floor.obj"))?;
    let small_ies = std::fs::read(fixtures.join("ies/valid/sweep-quadrant.ies"))?;
    let small_ldt = small_ldts()?.remove(0).1.encode(Format::Exr)?;
    let mut scenes = files_with(&fixtures.join("scene-files"), &["toml"])?;
    scenes.extend(files_with(&fixtures.join("scenes"), &["toml"])?);
    let mut out = Vec::new();
    for scene in scenes {
        let text = std::fs::read_to_string(&scene)?;
        let dir = scene.parent().context("a scene file has a folder")?;
        let mut files: Vec<(String, Vec<u8>)> = Vec::new();
        let add = |name: String, files: &mut Vec<(String, Vec<u8>)>| -> Result<()> {
            if files.iter().any(|(n, _)| *n == name) {
                return Ok(());
            }
            let path = dir.join(&name);
            let mut bytes = std::fs::read(&path)?;
            if bytes.len() > BUNDLE_FILE_MAX {
                let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
                bytes = match ext {
                    "obj" => small_obj.clone(),
                    "ies" | "ldt" => small_ies.clone(),
                    _ => small_ldt.clone(),
                };
            }
            files.push((name, bytes));
            Ok(())
        };
        for entry in std::fs::read_dir(dir)? {
            let p = entry?.path();
            let name = p
                .file_name()
                .unwrap_or_default()
                .to_string_lossy()
                .into_owned();
            if p.is_file() && p != scene && text.contains(&format!("\"{name}\"")) {
                add(name, &mut files)?;
            }
        }
        let mtls: Vec<String> = files
            .iter()
            .filter(|(n, _)| n.ends_with(".obj"))
            .flat_map(|(_, b)| {
                String::from_utf8_lossy(b)
                    .lines()
                    .filter_map(|l| l.trim().strip_prefix("mtllib "))
                    .map(|m| m.trim().to_owned())
                    .collect::<Vec<_>>()
            })
            .collect();
        for m in mtls {
            if dir.join(&m).is_file() {
                add(m, &mut files)?;
            }
        }
        out.push((seed_name(root, &scene), bundle(&text, &files)));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scene_seeds_bundle_the_files_a_scene_names() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let seeds = scene_seeds(&root).unwrap();
        let (_, floor) = seeds
            .iter()
            .find(|(n, _)| n == "scene-files_valid_floor.toml")
            .expect("the floor scene is a seed");
        let text = String::from_utf8_lossy(floor);
        let marks: Vec<&str> = text
            .split(FILE_MARK)
            .skip(1)
            .map(|part| part.lines().next().unwrap())
            .collect();
        // floor.toml names floor.obj and soft-spot.hdr; floor.obj names floor.mtl.
        assert_eq!(marks.len(), 3, "{marks:?}");
        for name in ["floor.obj", "soft-spot.hdr", "floor.mtl"] {
            assert!(marks.contains(&name), "{name} missing from {marks:?}");
        }
        // soft-spot.hdr (200 KB) is swapped for a small LDT.
        assert!(floor.len() < 8 * 1024, "{} bytes", floor.len());
    }
}
