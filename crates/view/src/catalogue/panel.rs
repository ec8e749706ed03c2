//! The catalogue's part of the viewer's panel as plain data: the newest list, the hit picked
//! and, per light, what it was before its first pick.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use gonio_render::LightSource;

use super::Suggestion;
use super::search::Searched;
use super::swap::{Original, Swap, source_for, turned};
use crate::polar::PolarCurves;
use crate::state::ViewState;

/// The catalogue's part of the panel: the list, what was picked and what it replaced.
#[derive(Debug, Clone, Default)]
pub struct CataloguePanel {
    /// The catalogue file, for the heading.
    pub file: String,
    /// The light the list is for (a scene's; the previewed light is 0).
    pub light: usize,
    /// The newest hits (for `light`).
    pub suggestions: Vec<Suggestion>,
    /// The query's polar diagram.
    pub query_polar: Option<PolarCurves>,
    /// Rows searched by the newest search.
    pub rows: usize,
    /// Why the newest search found nothing.
    pub error: Option<String>,
    /// A newer search is running.
    pub pending: bool,
    /// The newest search's latency, ms.
    pub latency_ms: f64,
    /// The hit swapped into `light`, as an index into `suggestions`.
    pub chosen: Option<usize>,
    /// Per light, what it was before its first pick.
    originals: BTreeMap<usize, Original>,
}

impl CataloguePanel {
    /// An empty panel for the catalogue `file`.
    pub fn new(file: impl Into<String>) -> CataloguePanel {
        CataloguePanel {
            file: file.into(),
            pending: true,
            ..CataloguePanel::default()
        }
    }

    /// What light `i` was before its first pick, if one was picked.
    pub fn original(&self, i: usize) -> Option<&Original> {
        self.originals.get(&i)
    }

    /// The source the list of light `i` is searched for: its original, else its current one.
    pub fn query_source<'a>(&'a self, state: &'a ViewState, i: usize) -> Option<&'a LightSource> {
        self.originals
            .get(&i)
            .map(|o| &o.source)
            .or_else(|| state.lights().get(i).map(|l| &l.desc.source))
    }

    /// Takes in a finished search (one for another light than the panel's now is dropped).
    pub fn take(&mut self, s: Searched) {
        if s.light != self.light {
            return;
        }
        self.latency_ms = s.latency.as_secs_f64() * 1e3;
        self.chosen = None;
        match s.outcome {
            Ok(found) => {
                self.suggestions = found.suggestions;
                self.query_polar = Some(found.query_polar);
                self.rows = found.rows;
                self.error = None;
            }
            Err(e) => {
                self.suggestions.clear();
                self.query_polar = None;
                self.error = Some(e);
            }
        }
    }

    /// Shows the list of light `i` from now on (a search for it is to be requested).
    pub fn select(&mut self, i: usize) {
        if i != self.light {
            self.light = i;
            self.suggestions.clear();
            self.query_polar = None;
            self.error = None;
            self.chosen = None;
        }
        self.pending = true;
    }

    /// Light `i` got a distribution from elsewhere (a file picked in the panel, the previewed
    /// file saved): it is the new original, and nothing of the list is in it.
    pub fn forget(&mut self, i: usize) {
        self.originals.remove(&i);
        if i == self.light {
            self.chosen = None;
        }
    }

    /// The swap that puts hit `k` of the list into the panel's light, remembering what the light
    /// was before its first pick. `scene` is the scene file (`None` in preview: the path stays
    /// as the catalogue stores it). `None` when there is no such hit or light.
    pub fn plan_pick(&mut self, k: usize, state: &ViewState, scene: Option<&Path>) -> Option<Swap> {
        let hit = &self.suggestions.get(k)?.hit;
        let light = state.lights().get(self.light)?;
        let original = self
            .originals
            .entry(self.light)
            .or_insert_with(|| Original {
                source: light.desc.source.clone(),
                orient: light.desc.orient,
            })
            .clone();
        let orient = turned(
            light.desc.aim,
            original.orient,
            hit.rotation_deg.unwrap_or(0.0),
        );
        Some(Swap {
            light: self.light,
            file: PathBuf::from(&hit.path),
            source: source_for(hit, scene),
            orient,
        })
    }

    /// Marks hit `k` as the one in the light (after its swap was applied).
    pub fn picked(&mut self, k: usize) {
        self.chosen = Some(k);
    }

    /// Ends the panel light's pick: its original, to be restored (`None` when nothing was
    /// picked).
    pub fn back(&mut self) -> Option<(usize, Original)> {
        self.chosen = None;
        let o = self.originals.remove(&self.light)?;
        Some((self.light, o))
    }
}
