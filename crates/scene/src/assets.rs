//! How the library reads the files a scene refers to without touching the file system itself.
//!
//! A scene names its OBJ models, LDT images and IES files by paths relative to the scene file (and
//! an OBJ names its MTL libraries relative to the OBJ). The library joins these paths lexically and
//! asks an [`AssetReader`] for the bytes. The CLI implements it over the file system rooted at the
//! scene's folder; tests and the demo generator can use [`MemoryAssets`].

use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Supplies the bytes of the files a scene refers to.
pub trait AssetReader {
    /// Reads `path`, which is relative to the scene file's folder (or absolute, if the scene wrote
    /// an absolute path). The error is kept as the cause of the renderer's error.
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>>;

    /// How `path` should appear in error messages (e.g. resolved against the scene folder).
    fn display(&self, path: &Path) -> String {
        path.display().to_string()
    }
}

impl<F: Fn(&Path) -> std::io::Result<Vec<u8>>> AssetReader for F {
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        self(path)
    }
}

/// An in-memory set of files, keyed by their path relative to the scene's folder.
#[derive(Debug, Default, Clone)]
pub struct MemoryAssets {
    files: HashMap<PathBuf, Vec<u8>>,
}

impl MemoryAssets {
    /// An empty set.
    pub fn new() -> MemoryAssets {
        MemoryAssets::default()
    }
    /// Adds (or replaces) a file.
    pub fn insert(
        &mut self,
        path: impl Into<PathBuf>,
        bytes: impl Into<Vec<u8>>,
    ) -> &mut MemoryAssets {
        self.files.insert(normalise(&path.into()), bytes.into());
        self
    }
}

impl AssetReader for MemoryAssets {
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        self.files.get(&normalise(path)).cloned().ok_or_else(|| {
            std::io::Error::new(std::io::ErrorKind::NotFound, "no such file in memory")
        })
    }
}

/// Lexically joins `relative` onto the folder of `base` (a file path), removing `.` and resolving
/// `..` where possible, so `models/room.obj` + `room.mtl` gives `models/room.mtl`.
pub fn sibling(base: &Path, relative: &Path) -> PathBuf {
    if relative.is_absolute() {
        return normalise(relative);
    }
    let dir = base.parent().unwrap_or(Path::new(""));
    normalise(&dir.join(relative))
}

/// Removes `.` components and folds `a/..` pairs, without touching the file system.
pub fn normalise(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut out: Vec<Component<'_>> = Vec::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => match out.last() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                Some(Component::RootDir) | Some(Component::Prefix(_)) => {}
                _ => out.push(c),
            },
            _ => out.push(c),
        }
    }
    out.iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn siblings_resolve_against_the_referring_file() {
        // (the referring file, the name it gives, where that file is)
        let cases = [
            ("models/room.obj", "room.mtl", "models/room.mtl"),
            ("a/b/c.obj", "../m/./x.mtl", "a/m/x.mtl"),
            ("c.obj", "../x.mtl", "../x.mtl"),
            ("c.obj", "/abs/x.mtl", "/abs/x.mtl"),
        ];
        for (from, name, want) in cases {
            assert_eq!(
                sibling(Path::new(from), Path::new(name)),
                PathBuf::from(want),
                "{name} named in {from}"
            );
        }
    }

    #[test]
    fn memory_assets_find_files_by_normalised_path() {
        let mut m = MemoryAssets::new();
        m.insert("./a/b.obj", b"v 0 0 0".to_vec());
        assert_eq!(m.read(Path::new("a/x/../b.obj")).unwrap(), b"v 0 0 0");
        let missing = m.read(Path::new("a/c.obj")).unwrap_err();
        assert_eq!(missing.kind(), std::io::ErrorKind::NotFound);
    }
}
