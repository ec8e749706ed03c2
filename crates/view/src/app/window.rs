//! Opening the window: the winit window at the viewport's size (plus the panel), the wgpu
//! surface, gonio-render's renderer on the surface's adapter, the scene's upload, and egui.

use std::sync::Arc;

use winit::event_loop::ActiveEventLoop;
use winit::window::Window;

use super::frame::gpu_lights;
use super::ldts::ldt_image;
use super::{App, Gfx};
use crate::error::Error;
use crate::ui;
use gonio_render::Renderer;

fn pick_format(caps: &wgpu::SurfaceCapabilities) -> Option<wgpu::TextureFormat> {
    // egui writes gamma-encoded values: prefer a non-sRGB 8-bit format.
    let preferred = [
        wgpu::TextureFormat::Bgra8Unorm,
        wgpu::TextureFormat::Rgba8Unorm,
    ];
    preferred
        .into_iter()
        .find(|f| caps.formats.contains(f))
        .or_else(|| caps.formats.iter().copied().find(|f| !f.is_srgb()))
        .or_else(|| caps.formats.first().copied())
}

impl App {
    pub(super) fn init(&mut self, event_loop: &ActiveEventLoop) -> Result<(), Error> {
        // Without the panel the window is exactly the render size (the headless tests rely on
        // it); with it, the panel sits beside a viewport of that size, and the window is tall
        // enough for the panel.
        let (w, h) = if self.options.no_ui {
            self.size
        } else {
            // The panel is laid out in points; on a HiDPI screen it takes more pixels.
            let scale = event_loop
                .primary_monitor()
                .map_or(1.0, |m| m.scale_factor());
            let panel = (f64::from(ui::PANEL_WIDTH) * scale).round() as u32;
            (self.size.0 + panel, self.size.1.max((640.0 * scale) as u32))
        };
        let attrs = Window::default_attributes()
            .with_title(format!("gonio — {}", self.model.title))
            .with_inner_size(winit::dpi::PhysicalSize::new(w, h));
        let window = Arc::new(event_loop.create_window(attrs).map_err(|e| Error::Window {
            what: "cannot create the window",
            source: e.into(),
        })?);
        let backends = gonio_render::gpu::backends_from_env();
        let mut desc = wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(
            event_loop.owned_display_handle(),
        ));
        desc.backends = backends;
        let instance = wgpu::Instance::new(desc);
        let surface = instance
            .create_surface(window.clone())
            .map_err(|e| Error::Window {
                what: "cannot create a surface",
                source: e.into(),
            })?;
        let renderer = pollster::block_on(Renderer::with_instance(
            instance,
            Some(&surface),
            wgpu::PowerPreference::HighPerformance,
        ))?;
        let caps = surface.get_capabilities(renderer.adapter());
        let format =
            pick_format(&caps).ok_or(Error::NotReady("window: the surface supports no format"))?;
        let inner = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: inner.width.max(1),
            height: inner.height.max(1),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(renderer.device(), &config);
        let scene = self
            .scene
            .take()
            .ok_or(Error::NotReady("the scene was already uploaded"))?;
        let mut gpu = renderer.upload(&scene, self.ldt_size)?;
        gpu.set_lights(&renderer, &gpu_lights(&self.model))?;
        self.gpu_shadows = self.model.look.shadows;
        let fast = self.model.look.fast;
        gpu.set_tolerance(&renderer, if fast { self.model.fast_fraction } else { 0.0 })?;
        self.gpu_fast = fast;
        if let Some(map) = &self.indirect_map {
            gpu.set_indirect_map(&renderer, map)?;
        }
        if self.model.look.indirect
            && let Some(v) = &self.indirect_values
        {
            gpu.set_indirect(&renderer, v)?;
            self.gpu_indirect = true;
        }
        self.model.state.take_dirty();
        self.model.adapter = renderer.adapter_summary();
        self.report.adapter = self.model.adapter.clone();
        let ctx = egui::Context::default();
        ctx.set_fonts(fonts());
        let max_side = renderer.device().limits().max_texture_dimension_2d as usize;
        let egui_state = egui_winit::State::new(
            ctx.clone(),
            egui::ViewportId::ROOT,
            event_loop,
            Some(window.scale_factor() as f32),
            None,
            Some(max_side),
        );
        // No dithering: the 3D view must reach the window (and the screenshot) unchanged.
        let options = egui_wgpu::RendererOptions {
            dithering: false,
            ..Default::default()
        };
        let egui = egui_wgpu::Renderer::new(renderer.device(), format, options);
        if let Some(p) = &mut self.model.preview {
            p.image = Some(ldt_image(&ctx, &self.ldts[0]));
            if p.show_guide {
                p.guide = crate::preview_figures::guide_texture(&ctx);
            }
        }
        self.gfx = Some(Gfx {
            window,
            surface,
            config,
            renderer,
            gpu,
            target: None,
            view: None,
            egui,
            egui_state,
            ctx,
        });
        Ok(())
    }
}

/// egui's usual faces: Ubuntu Light for text, Hack for monospace, egui's icon font for its symbols.
fn fonts() -> egui::FontDefinitions {
    use egui::{FontData, FontFamily};
    let mut f = egui::FontDefinitions::empty();
    for (name, bytes) in [
        ("ubuntu", epaint_default_fonts::UBUNTU_LIGHT),
        ("hack", epaint_default_fonts::HACK_REGULAR),
        ("icons", epaint_default_fonts::EGUI_ICONS),
    ] {
        f.font_data
            .insert(name.to_string(), Arc::new(FontData::from_static(bytes)));
    }
    f.families.insert(
        FontFamily::Proportional,
        vec!["ubuntu".into(), "icons".into()],
    );
    f.families.insert(
        FontFamily::Monospace,
        vec!["hack".into(), "ubuntu".into(), "icons".into()],
    );
    f
}
