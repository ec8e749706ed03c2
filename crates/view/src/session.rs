//! Loading what a viewer session shows: a scene file from disk (its assets through
//! gonio-files' `FsAssets`), or the built-in test room lit by one distribution file for
//! `gonio preview`; and saving the edited lights back (atomically, through gonio-files).

use std::path::Path;

use gonio_files::{FsAssets, write_atomic};
use gonio_render::ldt::Ldt;
use gonio_render::{MemoryAssets, Scene};

use crate::error::Error;

/// The preview room's scene file, built in so `gonio preview` works from any folder.
pub const TEST_ROOM_TOML: &str = include_str!("../../../fixtures/scenes/test-room/test-room.toml");
const TEST_ROOM_OBJ: &[u8] = include_bytes!("../../../fixtures/scenes/test-room/test-room.obj");
const TEST_ROOM_MTL: &[u8] = include_bytes!("../../../fixtures/scenes/test-room/test-room.mtl");
const TEST_ROOM_IES: &[u8] = include_bytes!("../../../fixtures/scenes/test-room/downlight.ies");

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
    save_scene_with(
        &mut crate::writeback::Writeback::default(),
        path,
        saved,
        current,
        backup,
    )
}

/// [`save_scene`] through `writer`, which remembers what the viewer's earlier saves wrote (so
/// that a deleted and saved light brought back by undo is written back as it was).
pub fn save_scene_with(
    writer: &mut crate::writeback::Writeback,
    path: &Path,
    saved: &[crate::state::LightState],
    current: &[crate::state::LightState],
    backup: bool,
) -> Result<bool, Error> {
    save_text(path, backup, |text, file| {
        writer.write(text, file, saved, current)
    })
}

/// Ctrl+S of the whole state, lights and arrays: [`save_scene_with`] through `writer`, which
/// writes the `[[array]]` tables too.
pub fn save_state(
    writer: &mut crate::writeback_arrays::SceneWriter,
    path: &Path,
    state: &crate::state::ViewState,
    backup: bool,
) -> Result<bool, Error> {
    save_text(path, backup, |text, file| writer.write(text, file, state))
}

/// Re-reads the scene file at `path`, turns its text into the new one by `write` (given the
/// text and the file's name), and writes that atomically when it differs, after a backup if
/// `backup`; returns whether the file changed.
fn save_text(
    path: &Path,
    backup: bool,
    write: impl FnOnce(&str, &str) -> Result<String, Error>,
) -> Result<bool, Error> {
    let file = path.display().to_string();
    let text = read_scene_text(path)?;
    let new = write(&text, &file)?;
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

fn read_scene_text(path: &Path) -> Result<String, Error> {
    std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        what: "the scene file",
        source,
    })
}

/// Reads and loads a scene file; returns the scene and its text.
pub fn load_scene(path: &Path, ldt_size: Option<u32>) -> Result<(Scene, String), Error> {
    let file = path.display().to_string();
    let text = read_scene_text(path)?;
    let mut desc = gonio_render::parse_scene(&text, &file)?;
    if let Some(n) = ldt_size {
        desc.render.ldt_size = n;
    }
    let scene = Scene::from_desc(desc, &file, &FsAssets::beside(path))?;
    Ok((scene, text))
}

/// A distribution file as read for swapping a light's LDT.
#[derive(Debug, Clone)]
pub struct Distribution {
    /// Its LDT.
    pub ldt: Ldt,
    /// The luminous opening a photometric file states ([`Opening::Point`] for an LDT image),
    /// which the grids spread the light over, as a loaded scene's lights do.
    pub opening: gonio_render::Opening,
    /// The luminous area the glare at the observers is rated over (the opening, or the
    /// luminaire's outline; see [`gonio_calc::luminous_area`]).
    pub area: Option<gonio_calc::LuminousArea>,
}

/// Reads and decodes a distribution file (an LDT image or an IES file, baked at `ldt_size`), for
/// swapping a light's LDT.
pub fn read_distribution(path: &Path, ldt_size: u32) -> Result<Distribution, Error> {
    let bytes = std::fs::read(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        what: "the distribution file",
        source,
    })?;
    let ldt = gonio_render::distribution_from_bytes(&bytes, &path.display().to_string(), ldt_size)?;
    // An LDT image is no photometric file: it states no opening (as the scene loader has it).
    let photometry = matches!(
        gonio_ldt::kind_of(&bytes),
        Ok(gonio_ldt::Kind::Photometry(_))
    )
    .then(|| gonio_photometry::read(&bytes).ok())
    .flatten();
    Ok(Distribution {
        ldt,
        opening: photometry
            .as_ref()
            .map_or(gonio_render::Opening::Point, |p| p.opening()),
        area: photometry.and(gonio_calc::luminous_area(&bytes)),
    })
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

/// The distribution files (`.hdr`, `.exr`, `.png`, `.ies`, EULUMDAT `.ldt`) in `folder`, sorted, as names relative
/// to it: the choices offered for swapping a light's LDT.
pub fn distribution_files(folder: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(folder)
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let ext = gonio_files::extension(Path::new(&name))?;
            (["hdr", "exr", "png", "ies", "ldt"].contains(&ext.as_str()) && !name.starts_with('.'))
                .then_some(name)
        })
        .collect();
    v.sort();
    v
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
    fn a_missing_scene_or_distribution_is_bad_input_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let e = load_scene(&dir.path().join("gone.toml"), None).unwrap_err();
        assert!(e.is_bad_input(), "{e}");
        assert!(
            e.to_string()
                .contains("gone.toml: cannot read the scene file"),
            "{e}"
        );
        let e = read_distribution(&dir.path().join("gone.exr"), 64).unwrap_err();
        assert!(
            e.is_bad_input() && e.to_string().contains("gone.exr"),
            "{e}"
        );
        std::fs::write(dir.path().join("bad.exr"), b"garbage").unwrap();
        let e = read_distribution(&dir.path().join("bad.exr"), 64).unwrap_err();
        assert!(e.is_bad_input() && e.to_string().contains("bad.exr"), "{e}");
        assert!(
            std::error::Error::source(&e).is_some(),
            "the decoder's error is kept"
        );
    }

    #[test]
    fn only_distribution_files_are_offered() {
        let dir = tempfile::tempdir().unwrap();
        for f in ["b.ies", "a.EXR", "scene.toml", ".hidden.hdr", "c.png"] {
            std::fs::write(dir.path().join(f), "x").unwrap();
        }
        assert_eq!(distribution_files(dir.path()), ["a.EXR", "b.ies", "c.png"]);
    }
}
