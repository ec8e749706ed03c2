//! Light distributions as they change: the previewed file's reloads, a source picked in the
//! panel or the catalogue, an LDT put into the texture array, and the LDT's picture for the preview panel.

use std::path::Path;
use std::time::Instant;

use gonio_render::LightSource;
use gonio_render::ldt::Ldt;

use super::{App, Launch};
use crate::error::Error;
use crate::polar::polar_curves;
use crate::session;
use crate::state::LayerPlan;
use crate::watch::Outcome;
use gonio_files::folder_of;

impl App {
    /// Takes in a change of the watched file.
    pub(super) fn poll_watch(&mut self) {
        let Some(w) = &mut self.watched else { return };
        match w.poll(Instant::now()) {
            Outcome::Unchanged => {}
            Outcome::Failed(e) => {
                let msg = format!("{e} (keeping the last good LDT)");
                if let Some(p) = &mut self.model.preview {
                    p.error = Some(e);
                }
                self.log(&msg);
                self.need_3d = true;
            }
            Outcome::Reloaded => {
                let ldt = w.value().clone();
                let generation = w.generation();
                let mut msg = format!("reloaded {}", w.path().display());
                // The file's own scale, or the one `--lumens` asks for.
                let desc = &self.model.state.lights()[0].desc;
                let cd = gonio_scene::ldt_scale(desc, &ldt).unwrap_or(ldt.meta.candela_scale);
                if let Some(p) = &mut self.model.preview {
                    p.error = None;
                    p.generation = generation;
                    // The figures and the pointer tell the light as it shines: at that scale.
                    let mut shown = ldt.clone();
                    shown.meta.candela_scale = cd;
                    if let Some(f) = &mut p.figures {
                        f.saved(&shown);
                        msg = format!("{msg}: {}", f.log_line());
                    }
                    p.ldt = Some(shown);
                }
                self.install_ldt(0, ldt);
                // The polar diagram in candela as the light shines, too.
                if let Some(s) = self.model.preview.as_ref().and_then(|p| p.ldt.as_ref()) {
                    self.model.polar[0] = polar_curves(s);
                }
                // A save of the painted file ends a pick from the catalogue: the painted light
                // is back, as it was mounted, and the list is searched for it again.
                let r = match self.model.catalogue.as_mut().and_then(|c| c.back()) {
                    Some((i, o)) => crate::catalogue::restore(&mut self.model.state, i, &o, 0, cd),
                    None => {
                        let src = self.model.state.lights()[0].desc.source.clone();
                        self.model.state.set_source(0, src, 0, cd)
                    }
                };
                if let Err(e) = r {
                    self.model.status = Some((e.to_string(), true));
                }
                self.search_catalogue();
                self.log(&msg);
                self.need_3d = true;
            }
        }
    }

    /// Puts `ldt` into texture-array layer `layer` (growing the array for a new layer).
    pub(super) fn install_ldt(&mut self, layer: usize, ldt: Ldt) {
        self.model
            .polar
            .resize_with(layer + 1, || polar_curves(&ldt));
        self.model.polar[layer] = polar_curves(&ldt);
        self.model.layer_flux.resize(layer + 1, 0.0);
        self.model.layer_flux[layer] = crate::lumens::flux_per_candela(&ldt);
        let grow = layer >= self.ldts.len();
        self.grid_ldts_stale = true;
        // Known only for a file read by `layer_for`, which sets it after this.
        self.layer_areas
            .resize(self.ldts.len().max(layer + 1), None);
        self.layer_areas[layer] = None;
        self.model
            .state
            .set_layer_opening(layer, gonio_render::Opening::Point);
        if grow {
            self.ldts.push(ldt);
        } else {
            self.ldts[layer] = ldt;
        }
        if let Some(g) = &mut self.gfx {
            let r = if grow {
                g.gpu.set_ldts(&g.renderer, &self.ldts, self.ldt_size)
            } else {
                g.gpu.set_ldt(&g.renderer, layer, &self.ldts[layer])
            };
            if let Err(e) = r {
                self.model.status = Some((e.to_string(), true));
            }
            if let Some(p) = &mut self.model.preview
                && layer == 0
            {
                p.image = Some(ldt_image(&g.ctx, &self.ldts[0]));
            }
        }
    }

    /// The texture-array layer for light `i` showing `file` under `source`: a layer another
    /// light already has it in, else `file` read into the light's own layer (nobody else uses
    /// it) or a new one.
    pub(super) fn layer_for(
        &mut self,
        i: usize,
        file: &Path,
        source: &LightSource,
    ) -> Result<usize, Error> {
        let plan = match self.model.state.plan_layer(i, source, self.ldts.len()) {
            // A scene's lights can be undone back to the distribution they had, so its layer
            // is kept and the new one goes into a layer of its own.
            LayerPlan::Replace(_) if matches!(self.launch, Launch::Scene(_)) => {
                LayerPlan::Append(self.ldts.len())
            }
            p => p,
        };
        match plan {
            LayerPlan::Reuse(k) => Ok(k),
            LayerPlan::Replace(k) | LayerPlan::Append(k) => {
                let d = session::read_distribution(file, self.ldt_size)?;
                self.install_ldt(k, d.ldt);
                self.layer_areas[k] = d.area;
                self.model.state.set_layer_opening(k, d.opening);
                Ok(k)
            }
        }
    }

    pub(super) fn load_source(&mut self, i: usize, path: String) {
        let Launch::Scene(scene_path) = &self.launch else {
            return;
        };
        let full = folder_of(scene_path).join(&path);
        let src = LightSource::from_path(&path);
        let layer = match self.layer_for(i, &full, &src) {
            Ok(k) => k,
            Err(e) => {
                self.status(e.to_string(), true);
                return;
            }
        };
        let cd = self.ldts[layer].meta.candela_scale;
        match self.model.state.set_source(i, src, layer, cd) {
            Ok(()) => {
                self.status(
                    format!("{}: now {path}", self.model.state.lights()[i].desc.name),
                    false,
                );
                self.catalogue_forget(i);
            }
            Err(e) => self.status(e.to_string(), true),
        }
    }
}

/// The LDT as a small image for the panel: luminance normalised to its peak, sRGB-encoded.
pub(super) fn ldt_image(ctx: &egui::Context, ldt: &Ldt) -> egui::TextureHandle {
    let n = ldt.size() as usize;
    let step = n.div_ceil(256).max(1);
    let m = n / step;
    let peak = ldt
        .texels()
        .iter()
        .map(|t| t[0].max(t[1]).max(t[2]))
        .fold(0.0f32, f32::max)
        .max(1e-12);
    let mut pixels = Vec::with_capacity(m * m);
    for y in 0..m {
        for x in 0..m {
            let t = ldt.texels()[(y * step) * n + x * step];
            let c = t.map(|v| (v / peak).clamp(0.0, 1.0));
            pixels.push(egui::Color32::from(egui::Rgba::from_rgb(c[0], c[1], c[2])));
        }
    }
    let image = egui::ColorImage::new([m, m], pixels);
    ctx.load_texture("ldt", image, egui::TextureOptions::LINEAR)
}
