//! Putting a hit into a light and taking it out again: the [`Swap`] (the hit's file, the source
//! key and path it is written under, the orientation turned by the hit's rotation) and the
//! [`Original`] that "back" restores.

use std::path::{Component, Path, PathBuf};

use glam::DVec3;
use gonio_catalogue::Hit;
use gonio_render::LightSource;

use crate::error::Error;
use crate::state::{Edit, LightEdit, ViewState};

/// What a light was before the first pick from the list: what "back" restores, and the query.
#[derive(Debug, Clone, PartialEq)]
pub struct Original {
    /// Its distribution.
    pub source: LightSource,
    /// Its orientation O.
    pub orient: [f64; 3],
}

/// A hit put into a light.
#[derive(Debug, Clone, PartialEq)]
pub struct Swap {
    /// The light.
    pub light: usize,
    /// The file to read, as the catalogue stores it.
    pub file: PathBuf,
    /// The source as the scene file will name it.
    pub source: LightSource,
    /// O turned by the hit's rotation from the original's.
    pub orient: [f64; 3],
}

/// O turned about S by `degrees` the way φ runs (from O towards P = O × S), so a distribution
/// turned by α in its own frame (`I(θ, φ − α)`, the catalogue's rotation) is what the light
/// throws with its own distribution in the turned frame.
pub fn turned(aim: [f64; 3], orient: [f64; 3], degrees: f64) -> [f64; 3] {
    let s = DVec3::from(aim).normalize();
    let o = DVec3::from(orient).normalize();
    let p = o.cross(s);
    let (sin, cos) = degrees.to_radians().sin_cos();
    (o * cos + p * sin).into()
}

/// How a hit is named in the scene: `photometry` for IES and EULUMDAT files (read by content),
/// `ldt` for LDT images; the path relative to the scene file's folder where possible.
pub fn source_for(hit: &Hit, scene: Option<&Path>) -> LightSource {
    let file = Path::new(&hit.path);
    let written = scene
        .and_then(|s| relative_to(gonio_files::folder_of(s), file))
        .unwrap_or_else(|| file.to_path_buf())
        .to_string_lossy()
        .into_owned();
    if hit.format == "LDT" {
        LightSource::Ldt(written)
    } else {
        LightSource::Photometry(written)
    }
}

/// `target` relative to the folder `base` (with `..` where it lies beside it), when the two
/// share more than the root; `None` otherwise (then the absolute path is written).
pub fn relative_to(base: &Path, target: &Path) -> Option<PathBuf> {
    let absolute = |p: &Path| {
        std::fs::canonicalize(p).unwrap_or_else(|_| {
            std::env::current_dir()
                .map(|d| d.join(p))
                .unwrap_or_else(|_| p.to_path_buf())
        })
    };
    let (base, target) = (absolute(base), absolute(target));
    let b: Vec<Component> = base.components().collect();
    let t: Vec<Component> = target.components().collect();
    let common = b.iter().zip(&t).take_while(|(x, y)| x == y).count();
    let shared = b[..common]
        .iter()
        .filter(|c| matches!(c, Component::Normal(_)))
        .count();
    if shared == 0 || common == t.len() {
        return None;
    }
    let mut out = PathBuf::new();
    for _ in common..b.len() {
        out.push("..");
    }
    for c in &t[common..] {
        out.push(c.as_os_str());
    }
    Some(out)
}

/// Puts a swap into the lights: the light's source (its LDT already in `layer`, candela
/// `ldt_candela` at LDT 1.0) and its turned orientation.
pub fn apply_swap(
    state: &mut ViewState,
    swap: &Swap,
    layer: usize,
    ldt_candela: f64,
) -> Result<(), Error> {
    state.set_source(swap.light, swap.source.clone(), layer, ldt_candela)?;
    state.apply(Edit::Light(swap.light, LightEdit::Orient(swap.orient)))
}

/// Restores what a light was before its first pick (its LDT already back in `layer`).
pub fn restore(
    state: &mut ViewState,
    light: usize,
    original: &Original,
    layer: usize,
    ldt_candela: f64,
) -> Result<(), Error> {
    state.set_source(light, original.source.clone(), layer, ldt_candela)?;
    state.apply(Edit::Light(light, LightEdit::Orient(original.orient)))
}
