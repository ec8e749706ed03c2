//! The glare at every `[[observer]]` of a scene, as `gonio calc` reports it and the viewer
//! shows it beside the grids: [`observer_ugr`](crate::observer_ugr) from the scene's luminaires,
//! with the background luminance from an interreflection solution ([`indirect_at_eye`]).
//!
//! Without interreflections the background luminance is unknown: the luminaires the eye sees
//! are still listed, but no UGR is given and no requirement judged.

use std::path::Path;

use gonio_radiosity::Indirect;
use gonio_scene::desc::ObserverDesc;
use gonio_scene::{AssetReader, Light, LightSource, Scene};

use crate::{LuminousArea, ObserverResult, Occluder, indirect_at_eye, observer_ugr};

/// How the observers' figures are computed, for the report.
pub const METHOD: &str = "UGR = 8 log10(0.25 / Lb · Σ L² ω / p²) (CIE 117) over the scene's \
     luminaires: L = I towards the eye / projected luminous area, ω = that area / d², p Guth's \
     position index (CIE 117 formula); luminaires off, hidden from the eye (exact shadow ray), \
     behind it, below its line of sight or beyond the index's field (T/R > 3, H/R > 1.9) do \
     not count; Lb = E_ind / π, E_ind the indirect illuminance at the eye facing along the \
     line of sight (final gather over the interreflection solution); initial values (no \
     maintenance factor)";

/// One observer and what was computed there.
#[derive(Debug, Clone, PartialEq)]
pub struct Rated {
    /// The table.
    pub desc: ObserverDesc,
    /// The rating; its `ugr` is `None` without a glare term or without interreflections.
    pub result: ObserverResult,
    /// Whether the background luminance is known (interreflections were computed).
    pub rated: bool,
}

impl Rated {
    /// PASS/FAIL against `max_ugr`; `None` without a limit or without a background.
    pub fn pass(&self) -> Option<bool> {
        if self.rated { self.result.pass } else { None }
    }

    /// The UGR as a report prints it: one decimal, "< 10" below the scale (or with no glare
    /// term at all), or why there is none.
    pub fn ugr_text(&self) -> String {
        if !self.rated {
            return "not rated (no interreflections: the background luminance is unknown)".into();
        }
        match self.result.ugr {
            Some(u) if u >= 10.0 => format!("{u:.1}"),
            Some(_) => "< 10".into(),
            None if self.result.terms.is_empty() => {
                "< 10 (no luminaire in the field of view)".into()
            }
            None => "not rated (the background is dark)".into(),
        }
    }
}

/// The luminous area of every light of `scene`, each photometric file read once through
/// `assets`; `None` for LDT images and files that state no area.
pub fn areas(scene: &Scene, assets: &dyn AssetReader) -> Vec<Option<LuminousArea>> {
    per_light(&scene.lights, &layer_areas(scene, assets))
}

/// The luminous area of each of `scene`'s distributions (by index into `scene.ldts`), read
/// from the first light's file that uses it: what a front end keeps while its lights change.
pub fn layer_areas(scene: &Scene, assets: &dyn AssetReader) -> Vec<Option<LuminousArea>> {
    let mut layers = vec![None; scene.ldts.len()];
    let mut read = vec![false; scene.ldts.len()];
    for (desc, light) in scene.desc.lights.iter().zip(&scene.lights) {
        let Some(k) = light.ldt.filter(|&k| k < layers.len() && !read[k]) else {
            continue;
        };
        read[k] = true;
        layers[k] = match &desc.source {
            LightSource::Ldt(_) => None,
            LightSource::Ies(p) | LightSource::Photometry(p) => assets
                .read(Path::new(p))
                .ok()
                .and_then(|bytes| crate::luminous_area(&bytes)),
        };
    }
    layers
}

/// The luminous area of each of `lights` from its distribution's (`layers`, by LDT index);
/// `None` for an isotropic light.
pub fn per_light(lights: &[Light], layers: &[Option<LuminousArea>]) -> Vec<Option<LuminousArea>> {
    lights
        .iter()
        .map(|l| l.ldt.and_then(|k| layers.get(k).copied().flatten()))
        .collect()
}

/// Rates every observer: `indirect` (with `rays` gather rays) gives the background.
pub fn rate(
    scene: &Scene,
    occluder: &Occluder,
    observers: Vec<ObserverDesc>,
    areas: &[Option<LuminousArea>],
    indirect: Option<&Indirect>,
    rays: u32,
) -> Vec<Rated> {
    let field = indirect.map(|i| i.field(&scene.lights));
    observers
        .into_iter()
        .map(|desc| {
            let e_ind = match (indirect, &field) {
                (Some(i), Some(f)) => indirect_at_eye(occluder, i, f, &desc, rays),
                _ => 0.0,
            };
            let result = observer_ugr(scene, occluder, &desc, areas, e_ind);
            Rated {
                desc,
                result,
                rated: indirect.is_some(),
            }
        })
        .collect()
}
