//! One frame: the panel is laid out, its edits and actions applied, the 3D view rendered,
//! metered and displayed into the viewport texture when something changed, and egui drawn into
//! the window.

use std::time::{Duration, Instant};

use gonio_render::{Display, FalseColour, FrameSettings};
use winit::event_loop::ActiveEventLoop;

use super::App;
use crate::error::Error;
use crate::grids::Distributions;
use crate::ui::{self, Model};

/// The 8-bit format of the viewport texture egui shows (egui expects gamma-encoded `Unorm`).
const VIEW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

impl App {
    /// One frame: the panel, its edits and actions, the viewport at its size, the lights, the
    /// 3D view when something changed, egui into the window; then what `--frames` asks for.
    pub(super) fn redraw(&mut self, event_loop: &ActiveEventLoop) -> Result<(), Error> {
        let now = Instant::now();
        if let Some(t) = self.last_frame {
            self.model.frame_ms = (now - t).as_secs_f64() * 1000.0;
        }
        self.last_frame = Some(now);
        let Some(g) = &mut self.gfx else {
            return Ok(());
        };
        let input = g.egui_state.take_egui_input(&g.window);
        let mut out = ui::UiOutput::default();
        let model = &mut self.model;
        let mut full = g.ctx.run_ui(input, |ui| out = ui::draw(ui, model));
        g.egui_state
            .handle_platform_output(&g.window, full.platform_output);
        let ppp = full.pixels_per_point;

        let pointer_down = g.ctx.input(|i| i.pointer.any_down());
        self.apply_edits(out.edits, pointer_down);
        self.animating = out.animating;
        self.need_3d |= out.camera_moved || out.look_changed;
        for a in out.actions {
            self.act(a);
        }
        self.model.edit.can_undo = self.history.can_undo();
        self.model.edit.can_redo = self.history.can_redo();

        self.viewport(out.viewport, ppp)?;
        self.sync_lights()?;
        if self.options.frames.is_some() {
            self.need_3d = true;
        }
        if self.need_3d {
            self.render_3d()?;
        }
        let shapes = std::mem::take(&mut full.shapes);
        if !self.draw_egui(std::mem::take(&mut full.textures_delta), shapes, ppp)? {
            return Ok(());
        }
        let g = self.gfx.as_mut().ok_or(Error::NotReady("no window"))?;

        let repaint = full
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map(|v| v.repaint_delay);
        if repaint == Some(Duration::ZERO) || self.animating {
            g.window.request_redraw();
        }

        if let Some(n) = self.options.frames {
            if self.frames_drawn >= n {
                if let Some(p) = self.options.screenshot.clone() {
                    self.screenshot(&p, None)?;
                }
                // A scripted run reports the figures of the lights it ends on.
                if let Some(w) = &mut self.grids {
                    w.wait(Duration::from_secs(120));
                }
                self.take_grids();
                // And the list of the light it ends on.
                if let Some(w) = &self.catalogue {
                    w.wait(Duration::from_secs(60));
                }
                self.take_catalogue();
                event_loop.exit();
            } else if let Some(g) = &self.gfx {
                g.window.request_redraw();
            }
        }
        Ok(())
    }

    /// The HDR target and the 8-bit viewport texture egui shows, (re)made at the size in pixels
    /// of the viewport's `rect` (in points) when that changed.
    fn viewport(&mut self, rect: Option<egui::Rect>, ppp: f32) -> Result<(), Error> {
        let g = self.gfx.as_mut().ok_or(Error::NotReady("no window"))?;
        let rect = rect.unwrap_or(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(1.0, 1.0),
        ));
        let vw = ((rect.width() * ppp).round() as u32).max(1);
        let vh = ((rect.height() * ppp).round() as u32).max(1);
        if g.target
            .as_ref()
            .is_none_or(|t| t.width() != vw || t.height() != vh)
        {
            g.target = Some(g.renderer.create_target(vw, vh)?);
            let tex = gonio_render::gpu::texture_2d(
                g.renderer.device(),
                "viewport",
                vw,
                vh,
                VIEW_FORMAT,
                wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING
                    | wgpu::TextureUsages::COPY_SRC,
            );
            let view = tex.create_view(&Default::default());
            match self.model.viewport {
                Some(id) => g.egui.update_egui_texture_from_wgpu_texture(
                    g.renderer.device(),
                    &view,
                    wgpu::FilterMode::Nearest,
                    id,
                ),
                None => {
                    self.model.viewport = Some(g.egui.register_native_texture(
                        g.renderer.device(),
                        &view,
                        wgpu::FilterMode::Nearest,
                    ))
                }
            }
            g.view = Some((tex, view));
            self.need_3d = true;
        }
        Ok(())
    }

    /// The GPU's lights and the grid worker's request follow the edited lights (and the LDTs).
    fn sync_lights(&mut self) -> Result<(), Error> {
        let dirty = self.model.state.take_dirty();
        if dirty.list {
            self.list_changed();
        }
        let lights_changed = dirty.lights;
        let g = self.gfx.as_mut().ok_or(Error::NotReady("no window"))?;
        if lights_changed || self.gpu_shadows != self.model.look.shadows {
            g.gpu.set_lights(&g.renderer, &gpu_lights(&self.model))?;
            self.gpu_shadows = self.model.look.shadows;
            self.need_3d = true;
        }
        let fast = self.model.look.fast;
        if fast != self.gpu_fast {
            let f = if fast { self.model.fast_fraction } else { 0.0 };
            g.gpu.set_tolerance(&g.renderer, f)?;
            self.gpu_fast = fast;
            self.need_3d = true;
        }
        let indirect = self.model.look.indirect;
        let toggled = indirect != self.gpu_indirect;
        if toggled {
            // Off: zeros at once; on: the newest values at once, brought up to date below.
            match (&self.indirect_values, indirect) {
                (Some(v), true) => g.gpu.set_indirect(&g.renderer, v)?,
                _ => g.gpu.clear_indirect(&g.renderer),
            }
            self.gpu_indirect = indirect;
            self.need_3d = true;
        }
        if let Some(w) = &mut self.grids
            && (lights_changed || self.grid_ldts_stale || toggled)
        {
            let ldts = std::mem::take(&mut self.grid_ldts_stale).then(|| Distributions {
                ldts: self.ldts.clone(),
                areas: self.layer_areas.clone(),
            });
            w.request(self.model.state.render_lights(), ldts, indirect);
            self.model.grids.pending = true;
            if indirect && self.model.indirect_available {
                self.model.indirect_note = "updating indirect…".into();
            }
        }
        // The shadow budget's warning (lights left unshadowed), shown once each time it changes:
        // on the status line, and in the log where there is one.
        let warning = self
            .gfx
            .as_ref()
            .and_then(|g| g.gpu.warnings().into_iter().next());
        if warning != self.shadow_warning {
            if let Some(w) = &warning {
                let line = format!("warning: {w}");
                if let Some(l) = &self.options.log {
                    (l.0)(&line);
                }
                self.status(line, false);
            }
            self.shadow_warning = warning;
        }
        Ok(())
    }

    /// The 3D view: rendered, metered (or false-coloured) and displayed into the viewport
    /// texture; with `--screenshot` and no `--frames`, written at once.
    fn render_3d(&mut self) -> Result<(), Error> {
        let g = self.gfx.as_mut().ok_or(Error::NotReady("no window"))?;
        let t0 = Instant::now();
        self.frame = FrameSettings {
            camera: self.model.camera.camera(),
            shading: self.model.look.shading,
            ambient_cd_m2: self.ambient,
            shadows: self.model.look.shadows,
        };
        let (Some(target), Some((_, view))) = (&g.target, &g.view) else {
            return Err(Error::NotReady(
                "the viewport was not made before the 3D view",
            ));
        };
        g.renderer.render(&g.gpu, &self.frame, target);
        let display = if self.model.look.false_colour {
            let lux = g.renderer.read_illuminance(target)?;
            let scale = FalseColour::default().scale_for(&lux);
            self.model.scale = Some(scale.clone());
            Display::FalseColour(scale)
        } else {
            let ev100 = g.renderer.meter(target, self.model.look.exposure)?;
            self.model.ev100 = ev100;
            Display::Tone {
                ev100,
                curve: self.model.look.tone_curve,
            }
        };
        g.renderer.display(target, &display, view, VIEW_FORMAT);
        // Wait for the GPU so the time shown is the frame's, shadow faces included, not
        // just the time to submit it.
        g.renderer.wait_idle()?;
        self.model.render_ms = t0.elapsed().as_secs_f64() * 1000.0;
        self.model.shadow_faces = g.gpu.shadow_faces_rendered();
        self.need_3d = false;
        if let (None, Some(p)) = (self.options.frames, self.options.screenshot.clone()) {
            self.screenshot(&p, None)?;
        }
        Ok(())
    }

    /// egui on top, into the surface; `false` when the surface was not ready this time (it is
    /// configured again and another redraw asked for).
    fn draw_egui(
        &mut self,
        mut deltas: egui::TexturesDelta,
        shapes: Vec<egui::epaint::ClippedShape>,
        ppp: f32,
    ) -> Result<bool, Error> {
        let g = self.gfx.as_mut().ok_or(Error::NotReady("no window"))?;
        // Texture updates go first: they must not be lost even when the surface is not ready
        // this time (egui sends the font atlas only once).
        for (id, set) in &deltas.set {
            for delta in set {
                g.egui
                    .update_texture(g.renderer.device(), g.renderer.queue(), *id, delta);
            }
        }
        let frees = std::mem::take(&mut deltas.free);
        deltas.clear();
        let frame = match g.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f)
            | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            _ => {
                for id in &frees {
                    g.egui.free_texture(id);
                }
                g.surface.configure(g.renderer.device(), &g.config);
                g.window.request_redraw();
                return Ok(false);
            }
        };
        let surface_view = frame.texture.create_view(&Default::default());
        let device = g.renderer.device();
        let queue = g.renderer.queue();
        let jobs = g.ctx.tessellate(shapes, ppp);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [g.config.width, g.config.height],
            pixels_per_point: ppp,
        };
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("egui"),
        });
        let extra = g
            .egui
            .update_buffers(device, queue, &mut encoder, &jobs, &screen);
        {
            let mut pass = gonio_render::gpu::clear_pass(&mut encoder, &surface_view, "egui")
                .forget_lifetime();
            g.egui.render(&mut pass, &jobs, &screen);
        }
        queue.submit(extra.into_iter().chain([encoder.finish()]));
        for id in &frees {
            g.egui.free_texture(id);
        }
        g.window.pre_present_notify();
        queue.present(frame);
        self.frames_drawn += 1;
        Ok(true)
    }
}

/// The lights as the GPU gets them: with shadows switched off for the whole view no light
/// needs a shadow map (so a scene of thousands of lights fits), and switching them on writes
/// the lights again, which renders each shadowed light's map once.
pub(super) fn gpu_lights(model: &Model) -> Vec<gonio_render::Light> {
    let mut lights = model.state.render_lights();
    for l in &mut lights {
        l.shadows &= model.look.shadows;
    }
    lights
}
