//! The light list's edits as the frame loop carries them out: the panel's edits fanned out
//! over the selection, a luminaire added where a click's ray meets the scene (its distribution
//! put into the texture array when it is not there yet), aim at a clicked point, copy, delete,
//! and undo and redo; every change recorded in the history as one step.

use std::path::PathBuf;

use gonio_render::{LightDesc, LightSource};

use super::{App, Launch};
use crate::edit::history::merge_key;
use crate::edit::picking::{aim_at, mount};
use crate::state::{Edit, LightEdit, LightState};
use crate::ui::Action;
use crate::ui::edit::AddSource;
use gonio_files::folder_of;

impl App {
    /// The panel's edits of one frame: each edit of a selected light goes to every selected
    /// light; all of them are one undo step (merged with the frame before while the pointer
    /// stays pressed on the same control).
    pub(super) fn apply_edits(&mut self, edits: Vec<Edit>, pointer_down: bool) {
        if edits.is_empty() {
            return;
        }
        let before = self.model.state.snapshot();
        let mut all = Vec::new();
        for e in edits {
            match e {
                Edit::Light(i, le) => {
                    all.extend(self.model.edit.selection.fan_out(&self.model.state, i, le));
                }
                other => all.push(other),
            }
        }
        let key = if pointer_down {
            merge_key(self.model.edit.press, &all)
        } else {
            None
        };
        for e in all {
            if let Err(err) = self.model.state.apply(e) {
                self.model.status = Some((err.to_string(), true));
            }
        }
        self.history
            .record(before, &self.model.state.snapshot(), key);
    }

    /// Carries out one action of the panel or the view; each that changes the lights is one
    /// undo step.
    pub(super) fn act(&mut self, a: Action) {
        let before = self.model.state.snapshot();
        match a {
            Action::Undo => return self.undo(),
            Action::Redo => return self.redo(),
            Action::Save => self.save(),
            Action::Screenshot => self.f12(),
            Action::LoadSource(i, p) => self.load_source(i, p),
            Action::CatalogueFor(i) => self.catalogue_for(i),
            Action::PickHit(k) => self.pick_hit(k),
            Action::Unpick => self.unpick(),
            Action::AddAt(px) => self.add_at(px),
            Action::AimAt(px) => self.aim_selected_at(px),
            Action::Copy => self.copy_selected(),
            Action::Delete => self.delete_selected(),
            Action::Fill(a) => self.fill(a),
        }
        self.history
            .record(before, &self.model.state.snapshot(), None);
    }

    fn undo(&mut self) {
        match self.history.undo(&self.model.state.snapshot()) {
            Some(s) => {
                self.model.state.restore(s);
                self.status(
                    format!("undo: {} lights", self.model.state.lights().len()),
                    false,
                );
            }
            None => self.status("nothing to undo", false),
        }
    }

    fn redo(&mut self) {
        match self.history.redo(&self.model.state.snapshot()) {
            Some(s) => {
                self.model.state.restore(s);
                self.status(
                    format!("redo: {} lights", self.model.state.lights().len()),
                    false,
                );
            }
            None => self.status("nothing to redo", false),
        }
    }

    /// Where the ray through pixel `px` of the 3D view (as last rendered) meets the scene.
    fn hit_at(&self, px: (u32, u32)) -> Option<crate::edit::picking::SurfaceHit> {
        let size = self
            .gfx
            .as_ref()
            .and_then(|g| g.target.as_ref())
            .map(|t| (t.width(), t.height()))?;
        self.picker
            .as_ref()?
            .hit_pixel(&self.frame.camera, px, size)
    }

    /// The distribution a new luminaire gets, as the scene names it and as a file here.
    fn add_source(&self) -> Option<(LightSource, PathBuf)> {
        let Launch::Scene(scene) = &self.launch else {
            return None;
        };
        let folder = folder_of(scene);
        let source = match &self.model.edit.add_source {
            Some(AddSource::File(f)) => LightSource::from_path(f),
            Some(AddSource::Hit(k)) => {
                let hit = &self.model.catalogue.as_ref()?.suggestions.get(*k)?.hit;
                crate::catalogue::source_for(hit, Some(scene))
            }
            None => {
                let s = &self.model.state;
                let from = self
                    .model
                    .edit
                    .selection
                    .indices(s)
                    .first()
                    .copied()
                    .or((!s.lights().is_empty()).then_some(0));
                match from {
                    Some(i) => s.lights()[i].desc.source.clone(),
                    None => LightSource::from_path(self.model.files.first()?),
                }
            }
        };
        let file = folder.join(source.path());
        Some((source, file))
    }

    /// Mounts a new luminaire where the ray through pixel `px` meets the scene.
    fn add_at(&mut self, px: (u32, u32)) {
        let Some(hit) = self.hit_at(px) else {
            return self.status("no surface there to mount a luminaire on", true);
        };
        let Some((source, file)) = self.add_source() else {
            return self.status(
                "no distribution to add: pick a file in the Edit section",
                true,
            );
        };
        let pose = mount(&hit, self.model.edit.offset_m);
        let n = self.model.state.lights().len();
        let layer = match self.layer_for(n, &file, &source) {
            Ok(k) => k,
            Err(e) => return self.status(e.to_string(), true),
        };
        // Colour and shadows as the selected (or first) light has them, so a scheme stays alike.
        let s = &self.model.state;
        let like = self
            .model
            .edit
            .selection
            .indices(s)
            .first()
            .or((!s.lights().is_empty()).then_some(&0))
            .map(|&i| &s.lights()[i].desc);
        let name = std::path::Path::new(source.path())
            .file_stem()
            .map_or_else(|| "light".into(), |s| s.to_string_lossy().into_owned());
        let light = LightState {
            desc: LightDesc {
                name,
                source,
                position: pose.position,
                aim: pose.aim,
                orient: pose.orient,
                intensity: 1.0,
                candela: None,
                lumens: None,
                cct_k: like.and_then(|l| l.cct_k),
                enabled: true,
                shadows: like.is_none_or(|l| l.shadows),
                size: Default::default(),
                location: None,
                member: None,
                group: None,
            },
            layer,
            opening: self
                .model
                .state
                .opening_of(layer, gonio_render::LightSize::File),
            ldt_candela: self.ldts[layer].meta.candela_scale,
            id: 0,
        };
        match self.model.state.add(light) {
            Ok(i) => {
                let l = &self.model.state.lights()[i];
                let (id, p) = (l.id, l.desc.position);
                let msg = format!(
                    "added {} at [{:.4}, {:.4}, {:.4}]",
                    l.desc.name, p[0], p[1], p[2]
                );
                self.model.edit.selection.set([id]);
                self.status(msg, false);
            }
            Err(e) => self.status(e.to_string(), true),
        }
    }

    /// Turns the selected lights to aim at where the ray through pixel `px` meets the scene.
    fn aim_selected_at(&mut self, px: (u32, u32)) {
        let selected = self.model.edit.selection.indices(&self.model.state);
        if selected.is_empty() {
            return self.status("select the lights to aim first", true);
        }
        let Some(hit) = self.hit_at(px) else {
            return self.status("nothing there to aim at", true);
        };
        for i in selected {
            let from = self.model.state.lights()[i].desc.position;
            if let Some(aim) = aim_at(from, hit.point)
                && let Err(e) = self.model.state.apply(Edit::Light(i, LightEdit::Aim(aim)))
            {
                self.status(e.to_string(), true);
            }
        }
    }

    fn copy_selected(&mut self) {
        let selected = self.model.edit.selection.indices(&self.model.state);
        if selected.is_empty() {
            return self.status("select the lights to copy first", true);
        }
        match self.model.state.copy(&selected) {
            Ok(ids) => {
                let n = ids.len();
                self.model.edit.selection.set(ids);
                self.status(
                    format!("copied {n} lights (the copies are selected)"),
                    false,
                );
            }
            Err(e) => self.status(e.to_string(), true),
        }
    }

    fn delete_selected(&mut self) {
        let selected = self.model.edit.selection.indices(&self.model.state);
        if selected.is_empty() {
            return self.status("select the lights to delete first", true);
        }
        match self.model.state.remove(&selected) {
            Ok(()) => self.status(format!("deleted {} lights", selected.len()), false),
            Err(e) => self.status(e.to_string(), true),
        }
    }

    /// Lights were added, removed, renamed or restored: the panel's per-light lists follow, and
    /// the catalogue's list starts again from the first light when the lights are others.
    pub(super) fn list_changed(&mut self) {
        let lights = self.model.state.lights();
        self.model.source_text = lights
            .iter()
            .map(|l| l.desc.source.path().to_string())
            .collect();
        let ids: Vec<u64> = lights.iter().map(|l| l.id).collect();
        if ids != self.list_ids {
            self.list_ids = ids;
            if let Some(c) = &mut self.model.catalogue {
                *c = crate::catalogue::CataloguePanel::new(std::mem::take(&mut c.file));
                self.search_catalogue();
            }
        }
    }
}
