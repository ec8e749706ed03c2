//! The renderer's [`AssetReader`] over the file system: a scene's models, LDTs and IES files are
//! read relative to the scene file's folder, and every file read is remembered so that a front end
//! can refuse to write an output over one of its inputs.

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use gonio_render::AssetReader;

/// Reads scene assets from a folder (the scene file's), remembering what it read.
#[derive(Debug)]
pub struct FsAssets {
    root: PathBuf,
    read: RefCell<Vec<PathBuf>>,
}

impl FsAssets {
    /// Assets relative to the folder `root`.
    pub fn new(root: impl Into<PathBuf>) -> FsAssets {
        FsAssets {
            root: root.into(),
            read: RefCell::new(Vec::new()),
        }
    }

    /// Assets relative to the folder of the file `scene` (`.` for a bare file name).
    pub fn beside(scene: &Path) -> FsAssets {
        FsAssets::new(crate::folder_of(scene))
    }

    /// The folder paths are resolved against.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// The files read so far, as resolved paths, in the order they were read.
    pub fn files_read(&self) -> Vec<PathBuf> {
        self.read.borrow().clone()
    }

    fn resolve(&self, path: &Path) -> PathBuf {
        // `join` keeps an absolute `path` as it is.
        self.root.join(path)
    }
}

impl AssetReader for FsAssets {
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        let full = self.resolve(path);
        let bytes = std::fs::read(&full)?;
        self.read.borrow_mut().push(full);
        Ok(bytes)
    }
    fn display(&self, path: &Path) -> String {
        self.resolve(path).display().to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_resolve_against_the_scene_folder_and_reads_are_remembered() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("models")).unwrap();
        std::fs::write(dir.path().join("models/box.obj"), "v 0 0 0").unwrap();
        let scene = dir.path().join("scene.toml");
        let assets = FsAssets::beside(&scene);
        assert_eq!(assets.root(), dir.path());
        let got = AssetReader::read(&assets, Path::new("models/box.obj")).unwrap();
        assert_eq!(got, b"v 0 0 0");
        assert_eq!(assets.files_read(), [dir.path().join("models/box.obj")]);
        // A missing file is the system's error, kept as it is, and is not counted as read.
        let e = AssetReader::read(&assets, Path::new("models/gone.obj")).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::NotFound);
        assert_eq!(
            assets.display(Path::new("models/gone.obj")),
            dir.path().join("models/gone.obj").display().to_string()
        );
        assert_eq!(assets.files_read().len(), 1);
        assert_eq!(
            FsAssets::beside(Path::new("scene.toml")).root(),
            Path::new(".")
        );
    }

    #[test]
    fn the_committed_test_room_loads_through_it() {
        // The renderer asks for the OBJ, its MTL (relative to the OBJ) and the IES file, all
        // beside the scene file; the test runs in crates/files, so they are found only if they
        // resolve against the scene's folder, not the working directory.
        let scene = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures/scenes/test-room/test-room.toml");
        let text = std::fs::read_to_string(&scene).unwrap();
        let assets = FsAssets::beside(&scene);
        let loaded = gonio_render::Scene::load(&text, "test-room.toml", &assets).unwrap();
        assert!(loaded.mesh.triangle_count() > 0);
        let mut names: Vec<String> = assets
            .files_read()
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["downlight.ies", "test-room.mtl", "test-room.obj"]);
    }
}
