//! What the panel's actions do (save the scene, write screenshots) and what it shows besides
//! the 3D view: the status line, and the grid worker's newest results.

use std::path::{Path, PathBuf};

use super::{App, Launch};
use crate::error::Error;
use crate::session;
use gonio_files::write_atomic;

impl App {
    pub(super) fn status(&mut self, msg: impl Into<String>, is_err: bool) {
        let msg = msg.into();
        self.log(&msg);
        self.model.status = Some((msg, is_err));
    }

    pub(super) fn log(&self, msg: &str) {
        if let Some(l) = &self.options.log {
            (l.0)(msg);
        }
    }

    /// Takes in the grid worker's newest results for the panel and the overlay (the 3D frame
    /// does not change: the overlay is drawn by egui).
    pub(super) fn take_grids(&mut self) {
        let Some(w) = &mut self.grids else { return };
        // Interreflections first: the 3D view changes.
        if let Some(c) = w.poll_indirect() {
            if self.gpu_indirect
                && let Some(g) = &mut self.gfx
                && g.gpu
                    .set_indirect(&g.renderer, &c.vertex_irradiance)
                    .is_ok()
            {
                self.need_3d = true;
            }
            self.indirect_values = Some(c.vertex_irradiance);
            self.model.indirect_note = if w.indirect_pending() {
                "updating indirect…".into()
            } else {
                format!(
                    "indirect: {:.0} ms ({} light{} solved again)",
                    c.latency.as_secs_f64() * 1e3,
                    c.solved,
                    if c.solved == 1 { "" } else { "s" }
                )
            };
        }
        if w.poll()
            && let Some(c) = w.latest()
        {
            let p = &mut self.model.grids;
            p.results = Some(c.results.clone());
            p.ratings = Some(c.observers.clone());
            p.compute_ms = c.compute_time.as_secs_f64() * 1e3;
            p.latency_ms = c.latency.as_secs_f64() * 1e3;
            p.interreflections = c.interreflections;
        }
        self.model.grids.pending = w.pending();
    }

    pub(super) fn save(&mut self) {
        let Launch::Scene(path) = self.launch.clone() else {
            self.status("preview has no scene file to save", true);
            return;
        };
        let file = path.display().to_string();
        let result = session::save_state(
            &mut self.writeback,
            &path,
            &self.model.state,
            !self.backup_written,
        );
        if result.as_ref().is_ok_and(|changed| *changed) {
            self.backup_written = true;
        }
        match result {
            Ok(changed) => {
                self.model.state.mark_saved();
                if changed {
                    self.report.written.push(path.clone());
                    self.status(format!("saved {file}"), false);
                } else {
                    self.status("nothing changed since the last save", false);
                }
            }
            Err(e) => self.status(e.to_string(), true),
        }
    }

    /// Writes the viewport as a PNG (legend included in false colour) and, if `hdr` is given, the
    /// luminance as an EXR.
    pub(super) fn screenshot(&mut self, png: &Path, hdr: Option<&Path>) -> Result<(), Error> {
        let g = self.gfx.as_ref().ok_or(Error::NotReady("no window"))?;
        let (Some(target), Some((tex, _))) = (&g.target, &g.view) else {
            return Err(Error::NotReady("nothing has been rendered yet"));
        };
        let mut rgba = g.renderer.read_texture(tex, 4)?;
        if let (true, Some(scale)) = (self.model.look.false_colour, &self.model.scale) {
            gonio_render::false_colour::draw_legend(&mut rgba, tex.width(), tex.height(), scale);
        }
        write_atomic(
            png,
            &gonio_render::encode_png(tex.width(), tex.height(), &rgba)?,
        )?;
        self.report.written.push(png.to_path_buf());
        if let Some(h) = hdr {
            let lum = g.renderer.read_luminance(target)?;
            write_atomic(h, &gonio_render::encode_exr(&lum)?)?;
            self.report.written.push(h.to_path_buf());
        }
        Ok(())
    }

    pub(super) fn f12(&mut self) {
        let stem = match &self.launch {
            Launch::Scene(p) | Launch::Preview(p) => p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
        };
        let secs = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        let png = PathBuf::from(format!("{stem}-{secs}.png"));
        let exr = PathBuf::from(format!("{stem}-{secs}.exr"));
        match self.screenshot(&png, Some(&exr)) {
            Ok(()) => self.status(
                format!("wrote {} and {}", png.display(), exr.display()),
                false,
            ),
            Err(e) => self.status(e.to_string(), true),
        }
    }
}
