//! Loading what a viewer session shows: a scene file from disk, or the built-in test room lit by
//! one distribution file for `gonio preview`; and the small file-system helpers they share.

use std::path::{Path, PathBuf};

use gonio_render::ldt::Ldt;
use gonio_render::{AssetReader, MemoryAssets, Scene};

use crate::error::Error;

/// The preview room's scene file, built in so `gonio preview` works from any folder.
pub const TEST_ROOM_TOML: &str = include_str!("../../../fixtures/scenes/test-room/test-room.toml");
const TEST_ROOM_OBJ: &[u8] = include_bytes!("../../../fixtures/scenes/test-room/test-room.obj");
const TEST_ROOM_MTL: &[u8] = include_bytes!("../../../fixtures/scenes/test-room/test-room.mtl");
const TEST_ROOM_IES: &[u8] = include_bytes!("../../../fixtures/scenes/test-room/downlight.ies");

/// Reads scene assets from the scene's folder.
pub struct FsAssets {
    root: PathBuf,
}

impl FsAssets {
    /// Assets relative to `root`.
    pub fn new(root: impl Into<PathBuf>) -> FsAssets {
        FsAssets { root: root.into() }
    }
}

impl AssetReader for FsAssets {
    fn read(&self, path: &Path) -> std::io::Result<Vec<u8>> {
        std::fs::read(self.root.join(path))
    }
    fn display(&self, path: &Path) -> String {
        self.root.join(path).display().to_string()
    }
}

/// The folder of a file path (`.` for a bare file name).
pub fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, then a rename, so a
/// reader (or a crash) never sees half a file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = folder_of(path).join(format!(".{name}.{}.tmp", std::process::id()));
    let result = std::fs::write(&tmp, bytes).and_then(|_| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(|e| Error::Io {
        path: path.display().to_string(),
        message: format!("cannot write: {e}"),
    })
}

/// Ctrl+S: writes the lights that changed from `saved` to `current` into the scene file at `path`
/// (re-read now, so edits made meanwhile in an editor are kept). Before the first write of a
/// session (`backup` true) the file as it was is copied to `SCENE.toml.bak`. Returns whether the
/// file changed.
pub fn save_scene(
    path: &Path,
    saved: &[crate::state::LightState],
    current: &[crate::state::LightState],
    backup: bool,
) -> Result<bool, Error> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: file.clone(),
        message: format!("cannot read the scene file: {e}"),
    })?;
    let new = crate::writeback::write_lights(&text, &file, saved, current)?;
    if new == text {
        return Ok(false);
    }
    if backup {
        let mut bak = path.as_os_str().to_owned();
        bak.push(".bak");
        write_atomic(Path::new(&bak), text.as_bytes())?;
    }
    write_atomic(path, new.as_bytes())?;
    Ok(true)
}

/// Decodes a distribution file by its content (the renderer's one decoder): an LDT image
/// (`.hdr`, `.exr`, `.png`) or a photometric file (IES, EULUMDAT), baked at `ldt_size` (the
/// texture array's size).
pub fn decode_distribution(bytes: &[u8], path: &Path, ldt_size: u32) -> Result<Ldt, String> {
    gonio_render::distribution_from_bytes(bytes, &path.display().to_string(), ldt_size)
        .map_err(|e| e.to_string())
}

/// Reads and loads a scene file; returns the scene and its text.
pub fn load_scene(path: &Path, ldt_size: Option<u32>) -> Result<(Scene, String), Error> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| Error::Read {
        path: file.clone(),
        message: format!("cannot read the scene file: {e}"),
    })?;
    let mut desc = gonio_render::parse_scene(&text, &file)?;
    if let Some(n) = ldt_size {
        desc.render.ldt_size = n;
    }
    let scene = Scene::from_desc(desc, &file, &FsAssets::new(folder_of(path)))?;
    Ok((scene, text))
}

/// The built-in test room with its one luminaire lit by `ldt` (candela from the LDT's metadata).
pub fn preview_scene(ldt: Ldt, ldt_size: Option<u32>) -> Result<Scene, Error> {
    let mut assets = MemoryAssets::new();
    assets
        .insert("test-room.obj", TEST_ROOM_OBJ)
        .insert("test-room.mtl", TEST_ROOM_MTL)
        .insert("downlight.ies", TEST_ROOM_IES);
    let mut desc = gonio_render::parse_scene(TEST_ROOM_TOML, "test-room.toml")?;
    if let Some(n) = ldt_size {
        desc.render.ldt_size = n;
    }
    let mut scene = Scene::from_desc(desc, "test-room.toml", &assets)?;
    scene.lights[0].candela_scale = ldt.meta.candela_scale;
    scene.ldts[0] = ldt;
    Ok(scene)
}

/// The distribution files (`.hdr`, `.exr`, `.png`, `.ies`, `.ldt`) in `folder`, sorted, as names relative
/// to it: the choices offered for swapping a light's LDT.
pub fn distribution_files(folder: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(folder)
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let ext = Path::new(&name).extension()?.to_str()?.to_ascii_lowercase();
            (["hdr", "exr", "png", "ies", "ldt"].contains(&ext.as_str()) && !name.starts_with('.'))
                .then_some(name)
        })
        .collect();
    v.sort();
    v
}

/// The output size for optional `--width`/`--height` overrides: both given, or one keeping the
/// scene's aspect ratio (the same rule as `gonio render`).
pub fn output_size(
    scene: (u32, u32),
    width: Option<u32>,
    height: Option<u32>,
) -> Result<(u32, u32), Error> {
    let (sw, sh) = (scene.0 as u64, scene.1 as u64);
    let (w, h) = match (width, height) {
        (Some(w), Some(h)) => (w, h),
        (Some(w), None) => (w, ((w as u64 * sh + sw / 2) / sw).max(1) as u32),
        (None, Some(h)) => (((h as u64 * sw + sh / 2) / sh).max(1) as u32, h),
        (None, None) => scene,
    };
    if w == 0 || h == 0 || w > 8192 || h > 8192 {
        return Err(Error::Edit(format!(
            "window size {w}×{h}: expected 1..=8192 per side"
        )));
    }
    Ok((w, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_test_room_loads_with_the_given_ldt() {
        let ldt = Ldt::new(
            16,
            vec![[2.0; 3]; 256],
            gonio_render::ldt::Metadata {
                candela_scale: 40.0,
                ..Default::default()
            },
        )
        .unwrap();
        let scene = preview_scene(ldt, Some(32)).unwrap();
        assert_eq!(scene.lights.len(), 1);
        assert_eq!(scene.lights[0].candela_scale, 40.0);
        assert_eq!(scene.ldts[0].size(), 16);
        assert!(scene.mesh.triangle_count() > 0);
    }

    #[test]
    fn sizes_follow_the_render_rule() {
        assert_eq!(output_size((1280, 720), None, None).unwrap(), (1280, 720));
        assert_eq!(
            output_size((1280, 720), Some(320), None).unwrap(),
            (320, 180)
        );
        assert_eq!(
            output_size((960, 720), None, Some(120)).unwrap(),
            (160, 120)
        );
        assert!(output_size((1280, 720), Some(0), Some(3)).is_err());
    }

    #[test]
    fn distributions_decode_by_extension_and_errors_say_what_was_expected() {
        let e = decode_distribution(b"x", Path::new("a.txt"), 64).unwrap_err();
        assert!(e.contains(".hdr") && e.contains(".ies"), "{e}");
        let ldt = decode_distribution(TEST_ROOM_IES, Path::new("d.IES"), 64).unwrap();
        assert_eq!(ldt.size(), 64);
        assert!(decode_distribution(b"garbage", Path::new("a.exr"), 64).is_err());
    }

    #[test]
    fn saving_rewrites_the_scene_once_backed_up_and_reloads_with_the_edits() {
        let dir = tempfile::tempdir().unwrap();
        let room = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes/test-room");
        for f in [
            "test-room.toml",
            "test-room.obj",
            "test-room.mtl",
            "downlight.ies",
        ] {
            std::fs::copy(room.join(f), dir.path().join(f)).unwrap();
        }
        let path = dir.path().join("test-room.toml");
        let original = std::fs::read_to_string(&path).unwrap();
        let (scene, _) = load_scene(&path, Some(32)).unwrap();
        let mut state = crate::state::ViewState::from_scene(&scene);
        assert!(
            !save_scene(&path, state.saved(), state.lights(), true).unwrap(),
            "nothing to save"
        );
        use crate::state::{Edit, LightEdit};
        state
            .apply(Edit::Light(0, LightEdit::Intensity(0.5)))
            .unwrap();
        state
            .apply(Edit::Light(0, LightEdit::Cct(Some(2700.0))))
            .unwrap();
        assert!(save_scene(&path, state.saved(), state.lights(), true).unwrap());
        assert_eq!(
            std::fs::read_to_string(dir.path().join("test-room.toml.bak")).unwrap(),
            original
        );
        // The saved file loads again with the edits, and keeps its comments.
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("# The preview room"), "{text}");
        let (again, _) = load_scene(&path, Some(32)).unwrap();
        assert_eq!(again.lights[0].intensity, 0.5);
        assert_eq!(again.lights[0].cct_k, Some(2700.0));
    }

    #[test]
    fn atomic_writes_leave_no_temporary_behind() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.toml");
        std::fs::write(&p, "old").unwrap();
        write_atomic(&p, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        assert_eq!(distribution_files(dir.path()), Vec::<String>::new());
    }
}
